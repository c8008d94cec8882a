expect:
  - never_share_memory: [lit, lit]
  - share_memory: [lit, lit]
  - no_barrier_between: [lighting, lighting, gbuffer]
  - runs_before: [lighting, lighting]
