# graphs/default.yaml with the Hi-Z pyramid and depth of field on the compute queue (async
# compute): `fg plan graphs/async.yaml` shows the batches per queue and the semaphores between
# them. On a device with one queue family it runs on one queue and renders the same image.
framegraph: 1
size: [1920, 1080]

resources:
  depth:      { format: d32f }
  normal:     { format: rgba16f }
  albedo:     { format: rgba8 }
  motion:     { format: rg16f }
  hdr:        { format: rgba16f }
  hiz:        { format: r32f, mips: full }
  ssr_hit:    { format: rgba32f }
  reflection: { format: rgba16f, history: true, first_frame: invalid }
  lit:        { format: rgba16f }
  taa_out:    { format: rgba16f, history: true, first_frame: invalid }
  dof_out:    { format: rgba16f }
  ldr:        { format: rgba8 }
  # The probe and its lookup table are kept across frames and rewritten only when stale: the
  # probe on the first frame and when the scene changes, the table once. The raw capture is a
  # transient that lives only on those frames.
  probe_raw:  { format: rgba16f, extent: [128, 128], cube: true }
  probe:      { format: rgba16f, extent: [128, 128], cube: true, mips: 6, cached: true }
  brdf_lut:   { format: rgba16f, extent: [32, 32], cached: true, update: once }
  reflection_blend: { format: rgba16f }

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
    queue: compute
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
    type: taa
    params: { history_filter: catmull_rom, rectification: variance_clip }
    inputs: { color: lit, history: taa_out@prev, depth: depth, motion: motion }
    outputs: { color: taa_out }

  - name: dof
    type: dof.gather
    queue: compute
    params: { focus_distance: 4.0, f_number: 2.0 }
    inputs: { color: taa_out, depth: depth }
    outputs: { color: dof_out }

  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }

outputs: [ ldr ]
