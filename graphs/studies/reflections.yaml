# The reflection study's pipeline (passes/reproject/study.*): G-buffer, lighting, SSR with the
# linear tracer, reflection reprojection and composite on the room, every resource an output so
# that a study can read any of them after a frame. The study turns its knobs on it by pass name:
# it sets the params, gives `hit` a layer per ray, and binds `depth_history` and `vector` only
# when its settings use them. Each graphs/studies/reflections*.yaml is this pipeline with another
# tracer; the study takes the one whose `ssr` pass has the type it is asked for, this one when
# it is asked for none. It also runs as it is:
#   fg run graphs/studies/reflections.yaml
framegraph: 1
size: [160, 90]

resources:
  depth:      { format: d32f, history: true }
  normal:     { format: rgba16f }
  albedo:     { format: rgba8 }
  motion:     { format: rgba16f }
  hdr:        { format: rgba16f }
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

  - name: ssr
    type: ssr.linear
    inputs: { depth: depth, normal: normal }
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
