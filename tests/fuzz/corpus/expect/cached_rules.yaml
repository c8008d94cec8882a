expect:
  - conditional: [probe_capture]
  - every_frame: [tonemap, lighting]
  - cached_untouched_when_fresh: probe
  - conditional: [tonemap, tonemap]
  - every_frame: []
  - cached_untouched_when_fresh: taa
