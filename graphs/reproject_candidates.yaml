# Reflection reprojection by the origin document's cheap method: three candidate vectors (camera
# rotation, camera translation of the reflection's virtual point, object motion at the hit), the
# smallest wins; with several rays the successful rays' vectors are averaged.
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
  reflection: { format: rgba16f, history: true }
  lit:        { format: rgba16f }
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
    params: { rays_per_pixel: 2 }
    inputs: { depth: depth, normal: normal, hiz: hiz }
    outputs: { hit: ssr_hit }
  - name: reflections
    type: reflect.reproject
    params: { method: candidates, clamp: none }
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
  - name: tonemap
    type: tonemap
    inputs: { color: lit }
    outputs: { color: ldr }

outputs: [ ldr ]
