framegraph: 1
resources:
  hdr: { format: rgba16f, imported: true }
passes:
  - name: tone√(map
    type: tonemap
    inputs: { color: hdr }
    outputs: { color: ldr }
outputs: [ ldr ]
