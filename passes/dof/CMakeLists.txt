# dof.gather (scatter-as-gather) and dof.naive (the origin document's shader, as a baseline).
# dof_lens.* is the thin lens the passes, the lens reference and the tests share; study.* measures
# the passes against the lens reference in the room. README.md has the measurements.
fg_add_pass_family(NAME dof SCHEMA dof.cpp dof_lens.cpp VK dof_vk.cpp dof_uniforms.cpp study.cpp
  SHADERS dof/dof_clear_guards.comp dof/dof_coc.comp dof/dof_tiles.comp dof/dof_dilate.comp dof/dof_gather.comp
          dof/dof_median.comp dof/dof_composite.comp dof/dof_naive.comp
  LINK fg_scene fg_metrics)
