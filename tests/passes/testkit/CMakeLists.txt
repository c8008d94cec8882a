# testkit: small pass types the backend tests build graphs from. A pass family like any other,
# added to the test pass library through the same function as the built-ins.
fg_add_pass_family(NAME testkit LIBRARY fg_test_passes
  SCHEMA testkit.cpp
  VK testkit_vk.cpp
  SHADER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shaders
  SHADERS test/fill.comp test/mad.comp test/accumulate.comp test/gradient.comp test/loop.comp test/cube_mip.comp)
