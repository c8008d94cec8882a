fg_add_pass_family(NAME hiz SCHEMA hiz.cpp VK hiz_vk.cpp
  SHADERS hiz/hiz_copy.comp hiz/hiz_reduce_r32f.comp hiz/hiz_reduce_rg32f.comp)
