# What graphs/default.yaml's plan must keep doing, checked in CI by
#   fg plan graphs/default.yaml --size 1280x720 --expect tools/examples/plan_expectations/default.expect.yaml
# A pipeline repository keeps such a file beside each graph; framegraph/yaml/expect_rules.hpp lists the rules.
expect:
  - runs_before: [gbuffer, lighting]
  - runs_before: [ssr, reflections]
  - runs_before: [taa, dof]
  - live: dof
  # Last frame's TAA output and reflections stay in their own memory while this frame writes its own.
  - two_copies: taa_out
  - two_copies: reflection
  - never_share_memory: [taa_out, taa_out@prev]
  # Once the reflection pass has read last frame's reflections, that memory serves the lit colour.
  - share_memory: [lit, reflection@prev]
  # The G-buffer normal is only sampled after lighting: no barrier between its readers.
  - no_barrier_between: [ssr, composite, normal]
  - memory_at_most: 80 MiB
  # The probe, its filter and the lookup table run only on frames where what they write is stale
  # (the first, an invalidation); the probe and the table sit in memory of their own, and frames
  # that do not rewrite them have no barrier on them.
  - conditional: [probe, probe_filter, brdf_lut]
  - every_frame: [ssr, reflections, composite]
  - cached_untouched_when_fresh: probe
  - cached_untouched_when_fresh: brdf_lut
