# ssr.linear and ssr.hiz: screen-space reflection rays (hit uv, confidence, ray length per ray).
fg_add_pass_family(NAME ssr SCHEMA ssr.cpp VK ssr_vk.cpp SHADERS ssr/ssr_linear.comp ssr/ssr_hiz.comp LINK fg_scene)
