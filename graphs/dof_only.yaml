# Scatter-as-gather depth of field alone: signed CoC, tile max-CoC / min-depth with 3x3 dilation,
# presort weights, gather, median post-filter.
framegraph: 1
size: [1920, 1080]

resources:
  depth:   { format: d32f }
  normal:  { format: rgba16f }
  albedo:  { format: rgba8 }
  hdr:     { format: rgba16f }
  dof_out: { format: rgba16f }
  ldr:     { format: rgba8 }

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
    params: { focus_distance: 3.0, f_number: 1.8, rings: 3, separation: signed_coc, tile_sampling: point }
    inputs: { color: hdr, depth: depth }
    outputs: { color: dof_out }
  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }

outputs: [ ldr ]
