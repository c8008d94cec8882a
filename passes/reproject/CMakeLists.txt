# reflect.reproject: SSR hits resolved into reflection colour and accumulated on history found by
# one of the origin document's reprojection methods. README.md derives them and has the numbers.
# The study (the reflection chain against the planar mirror) and the SSR benchmark are
# bench-and-test code, not shipped with the passes.
fg_add_pass_family(NAME reproject SCHEMA reproject.cpp VK reproject_vk.cpp SHADERS reproject/reproject.comp
                   LINK fg_scene)
target_sources(fg_studies PRIVATE study.cpp)
fg_add_pass_bench(fg_bench_ssr bench_ssr.cpp)
