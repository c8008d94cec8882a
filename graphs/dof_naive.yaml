# The origin document's depth-of-field shader as written, as a baseline for dof.gather. The only
# difference from dof_only.yaml is the dof pass's type and params: the slots are the same.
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
    type: dof.naive
    params: { focus_distance: 3.0, f_number: 1.8, num_samples: 5, coc_size_in_pixels: 10, tile_size: 20 }
    inputs: { color: hdr, depth: depth }
    outputs: { color: dof_out }
  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }

outputs: [ ldr ]
