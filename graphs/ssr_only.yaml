# Screen-space reflections alone: linear ray marching, reflections reprojected by the surface
# motion vector, composited and tonemapped. No TAA, no depth of field.
framegraph: 1
size: [1920, 1080]

resources:
  depth:      { format: d32f }
  normal:     { format: rgba16f }
  albedo:     { format: rgba8 }
  motion:     { format: rg16f }
  hdr:        { format: rgba16f }
  ssr_hit:    { format: rgba32f }
  reflection: { format: rgba16f, history: true }
  lit:        { format: rgba16f }
  ldr:        { format: rgba8 }

passes:
  - name: gbuffer
    type: scene.gbuffer
    params: { jitter: false }
    outputs: { depth: depth, normal: normal, albedo: albedo, motion: motion }
  - name: lighting
    type: scene.lighting
    inputs: { depth: depth, normal: normal, albedo: albedo }
    outputs: { color: hdr }
  - name: ssr
    type: ssr.linear
    params: { max_steps: 96, stride: 2.0, thickness: 0.15 }
    inputs: { depth: depth, normal: normal }
    outputs: { hit: ssr_hit }
  - name: reflections
    type: reflect.reproject
    params: { method: surface, clamp: aabb }
    inputs: { hit: ssr_hit, color: hdr, depth: depth, normal: normal, motion: motion, history: reflection@prev }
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
