# Two independent chains after the G-buffer, declared interleaved: depth of field to ldr, and
# screen-space reflection hits. `schedule: memory` runs ssr before dof (it frees hiz).
framegraph: 1
size: [1920, 1080]
resources:
  depth:   { format: d32f }
  normal:  { format: rgba16f }
  albedo:  { format: rgba8 }
  motion:  { format: rg16f }
  hdr:     { format: rgba16f }
  hiz:     { format: r32f, mips: full }
  ssr_hit: { format: rgba32f }
  dof_out: { format: rgba16f }
  ldr:     { format: rgba8 }
passes:
  - name: gbuffer
    type: scene.gbuffer
    params: { jitter: false }
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
  - name: hiz
    type: hiz.build
    inputs: { depth: depth }
    outputs: { hiz: hiz }
  - name: dof
    type: dof.gather
    params: { focus_distance: 3.0, f_number: 1.8, rings: 3, separation: signed_coc, tile_sampling: point }
    inputs: { color: hdr, depth: depth }
    outputs: { color: dof_out }
  - name: ssr
    type: ssr.hiz
    inputs: { depth: depth, normal: normal, hiz: hiz }
    outputs: { hit: ssr_hit }
  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }
outputs: [ ldr, ssr_hit ]
