# The cheap TAA (taa.fast) with the depth disocclusion test. Against taa_only.yaml only the taa
# pass's type and params differ, plus what the disocclusion test needs: depth kept as history and
# read as depth@prev, and motion in rgba16f so the G-buffer also writes each surface's depth last
# frame. `fg passes taa.fast` documents its params.
framegraph: 1
size: [1920, 1080]

resources:
  depth:   { format: d32f, history: true, first_frame: invalid }
  normal:  { format: rgba16f }
  albedo:  { format: rgba8 }
  motion:  { format: rgba16f }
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
    type: taa.fast
    params: { feedback_min: 0.88, feedback_max: 0.97, disocclusion: 0.01 }
    inputs: { color: hdr, history: taa_out@prev, depth: depth, motion: motion, depth_history: depth@prev }
    outputs: { color: taa_out }
  - name: tonemap
    type: tonemap
    inputs: { color: taa_out }
    outputs: { color: ldr }

outputs: [ ldr ]
