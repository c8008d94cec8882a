# taa and taa.fast. The TAA study (the quality tests and the family's benchmark measure with it)
# and the benchmark are bench-and-test code, not shipped with the passes.
fg_add_pass_family(NAME taa SCHEMA taa.cpp VK taa_vk.cpp SHADERS taa/taa.comp taa/taa_fast.comp taa/taa_upscale.comp LINK fg_scene)
target_sources(fg_studies PRIVATE study.cpp)
fg_add_pass_bench(fg_bench_taa bench_taa.cpp)
fg_add_pass_bench(fg_bench_upscale bench_upscale.cpp)
