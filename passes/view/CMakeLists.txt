fg_add_pass_family(NAME view SCHEMA view.cpp VK view_vk.cpp SHADERS view/convert.comp)
