# reflect.reproject: SSR hits resolved into reflection colour and accumulated on history found by
# one of the origin document's reprojection methods. README.md derives them and has the numbers.
fg_add_pass_family(NAME reproject SCHEMA reproject.cpp VK reproject_vk.cpp study.cpp SHADERS reproject/reproject.comp
                   LINK fg_scene fg_metrics)
