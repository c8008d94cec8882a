# dof.gather (scatter-as-gather) and dof.naive (the origin document's shader, as a baseline).
# dof_lens.* reads the scene's thin lens from the params; study.* measures the passes against the
# lens reference in the room (bench-and-test code, with the benchmark). README.md has the
# measurements.
fg_add_pass_family(NAME dof SCHEMA dof.cpp dof_lens.cpp VK dof_vk.cpp dof_uniforms.cpp
  SHADERS dof/dof_clear_guards.comp dof/dof_coc.comp dof/dof_tiles.comp dof/dof_dilate.comp dof/dof_gather.comp
          dof/dof_median.comp dof/dof_composite.comp dof/dof_naive.comp
  LINK fg_scene)
target_sources(fg_studies PRIVATE study.cpp)
fg_add_pass_bench(fg_bench_dof bench_dof.cpp)
