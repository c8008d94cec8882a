# probe.capture, probe.prefilter and probe.brdf_lut: a reflection probe for composite's fallback.
fg_add_pass_family(NAME probe
  SCHEMA probe.cpp
  VK capture_vk.cpp filter_vk.cpp probe_pipeline.cpp
  SHADERS probe/capture.vert probe/capture.frag probe/prefilter.comp probe/brdf_lut.comp
  LINK fg_scene)
