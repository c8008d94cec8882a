expect:
  - never_share_memory: [zzz, yyy]
