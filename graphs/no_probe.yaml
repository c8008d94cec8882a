# The default pipeline without its reflection probe: where SSR's rays miss, the floor reflects
# nothing. What graphs/default.yaml was before the probe joined it; the figures other READMEs quote
# for `graphs/no_probe.yaml` were measured on it.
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

  - name: composite
    type: composite
    inputs: { color: hdr, reflection: reflection, normal: normal, albedo: albedo }
    outputs: { color: lit }

  - name: taa
    type: taa
    params: { history_filter: catmull_rom, rectification: variance_clip }
    inputs: { color: lit, history: taa_out@prev, depth: depth, motion: motion }
    outputs: { color: taa_out }

  - name: dof
    type: dof.gather
    params: { focus_distance: 4.0, f_number: 2.0 }
    inputs: { color: taa_out, depth: depth }
    outputs: { color: dof_out }

  - name: tonemap
    type: tonemap
    inputs: { color: dof_out }
    outputs: { color: ldr }

outputs: [ ldr ]
