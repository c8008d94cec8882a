fg_add_pass_family(NAME composite SCHEMA composite.cpp VK composite_vk.cpp SHADERS composite/composite.comp composite/composite_probe.comp
                   LINK fg_scene)
