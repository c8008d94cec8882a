framegraph: 1
size: [320, 180]
resources:
  capture: { format: rgba16f, extent: [64, 64] }
  probe: { format: rgba16f, extent: [32, 32], cached: true, update: { every: 30 } }
  out: { format: rgba8 }
passes:
  - name: probe_capture
    writes: { capture: color }
  - name: probe_prefilter
    reads: { capture: sampled }
    writes: { probe: storage }
  - name: shade
    reads: { probe: sampled }
    writes: { out: storage }
outputs: [out]
