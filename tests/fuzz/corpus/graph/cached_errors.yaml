framegraph: 1
resources:
  a: { format: rgba16f, cached: true, history: true }
  b: { format: rgba16f, cached: true, update: sometimes }
  c: { format: rgba16f, update: once }
  d: { format: rgba16f, cached: true, update: { every: 0 } }
  out: { format: rgba8 }
passes:
  - name: w
    writes: { b: storage, out: storage }
  - name: r
    reads: { b: sampled, a@prev: sampled }
    writes: { a: storage }
outputs: [out]
