framegraph: 1
size: [64, 32]
resources:
  hdr: { format: rgba16f, imported: true }
  taa_out: { format: rgba16f, history: true }
  counts: { kind: buffer, size: 4096 }
passes:
  - name: taa
    type: taa
    inputs: { color: hdr, history: taa_out@prev }
    outputs: { color: taa_out }
  - name: count
    reads: { taa_out: sampled }
    writes: { counts: storage }
    side_effect: true
outputs: [ taa_out ]
