# The depth-of-field study's pipeline (passes/dof/study.*): G-buffer and lighting on the room, then
# one DoF pass, with every resource an output. The study swaps the `dof` pass for the variant it
# measures (another type with the same slots) and sets its lens from the case it renders. It also
# runs as it is:
#   fg run graphs/studies/dof.yaml
framegraph: 1
size: [160, 90]

resources:
  depth:   { format: d32f }
  normal:  { format: rgba16f }
  albedo:  { format: rgba8 }
  hdr:     { format: rgba16f }
  dof_out: { format: rgba16f }
  guards:  { kind: buffer, size: 8 }

passes:
  - name: gbuffer
    type: scene.gbuffer
    params: { jitter: false }
    outputs: { depth: depth, normal: normal, albedo: albedo }

  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }

  - name: dof
    type: dof.gather
    inputs: { color: hdr, depth: depth }
    outputs: { color: dof_out, guards: guards }

outputs: [ depth, hdr, dof_out, guards ]
