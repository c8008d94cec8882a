framegraph: 1
resources:
  b0: { kind: buffer, size: 4611686018427387904 }
  b1: { kind: buffer, size: 4611686018427387904 }
  b2: { kind: buffer, size: 4611686018427387904 }
  b3: { kind: buffer, size: 4611686018427387904 }
  near: { kind: buffer, size: 9223372036854775807 }
passes:
  - name: fill
    writes: { b0: storage, b1: storage, b2: storage, b3: storage, near: storage }
outputs: [ b0, b1, b2, b3, near ]
