# taa and taa.fast; also the TAA study (the quality tests and the TAA benchmark measure with it).
fg_add_pass_family(NAME taa SCHEMA taa.cpp VK taa_vk.cpp study.cpp SHADERS taa/taa.comp taa/taa_fast.comp
                   LINK fg_scene fg_metrics)
