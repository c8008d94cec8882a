#pragma once
// A compiled graph made real on a device: heaps allocated per the memory plan (with the device's
// own sizes and alignments fed back into it), images and buffers bound at their planned offsets,
// history copies that swap roles at each frame boundary (rotate, with `@prev2` and deeper), pass
// instances, and a recorder that emits the planned barriers, a debug label and a timestamp pair
// per pass.

#include <vulkan/vulkan.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "framegraph/registry/skip.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/pass.hpp"

namespace fg::vk {

/// Host copy of one image's first mip and layer, tightly packed.
struct Readback {
  Extent2D extent{};
  Format format = Format::undefined;
  std::vector<std::uint8_t> bytes;
};

/// An engine-owned image the graph uses as an `imported` resource. The graph never creates,
/// destroys or allocates it; its entry and exit layouts, stages and accesses are those declared on
/// the resource (ResourceBuilder::imported), and `record` leaves it in the exit state.
struct ImportedImage {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;  ///< a view of every mip the graph uses
  Extent2D extent{};                  ///< must match the resource's resolved extent
  std::uint32_t mips = 1;
  /// For passes that read it layered (sampler2DArray): a 2D_ARRAY view of every layer.
  VkImageView array_view = VK_NULL_HANDLE;
  std::uint32_t layers = 1;
};

/// Options for building a GpuGraph.
struct GpuGraphOptions {
  /// Engine images by resource name, one for every imported texture that survives culling (but
  /// those in per_frame_imports). They are bound when the graph is built and stay bound for its life.
  std::map<std::string, ImportedImage> imports;
  CompileOptions compile;
  /// The scene the passes draw and take their cameras from, handed to every pass factory
  /// (CreateContext::runtime); null for graphs whose passes need none.
  scene::Runtime* runtime = nullptr;
  /// Pass types that have a schema but no implementation in the library: an error naming them
  /// when false (the default); when true, each runs as a bypass that forwards its input of the
  /// same slot name (or its only input) to its output, for authoring a graph before its passes
  /// exist. Abstract passes (no type) never run.
  bool allow_bypass = false;
  /// What the scene offers (the smoothest material, say). When set, passes the scene does not
  /// need are left out before compiling, with everything only they needed (skip_unneeded_passes);
  /// skipped() lists them with the reason. Unset: every pass runs.
  std::optional<SceneFacts> scene_facts;
  /// Waits for each pass to finish before its closing timestamp (a full barrier), so per-pass
  /// times do not leak into the next pass, and puts a full barrier after every timestamp, so a
  /// driver that defers timestamps to its next flush writes each where it stands. Lavapipe needs
  /// both: it runs work asynchronously behind the timestamps, and once any framebuffer has been
  /// bound on its device it records a timestamp only when its rasterizer next runs, after the
  /// compute passes recorded behind it. It costs some overlap, so only for timing.
  bool serialize_for_timing = false;
  /// Imported textures whose engine image changes from frame to frame (a ring of presentable
  /// images, a G-buffer per frame in flight), each with every image it can be, its ring: not given
  /// in `imports`, and each record(cmd, frame, images) says which of its ring each is this frame.
  /// The graph binds the engine's image itself, no copy: every pass writes its descriptors for
  /// each image of the ring (and frame parity) when it is created and picks this frame's when it
  /// records, and the graph's barriers act on the engine's image, from the entry state declared on
  /// the resource to its exit state. Each image needs the usages the graph's accesses need (a
  /// storage image for a storage write, sampled for a sampled read) and the resource's extent.
  std::map<std::string, std::vector<ImportedImage>> per_frame_imports;
};

/// What a frame did with one scheduled pass: it ran or was skipped, and for conditional passes
/// why (`cached: 'probe' up to date (on_change, written on frame 0)`); empty for passes that run
/// every frame.
struct PassRun {
  bool ran = true;
  std::string reason;
};

class GpuGraph {
 public:
  /// Compiles `g` with real memory requirements and creates everything. Typed passes are checked
  /// against the library's schemas (slots, params) whether or not `g` came through the YAML
  /// loader. On a problem in the graph, or an implementation at odds with its schema (a param or
  /// slot it names that the schema lacks), reports to `diags` naming the pass and leaves the
  /// object invalid (ok() false); Vulkan failures throw.
  GpuGraph(Context& ctx, const GraphDesc& g, const PassLibrary& lib, const GpuGraphOptions& opts, Diagnostics& diags);
  ~GpuGraph();
  GpuGraph(const GpuGraph&) = delete;
  GpuGraph& operator=(const GpuGraph&) = delete;

  bool ok() const { return ok_; }
  const CompiledGraph& plan() const { return plan_; }
  /// Passes that run as a bypass (allow_bypass, no implementation yet), by name.
  const std::vector<std::string>& bypassed() const { return bypassed_; }
  /// Passes the scene does not need (GpuGraphOptions::scene_facts), with the reason; those that
  /// still had to write an output run as bypasses and say so.
  const std::vector<SkippedPass>& skipped() const { return skipped_; }

  /// Records frame `frame_index` into `cmd`, which the caller begins, ends and submits: this never
  /// submits. The first frame recorded (whatever its number) starts history afresh: `@prev`
  /// (and `@prevK`) copies are cleared or marked invalid per their first-frame policy, a copy K
  /// frames old until K frames were recorded. Frame numbers must follow one another: copies are
  /// bound by frame_index modulo the phases (FrameInfo::phase). Frames must be submitted in order
  /// on one queue; the next frame may be recorded once this one's timestamps are no longer needed.
  /// Imported images enter in their declared entry state and leave in their exit state.
  void record(VkCommandBuffer cmd, std::uint64_t frame_index);
  /// The same, binding this frame's engine image for each of GpuGraphOptions::per_frame_imports
  /// (all of them, each one of the images of its ring, found by its VkImage). Throws Error naming
  /// a missing one, or one that is not in its ring.
  void record(VkCommandBuffer cmd, std::uint64_t frame_index, const std::map<std::string, ImportedImage>& frame_imports);

  /// Async compute (CompiledGraph::queues): records batch `batch` of frame `frame_index` into
  /// `cmd`, which the caller begins, ends and submits on the batch's queue with the plan's waits
  /// and signals. A frame's batches are recorded in plan order, each once, the whole frame before
  /// the next; batch 0 sets the frame up and the last one ends it. With `split` the batches run on
  /// two queue families and each barrier is recorded as for_queue() gives it; without, as planned
  /// (one queue, the batches in plan order: the commands of record() exactly). Not for graphs
  /// with per-frame imports; the observer is not told of batched frames.
  void record_batch(VkCommandBuffer cmd, std::uint64_t frame_index, int batch, bool split);

  /// The camera of the next frame recorded (only that one): its matrices, jitter, planes and the
  /// conventions of the depth and motion images the engine hands in. Passes read it while they
  /// record; a G-buffer pass of the graph that publishes its own replaces it from there on.
  /// Throws Error saying what is wrong with `v` (view_problem).
  void set_view(const View& v);
  /// The view the last frame recorded ended with (the engine's or a G-buffer pass's), or
  /// nullptr when it had none.
  const View* last_view() const { return frame_view_ ? &*frame_view_ : nullptr; }

  /// Hot reload: before this graph records its first frame, takes over `old`'s history. Each
  /// history resource of this graph read as `@prev` whose name, format, extent, mips and layers
  /// match one of `old`'s gets the contents `old` wrote in the last frame it recorded, copied in
  /// by this graph's first frame, and counts as valid on it (and in its `@prev2`.. copies as it
  /// ages; those copies are not carried); the others start afresh (their first-frame policy). `old`'s last frame must
  /// have completed and `old` must live until this graph's first frame has been recorded. Returns the names carried.
  /// Call it once, before the first record().
  std::vector<std::string> carry_history_from(const GpuGraph& old);

  /// Dynamic resolution: the render scale of the frames recorded from now on, in (0, the graph's
  /// largest render scale]. Nothing is allocated: render-size images are allocated for the
  /// largest, and a frame at a lower scale renders into the part of them it covers; display-size
  /// history is kept. Render-size history (`x@prev` of a render-size x) written at another scale
  /// reads as invalid on the frame after a change (its first-frame policy), as it was rendered
  /// for another pixel grid. False, with the reason in `why`, when the scale is out of range or a
  /// live pass on render-size images has a type without PassType::dynamic_resolution.
  bool set_render_scale(float scale, std::string* why = nullptr);
  /// The render scale of the next frame recorded.
  float render_scale() const;

  /// Cached resources (ResourceProps::cached). Marks one stale, so that its writers and the
  /// passes only they need run on the next frame recorded; `reason` is what the frame report says
  /// (`scene changed`). False for a name that is not a live cached resource of the graph. Every
  /// update policy honours it, `once` included.
  bool invalidate_cached(const std::string& name, const std::string& reason);
  /// The same for every cached resource.
  void invalidate_all_cached(const std::string& reason);
  /// Per scheduled pass of the frame last recorded: whether it ran, and why for conditional ones.
  const std::vector<PassRun>& last_frame_runs() const;

  /// GPU milliseconds per scheduled pass of the frame last recorded (waits for it to complete).
  /// A pass the frame skipped (a conditional pass with its cached resources fresh) reads 0.
  std::vector<double> pass_milliseconds();
  /// The same for `frame_index`, one of the last two frames recorded (each parity has its own
  /// queries, so reading last frame's times never waits on the frame in flight). Without `wait`,
  /// nullopt while its results are not ready yet.
  std::optional<std::vector<double>> try_pass_milliseconds(std::uint64_t frame_index, bool wait = false);

  /// Copies mip 0 of `layer` of a physical resource (`x`, `x@prev`, `x@prevK`) as it stands after frame
  /// `frame_index` completed; submits and waits. nullopt for an unknown name or layer. Below the
  /// largest render scale (set_render_scale), a render-size image reads as the part of it the frame
  /// that wrote it covered (its top left, that frame's render size), which is what a graph compiled
  /// for that scale reads whole; for a frame older than the last eight recorded, the whole image.
  std::optional<Readback> read(const std::string& physical_name, std::uint64_t frame_index, std::uint32_t layer = 0);

  /// The bytes of a physical buffer resource as they stand after frame `frame_index` completed;
  /// submits and waits. nullopt for an unknown name or a texture.
  std::optional<std::vector<std::uint8_t>> read_buffer(const std::string& physical_name, std::uint64_t frame_index);
  /// The image a physical resource uses on a frame (tests poke at it).
  const BoundImage* image(const std::string& physical_name, std::uint64_t frame_index) const;

  /// The plan the recorder follows. Tests break it on purpose to prove validation catches it.
  CompiledGraph& plan_for_testing() { return plan_; }

  /// Bytes of device memory allocated for the graph's heaps.
  std::uint64_t allocated_bytes() const { return allocated_bytes_; }

 private:
  void record_frame(VkCommandBuffer cmd, std::uint64_t frame_index);
  // record_frame in three parts: the frame's setup, positions [first, end) (their barriers as
  // recorded on `queue` when split), and the frame-end barriers.
  void begin_frame(VkCommandBuffer cmd, std::uint64_t frame_index);
  void record_positions(VkCommandBuffer cmd, int first, int end, std::optional<SubmitQueue> split_queue);
  void finish_frame(VkCommandBuffer cmd, bool split);
  // The first frame's setup of the `@prev` copies: cleared, made ready, or carried over.
  void start_history(VkCommandBuffer cmd, int phase);
  // The first frame's setup of cached resources: moved into the layout both plans start them in.
  void start_cached(VkCommandBuffer cmd, int phase);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Context& ctx_;
  CompiledGraph plan_;
  std::vector<std::string> bypassed_;
  std::vector<SkippedPass> skipped_;
  std::uint64_t allocated_bytes_ = 0;
  bool ok_ = false;
  std::optional<View> pending_view_;  // set_view's, for the next frame recorded
  std::optional<View> frame_view_;    // the frame being (or last) recorded
};

}  // namespace fg::vk
