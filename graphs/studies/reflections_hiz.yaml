# The reflection study's pipeline with the hierarchical tracer: reflections.yaml with a Hi-Z
# pyramid, which the tracer walks. It also runs as it is:
#   fg run graphs/studies/reflections_hiz.yaml
framegraph: 1
size: [160, 90]

resources:
  depth:      { format: d32f, history: true }
  normal:     { format: rgba16f }
  albedo:     { format: rgba8 }
  motion:     { format: rgba16f }
  hdr:        { format: rgba16f }
  hiz:        { format: r32f, mips: full }
  hit:        { format: rgba32f }
  reflection: { format: rgba32f, history: true }
  vector:     { format: rgba32f }
  lit:        { format: rgba16f }

passes:
  - name: gbuffer
    type: scene.gbuffer
    params: { jitter: true }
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
    inputs: { depth: depth, normal: normal, hiz: hiz }
    outputs: { hit: hit }

  - name: reflections
    type: reflect.reproject
    inputs:
      hit: hit
      color: hdr
      depth: depth
      normal: normal
      motion: motion
      history: reflection@prev
      depth_history: depth@prev
    outputs: { reflection: reflection, vector: vector }

  - name: composite
    type: composite
    inputs: { color: hdr, reflection: reflection, normal: normal, albedo: albedo }
    outputs: { color: lit }

outputs: [ depth, normal, hdr, hit, reflection, lit, vector ]
