expect:
  - runs_before: [gbuffer, tonemap]
  - culled: debug_view
  - live: temporal
  - never_share_memory: [taa, taa@prev]
  - memory_at_most: 1 GiB
  - no_barrier_between: [lighting, tonemap, gbuffer]
  - two_copies: taa
  - share_memory: [lit, ldr]
