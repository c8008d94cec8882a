# Temporal anti-aliasing alone on graph-owned history (taa_out@prev).
framegraph: 1
size: [1920, 1080]

resources:
  depth:   { format: d32f }
  normal:  { format: rgba16f }
  albedo:  { format: rgba8 }
  motion:  { format: rg16f }
  hdr:     { format: rgba16f }
  taa_out: { format: rgba16f, history: true, first_frame: invalid }
  ldr:     { format: rgba8 }

passes:
  - name: gbuffer
    type: scene.gbuffer
    params: { jitter: true, jitter_phases: 16 }
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
  - name: taa
    type: taa
    params: { history_filter: catmull_rom, rectification: variance_clip, blend: 0.1 }
    inputs: { color: hdr, history: taa_out@prev, depth: depth, motion: motion }
    outputs: { color: taa_out }
  - name: tonemap
    type: tonemap
    inputs: { color: taa_out }
    outputs: { color: ldr }

outputs: [ ldr ]
