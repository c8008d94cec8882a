# scene.gbuffer and scene.lighting. The CPU scene library they draw is framegraph/scene.
fg_add_pass_family(NAME scene
  SCHEMA scene.cpp
  VK gbuffer_vk.cpp
  SHADERS scene/gbuffer.vert scene/gbuffer.frag scene/gbuffer_no_motion.frag scene/lighting.comp
  LINK fg_scene fg_io)
