# An engine's frame modelled with abstract passes (no type: accesses declared inline), to
# unit-test its schedule with `fg plan`. The swapchain image is imported from the engine and
# handed back ready to present; `fg run` refuses abstract passes.
framegraph: 1
size: [1280, 720]

resources:
  swapchain:  { format: bgra8_srgb, imported: true, entry_layout: undefined, keep_contents: false, exit_layout: present_src }
  shadow_map: { format: d32f, extent: [2048, 2048] }
  depth:      { format: d32f }
  hdr:        { format: rgba16f }
  bloom_half: { format: r11g11b10f, scale: 0.5 }
  bloom_qtr:  { format: r11g11b10f, relative_to: bloom_half, scale: 0.5 }
  particles:  { kind: buffer, size: 4194304 }
  debug_lines: { format: rgba8 }

passes:
  - name: simulate_particles
    writes: { particles: storage }
  - name: shadows
    writes: { shadow_map: depth }
  - name: depth_prepass
    writes: { depth: depth }
  - name: forward
    reads:  { shadow_map: sampled, depth: depth, particles: storage }
    writes: { hdr: color }
  - name: bloom_down
    reads:  { hdr: sampled }
    writes: { bloom_half: storage }
  - name: bloom_down2
    reads:  { bloom_half: sampled }
    writes: { bloom_qtr: storage }
  - name: debug_overlay          # nothing reads its output: culled
    reads:  { depth: sampled }
    writes: { debug_lines: color }
  - name: post
    reads:  { hdr: sampled, bloom_qtr: sampled }
    writes: { swapchain: color }

outputs: []
