framegraph: 1
resources:
  "a b": { format: rgba16f }
  "q\"uote": { format: rgba16f }
passes:
  - name: "<dot>"
    writes: { "a b": storage }
outputs: [ "a b" ]
