# The default graph (graphs/default.yaml) rendered at 2/3 of the display size per axis, FSR 2's
# quality mode: the G-buffer, lighting, Hi-Z, SSR, reflections and composite at the render size,
# taa.upscale reconstructing the display size from their jittered frames, and depth of field and
# tonemapping at the display size (depth of field reads the upscaler's display-size depth). The
# upscaler also reads the last three frames' lit colour (lit@prev, lit@prev2, lit@prev3, and
# motion@prev, motion@prev2 to follow the older): their render samples, gathered again where
# they lie this frame, count beside this frame's.
framegraph: 1
size: [1920, 1080]
render_scale: 0.667

resources:
  depth:      { resolution: render, format: d32f }
  normal:     { resolution: render, format: rgba16f }
  albedo:     { resolution: render, format: rgba8 }
  motion:     { resolution: render, format: rg16f, history: true, first_frame: invalid }
  hdr:        { resolution: render, format: rgba16f }
  hiz:        { resolution: render, format: r32f, mips: full }
  ssr_hit:    { resolution: render, format: rgba32f }
  reflection: { resolution: render, format: rgba16f, history: true, first_frame: invalid }
  lit:        { resolution: render, format: rgba16f, history: true, first_frame: invalid }
  taa_out:    { format: rgba16f, history: true, first_frame: invalid }
  dof_out:    { format: rgba16f }
  ldr:        { format: rgba8 }
  # The probe and its lookup table are kept across frames and rewritten only when stale: the
  # probe on the first frame and when the scene changes, the table once. The raw capture is a
  # transient that lives only on those frames.
  probe_raw:  { format: rgba16f, extent: [128, 128], cube: true }
  probe:      { format: rgba16f, extent: [128, 128], cube: true, mips: 6, cached: true }
  brdf_lut:   { format: rgba16f, extent: [32, 32], cached: true, update: once }
  reflection_blend: { resolution: render, format: rgba16f }
  display_depth: { format: r32f }

passes:
  - name: gbuffer
    type: scene.gbuffer
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }

  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }

  - name: hiz
    type: hiz.build
    inputs: { depth: depth }
    outputs: { hiz: hiz }

  - name: ssr
    type: ssr.hiz
    params: { rays_per_pixel: 1, max_steps: 64 }
    inputs: { depth: depth, normal: normal, hiz: hiz }
    outputs: { hit: ssr_hit }

  - name: reflections
    type: reflect.reproject
    params: { method: candidates, clamp: variance }
    inputs:
      hit: ssr_hit
      color: hdr
      depth: depth
      normal: normal
      motion: motion
      history: reflection@prev
    outputs: { reflection: reflection }

  - name: probe
    type: probe.capture
    outputs: { cube: probe_raw }

  - name: probe_filter
    type: probe.prefilter
    inputs: { cube: probe_raw }
    outputs: { prefiltered: probe }

  - name: brdf_lut
    type: probe.brdf_lut
    outputs: { lut: brdf_lut }

  - name: composite
    type: composite
    inputs:
      color: hdr
      reflection: reflection
      normal: normal
      albedo: albedo
      probe: probe
      brdf_lut: brdf_lut
      depth: depth
    outputs: { color: lit, reflection: reflection_blend }

  - name: taa
    type: taa.upscale
    params: { motion_blend: 0.3 }   # with earlier frames' samples beside this frame's (0.5 without)
    inputs: { color: lit, history: taa_out@prev, depth: depth, motion: motion,
              color_history: lit@prev, color_history2: lit@prev2, motion_history: motion@prev,
              color_history3: lit@prev3, motion_history2: motion@prev2 }
    outputs: { color: taa_out, depth: display_depth }

  - name: dof
    type: dof.gather
    params: { focus_distance: 4.0, f_number: 2.0 }
    inputs: { color: taa_out, depth: display_depth }
    outputs: { color: dof_out }

  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }

outputs: [ ldr ]
