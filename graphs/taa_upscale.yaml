# Temporal upscaling alone: the scene at the render size (2/3 of the display per axis, FSR 2's
# quality mode), accumulated by taa.upscale into display-size history (taa_out@prev). The TAA
# study measures it against graphs/taa_only.yaml at the display size. hdr@prev, hdr@prev2 and
# hdr@prev3, the last three frames' render-size colour (and motion@prev, motion@prev2, to follow
# the older ones), give the upscaler three more frames of samples that no resampling has blurred.
framegraph: 1
size: [1920, 1080]
render_scale: 0.667

resources:
  depth:   { format: d32f, resolution: render }
  normal:  { format: rgba16f, resolution: render }
  albedo:  { format: rgba8, resolution: render }
  motion:  { format: rg16f, resolution: render, history: true, first_frame: invalid }
  hdr:     { format: rgba16f, resolution: render, history: true, first_frame: invalid }
  taa_out: { format: rgba16f, history: true, first_frame: invalid }
  ldr:     { format: rgba8 }

passes:
  - name: gbuffer
    type: scene.gbuffer
    params: { jitter: true }
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
  - name: taa
    type: taa.upscale
    params: { motion_blend: 0.3 }   # with earlier frames' samples beside this frame's (0.5 without)
    inputs: { color: hdr, history: taa_out@prev, depth: depth, motion: motion,
              color_history: hdr@prev, color_history2: hdr@prev2, motion_history: motion@prev,
              color_history3: hdr@prev3, motion_history2: motion@prev2 }
    outputs: { color: taa_out }
  - name: tonemap
    type: tonemap
    inputs: { color: taa_out }
    outputs: { color: ldr }

outputs: [ ldr ]
