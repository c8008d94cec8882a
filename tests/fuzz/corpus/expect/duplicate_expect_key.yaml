expect:
  - culled: debug_view
expect:
  - live: tonemap
