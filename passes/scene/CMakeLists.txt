# scene.gbuffer and scene.lighting; also the supersampled reference renderer the quality tests
# and `fg run --reference` use. The CPU scene library they draw is framegraph/scene.
fg_add_pass_family(NAME scene
  SCHEMA scene.cpp
  VK gbuffer_vk.cpp reference.cpp
  SHADERS scene/gbuffer.vert scene/gbuffer.frag scene/gbuffer_no_motion.frag scene/lighting.comp
  LINK fg_scene fg_io)
