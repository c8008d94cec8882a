expect:
  - { culled: a, culled: b }
