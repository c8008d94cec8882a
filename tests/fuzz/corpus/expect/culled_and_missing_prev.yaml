expect:
  - never_share_memory: [debug, lit]
  - share_memory: [lit, lit@prev]
