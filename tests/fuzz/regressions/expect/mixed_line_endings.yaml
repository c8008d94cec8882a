expect:
  - live: tonemap  - culled: debug_view
