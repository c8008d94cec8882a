fg_add_pass_family(NAME tonemap SCHEMA tonemap.cpp VK tonemap_vk.cpp SHADERS tonemap/tonemap.comp)
