expect:
  - runs_before: [tonemap, ""]
  - share_memory: [[a], b]
  - no_barrier_between: [a, b, {c: d}]
  - culled:
