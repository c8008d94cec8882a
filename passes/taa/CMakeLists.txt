fg_add_pass_family(NAME taa SCHEMA taa.cpp VK taa_vk.cpp SHADERS taa/taa.comp taa/taa_fast.comp)
