#pragma once
// The graph compiler as separate phases, each a function with explicit inputs and outputs, so
// each can be tested alone:
//
//   validate -> cull -> schedule -> find_conditional -> compute_lifetimes -> plan_memory -> plan_barriers
//
// compile() runs them all and returns a CompiledGraph (plan.hpp). Pure CPU code, deterministic:
// the same description and options always give the same plan.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "framegraph/core/graph.hpp"
#include "framegraph/core/slice.hpp"

namespace fg {

/// A resource with its extent and mip count resolved.
struct ResolvedResource : ResourceProps {
  Name name;
  Extent2D extent{};
  std::uint32_t mips = 1;
  bool output = false;  ///< named in the graph's outputs
  Resolution resolution = Resolution::fixed;  ///< which of the graph's sizes its extent follows
  /// A render-size texture's extent as a scale of the render size (the product of its chain's
  /// scales): what it covers at another render scale (render_extent_at).
  float render_fraction_x = 1.0f;
  float render_fraction_y = 1.0f;
};

/// An access with its resource and version resolved. Version k is the contents written by
/// writers[resource][k]; -1 is the imported (entry) contents. `@prev` reads have no version;
/// `prev` is how many frames back they read (PassAccess::prev).
struct ResolvedAccess {
  int resource = -1;
  Access access = Access::sampled;
  std::uint8_t prev = 0;
  int version = -1;
  Symbol slot;  ///< as declared
};

/// A pass with resolved accesses and the passes it must run after (its dependencies). Its lists
/// are slices of arrays its ValidatedGraph holds (fg::Slice): they read like vectors.
struct ResolvedPass {
  Name name;
  Symbol type;
  Queue queue = Queue::compute;
  bool side_effect = false;    ///< declared, or writes an imported or exported resource
  bool async_compute = false;  ///< submitted on the compute queue (PassDesc::async_compute)
  Slice<ResolvedAccess> reads;
  Slice<ResolvedAccess> writes;
  Slice<int> deps;  ///< every ordering constraint (RAW, WAW, WAR): declaration indices, sorted, unique
  /// The passes whose results this one builds on: the writers of what it reads, and the previous
  /// writer of what it writes (a write may update part of a resource). Sorted, unique. Culling
  /// follows these; write-after-read edges only order passes and keep nothing alive.
  Slice<int> producers;
};

/// Phase 1 output: names resolved, extents resolved, dependency edges built.
///
/// The passes' lists and the resources' writers are slices of three arrays held here (one
/// allocation each, not several per pass). Moving a ValidatedGraph keeps them valid; a copy's
/// slices point into the copy's arrays.
struct ValidatedGraph {
  Extent2D output_size{};  ///< the display size
  /// The render size at the largest render scale, which render-size textures are allocated for.
  Extent2D render_size{};
  float render_scale = 1.0f;      ///< the graph's render scale (its initial one)
  float max_render_scale = 1.0f;  ///< the largest, which `render_size` is for
  std::vector<ResolvedResource> resources;
  std::vector<ResolvedPass> passes;
  std::vector<int> outputs;         ///< resource indices
  SliceTable<int> writers;          ///< per resource: writing passes in version order

  /// What the slices view: every pass's reads then writes, pass after pass; every pass's
  /// producers then deps; every resource's writers.
  std::vector<ResolvedAccess> access_pool;
  std::vector<int> edge_pool;
  std::vector<int> writer_pool;

  ValidatedGraph() = default;
  ValidatedGraph(const ValidatedGraph& other);
  ValidatedGraph(ValidatedGraph&&) noexcept = default;
  ValidatedGraph& operator=(const ValidatedGraph& other);
  ValidatedGraph& operator=(ValidatedGraph&&) noexcept = default;
};

/// Phase 2 output: what survives, one flag (0 or 1) per pass or resource. Bytes rather than
/// std::vector<bool>'s bits: the later phases test these flags for every pass and access, and a
/// byte is one load or store where a bit is a shift and a mask (and a read-modify-write to set).
struct CullResult {
  std::vector<unsigned char> pass_alive;
  std::vector<unsigned char> resource_alive;
  /// Per resource: how many frames back the live passes read it (the largest K of their `@prevK`
  /// reads, `@prev` being 1); 0: no previous copy is kept. The plan keeps history_kept + 1 copies.
  std::vector<unsigned char> history_kept;
};

/// The role a physical resource plays in a frame.
enum class Role : std::uint8_t {
  transient,        ///< lives inside the frame only
  imported,         ///< owned by the engine; not placed
  history_current,  ///< this frame's copy of a history resource (alive from first write to frame end)
  /// An earlier frame's copy (PhysicalResource::age says which). The oldest one kept is alive from
  /// frame start to its last read; a younger one all frame, as next frame's older copy.
  history_prev,
  cached,  ///< kept across frames, one copy, alive the whole frame, never aliased
};

/// Phase 3b output: which live passes run only on frames where a cached resource is stale.
///
/// A pass is conditional when it writes a cached resource, or when every pass that builds on what
/// it writes is conditional and it has no other reason to run (a side effect, an output, a history
/// resource next frame reads); it is conditional on the cached resources of those passes, and runs
/// when any of them is stale. The readers of a cached resource's final version run every frame.
/// Empty lists when the graph has no cached resource.
struct Conditional {
  std::vector<int> cached;  ///< logical indices of the live cached resources, in declaration order
  /// Per pass (declaration index): the indices into `cached` it runs for, sorted; empty: every frame.
  std::vector<std::vector<int>> on;

  bool any() const { return !cached.empty(); }
  bool conditional(int pass) const {
    return static_cast<std::size_t>(pass) < on.size() && !on[static_cast<std::size_t>(pass)].empty();
  }
  /// Per schedule position of `order`: 1 where the pass is skipped on a frame whose stale cached
  /// resources are those with stale[k] != 0 (parallel to `cached`). Empty when none is conditional.
  std::vector<unsigned char> skipped(const std::vector<int>& order, const std::vector<unsigned char>& stale) const;
  /// Per schedule position: 1 where the pass is conditional. Empty when none is.
  std::vector<unsigned char> positions(const std::vector<int>& order) const;
};

/// Phase 4 output: one physical resource with its lifetime in schedule positions.
struct PhysicalResource {
  Name name;         ///< `x`, or `x@prev` / `x@prevK` for a history resource's earlier copies
  int logical = -1;  ///< index into ValidatedGraph::resources
  Role role = Role::transient;
  std::uint8_t age = 0;  ///< history copies: how many frames old (0: current, 1: `@prev`, K: `@prevK`)
  int first_use = -1;
  int last_use = -1;
};

/// Every physical resource, and for each logical resource which physical copy plays which role.
///
/// A history resource's copies are consecutive: the current copy at current_of, then the copies
/// 1, 2 .. K frames old (`x@prev`, `x@prev2` .. `x@prevK`) from prev_of on, each the one before it
/// was last frame.
struct Lifetimes {
  std::vector<PhysicalResource> phys;
  std::vector<int> current_of;  ///< per logical resource: physical index of the current copy, or -1
  std::vector<int> prev_of;     ///< per logical resource: physical index of the @prev copy, or -1

  /// The physical resource an access touches (the current copy or an earlier one); -1 when culled.
  int physical_of(const ResolvedAccess& a) const {
    const auto r = static_cast<std::size_t>(a.resource);
    if (!a.prev) return current_of[r];
    return a.prev == 1 ? prev_of[r] : older_of(r, a.prev);
  }
  /// The copy `age` frames old of logical resource r (age >= 1); -1 when the plan keeps none.
  int older_of(std::size_t r, int age) const {
    const int p = prev_of[r];
    if (p < 0) return -1;
    const auto i = static_cast<std::size_t>(p + age - 1);
    return i < phys.size() && phys[i].logical == static_cast<int>(r) && phys[i].age == age ? static_cast<int>(i) : -1;
  }
};

/// Size and alignment of one resource in device memory.
struct MemoryRequirements {
  std::uint64_t size = 0;
  std::uint64_t alignment = 1;
};

/// Supplies memory requirements; the Vulkan backend passes vkGet*MemoryRequirements values.
using RequirementsFn = std::function<MemoryRequirements(const ResolvedResource&)>;

/// texel_size_model's alignment unless told otherwise.
inline constexpr std::uint64_t kTexelModelAlignment = 65536;
/// The CPU default: texels times texel size over the mip chain and layers, rounded to `alignment`.
MemoryRequirements texel_size_model(const ResolvedResource& r, std::uint64_t alignment = kTexelModelAlignment);

/// What a heap is for. History slot heaps rotate their physical memory at each frame boundary.
/// A cached heap holds one cached resource and nothing else, ever.
enum class HeapRole : std::uint8_t { general, history_prev_slot, history_current_slot, cached };

/// One heap. A history resource with N copies (Heap::copies) has N slot heaps, one per copy age:
/// the memory that is the slot of age a on frame f is the slot of age a + 1 on frame f + 1, and
/// the oldest slot's memory is the next frame's current slot. The backend holds N allocations and
/// binds slot a on frame f to allocation (f - a) mod N: no copy is ever made.
struct Heap {
  int index = 0;
  std::uint64_t bytes = 0;
  HeapRole role = HeapRole::general;
  std::uint8_t age = 0;       ///< slot heaps: the age of the copy it holds (0: the current slot)
  std::uint8_t copies = 0;    ///< slot heaps: how many copies rotate (2 for `@prev`)
  int history_resource = -1;  ///< logical resource for slot heaps
  /// Slot heaps: the slot heap whose memory this one held last frame (of age - 1, or the oldest
  /// for the current slot); with two copies, the other one.
  int partner = -1;
};

/// Where one physical resource lives; heap -1 for imported resources.
struct Placement {
  int heap = -1;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  std::uint64_t alignment = 1;
};

/// Phase 5 output.
struct MemoryPlan {
  std::vector<Placement> placements;  ///< parallel to the physical resources
  std::vector<Heap> heaps;
  std::uint64_t unaliased_bytes = 0;  ///< every placed resource in its own memory
  std::uint64_t aliased_bytes = 0;    ///< the sum of heap sizes
  std::uint64_t peak_live_bytes = 0;  ///< the largest sum of sizes alive at one position (a lower bound)
};

/// One barrier: a layout transition and/or an execution and memory dependency.
struct Barrier {
  int resource = -1;  ///< physical index
  Layout old_layout = Layout::undefined;
  Layout new_layout = Layout::undefined;
  bool aliasing = false;  ///< the resource takes over memory another resource used
  StageMask src_stages = kStageNone;
  StageMask dst_stages = kStageNone;
  AccessMask src_access = kAccessNone;
  AccessMask dst_access = kAccessNone;
};

/// Phase 6 output: per scheduled pass, the barriers recorded right before it; and the barriers
/// at frame end that return imported and exported resources to their exit state.
///
/// Each position's list is a slice of `pool`, which holds them all, position after position: one
/// allocation for the plan's barriers, not one per pass, and 4 bytes a position for where its
/// list starts (fg::SliceTable). Moving a BarrierPlan keeps the slices valid; a copy's slices
/// point into the copy's pool.
struct BarrierPlan {
  SliceTable<Barrier> before_pass;  ///< indexed by schedule position
  std::vector<Barrier> frame_end;
  std::vector<Layout> initial_layout;  ///< per physical: the layout it is in when the frame starts
  std::vector<Layout> final_layout;    ///< per physical: the layout it is left in (after frame_end)
  std::vector<Barrier> pool;           ///< what before_pass views

  BarrierPlan() = default;
  BarrierPlan(const BarrierPlan& other);
  BarrierPlan(BarrierPlan&&) noexcept = default;
  BarrierPlan& operator=(const BarrierPlan& other);
  BarrierPlan& operator=(BarrierPlan&&) noexcept = default;
};

/// The hardware queue a batch of passes is submitted to.
enum class SubmitQueue : std::uint8_t {
  main,     ///< graphics and compute: every pass that did not ask for the compute queue
  compute,  ///< a compute-only queue (async compute); the main queue where the device has none
};

/// A semaphore wait at the start of a batch: its work in `stages` (and every later batch's on
/// its queue) waits until batch `batch`, on the other queue, has finished.
struct QueueWait {
  int batch = -1;
  StageMask stages = kStageNone;
};

/// Consecutive schedule positions [first, end) submitted together on one queue. A batch signals
/// when it ends (its timeline value on its queue is its index + 1, see QueuePlan).
struct SubmitBatch {
  SubmitQueue queue = SubmitQueue::main;
  int first = 0;
  int end = 0;
  std::vector<QueueWait> waits;
  bool signals = false;  ///< some batch on the other queue waits for it
};

/// Phase 7 output, only for a graph with a pass on the compute queue (empty otherwise: one queue).
///
/// The schedule is cut into batches, each on one queue; the first and the last batch are on the
/// main queue (empty where the schedule starts or ends on the compute queue): the first one does
/// the frame's setup, the last one waits for the compute queue's last batch (the join) and records
/// the frame-end barriers. Every pair of passes on different queues that touch the same memory
/// with a write, a layout transition or different layouts (aliased memory included) is ordered
/// by a semaphore wait covering the later pass's stages; the first compute batch waits for the
/// first main batch, which follows the previous frame's join: frames never overlap across queues.
///
/// On a device with one queue family the batches run in plan order on one queue, the barriers as
/// planned. With a second family, the logical resources in `shared` (touched by both queues) are
/// created with concurrent sharing, and each barrier goes through for_queue().
struct QueuePlan {
  std::vector<SubmitQueue> queue_of;  ///< per schedule position
  std::vector<SubmitBatch> batches;
  std::vector<int> shared;  ///< logical resources touched on both queues, sorted
  /// Per schedule position: the physical resources whose memory a pass on the other queue touched
  /// earlier in the frame in a way that orders them (the semaphore carries that dependency), sorted.
  std::vector<std::vector<int>> cross;

  bool any() const { return !queue_of.empty(); }
  /// The batch that holds a schedule position.
  int batch_of(int pos) const;
  /// How many semaphore waits the frame makes (the join included).
  int wait_count() const;
  /// Whether `physical` is in cross[pos].
  bool crosses(int pos, int physical) const;
};

/// Stages a compute-only queue supports.
inline constexpr StageMask kComputeQueueStages = kStageComputeShader | kStageTransfer | kStageAllCommands;

/// A planned barrier as it is recorded on `queue` when the two queues run apart: on the compute
/// queue its source is cut to the stages and accesses that queue has (what ran on the other queue
/// is ordered by a semaphore); where `cross` (QueuePlan::crosses) its source also takes its own
/// destination stages, so that a layout transition chains after the semaphore wait, which covers them.
Barrier for_queue(Barrier b, SubmitQueue queue, bool cross);

/// The largest resource a graph may declare: a buffer's size, or a texture's bytes with every mip
/// and layer (1 TiB). With it, the byte totals of any graph that fits in memory cannot overflow.
inline constexpr std::uint64_t kMaxResourceBytes = 1ull << 40;
/// The most array layers a texture may have (what Vulkan devices commonly offer).
inline constexpr std::uint32_t kMaxLayers = 2048;
/// The largest render scale: 4 renders 16 samples per display pixel (supersampling).
inline constexpr float kMaxRenderScale = 4.0f;

struct CompileOptions {
  std::optional<Extent2D> output_size;        ///< overrides the graph's size
  std::uint32_t max_extent = 16384;           ///< largest texture dimension accepted
  std::uint64_t max_heap_bytes = 2ull << 30;  ///< heaps are split at this size (maxMemoryAllocationSize)
  bool alias = true;                          ///< place transients so that non-overlapping lifetimes share memory
  std::optional<Schedule> schedule;           ///< overrides the graph's `schedule:` when set
  std::optional<float> render_scale;          ///< overrides the graph's `render_scale` (and its largest, if lower)
  std::optional<float> max_render_scale;      ///< overrides the graph's largest render scale
  RequirementsFn requirements;                ///< empty: texel_size_model
  bool one_queue = false;                     ///< every pass on the main queue, `queue: compute` ignored
  /// The exact layout search (plan_memory) that a graph of up to 128 placed resources gets where
  /// the greedy placement leaves it short of the peak-live bound: this many nodes per placed
  /// resource (each node places one). 0: none, the greedy's layout as it is.
  std::uint64_t placement_search_nodes = 4;
};

/// Parses an output size `WxH` (each side 1..CompileOptions::max_extent); false when malformed.
bool parse_size(const std::string& s, Extent2D& out);

/// The render size of a display size at a render scale: each side rounded down, at least 1.
Extent2D render_size_of(Extent2D display, float scale);
/// The part of render-size texture `r` (of `g`) that a frame at render scale `scale` covers: its
/// full extent at the graph's largest scale, else its fractions of that scale's render size, never
/// beyond its extent. Other textures: their extent.
Extent2D render_extent_at(const ValidatedGraph& g, const ResolvedResource& r, float scale);

// Every phase takes an optional `storage`: a result of the same phase that is no longer needed
// (the previous frame's, when a graph is compiled every frame). Its arrays' buffers are reused
// for the new result, so a graph of the same shape compiled again allocates little; its contents
// are ignored, and the result is exactly what the phase gives without it.

/// Phase 1. Resolves names, versions and extents; reports every error it finds into `diags`.
ValidatedGraph validate(const GraphDesc& g, const CompileOptions& opts, Diagnostics& diags,
                        ValidatedGraph storage = {});
/// Phase 2. Keeps passes that reach an output or have side effects, and history read as @prev.
CullResult cull(const ValidatedGraph& g, CullResult storage = {});
/// Phase 3. Topological order of the live passes, ties broken by declaration order.
std::vector<int> schedule(const ValidatedGraph& g, const CullResult& c, std::vector<int> storage = {});
/// Phase 3, `schedule: memory`: a topological order of the live passes that lowers the peak of
/// live bytes (MemoryPlan::peak_live_bytes, sizes from opts.requirements). A list scheduler runs
/// next, among the ready passes, the one that leaves the fewest bytes alive (ties: fewer bytes
/// allocated, then declaration order); the declaration order is kept when it is not worse. Side
/// effects keep their relative order. Deterministic.
std::vector<int> schedule_for_memory(const ValidatedGraph& g, const CullResult& c, const CompileOptions& opts,
                                     std::vector<int> storage = {});
/// The peak of live bytes of an order, as plan_memory reports it, without placing anything.
std::uint64_t peak_live_bytes(const ValidatedGraph& g, const Lifetimes& life, const CompileOptions& opts);
/// Phase 3b. Finds the conditional passes (Conditional); reports a cached resource whose writer
/// must run every frame, or that a pass reads between its writers, into `diags` (naming `desc`'s
/// file, line and column). `order` is the schedule.
Conditional find_conditional(const GraphDesc& desc, const ValidatedGraph& g, const CullResult& c,
                             const std::vector<int>& order, Diagnostics& diags);
/// Phase 4. Physical resources and their first and last schedule positions.
Lifetimes compute_lifetimes(const ValidatedGraph& g, const CullResult& c, const std::vector<int>& order,
                            Lifetimes storage = {});
/// Phase 5. Places every non-imported physical resource in a heap.
MemoryPlan plan_memory(const ValidatedGraph& g, const Lifetimes& life, const CompileOptions& opts,
                       MemoryPlan storage = {});
/// Phase 6. Barriers before each pass and at frame end.
BarrierPlan plan_barriers(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                          const MemoryPlan& mem, BarrierPlan storage = {});
/// Phase 6 for a graph with conditional passes: the barriers of a frame that skips the positions
/// where `skip` is 1 (Conditional::skipped; empty: none), with `conditional` the positions of every
/// conditional pass (Conditional::positions). Indexed by the same positions as the full plan; a
/// skipped position has no barriers. Plans for any two skip sets chain: a cached resource starts
/// and ends every frame in one state (the layout of its last reader that runs every frame, its
/// every-frame readers seeing its contents), a frame_end barrier bringing it back when the frame
/// left it otherwise; and a transient's first user waits for whatever any plan of the previous
/// frame left in its memory.
BarrierPlan plan_barriers(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                          const MemoryPlan& mem, const std::vector<unsigned char>& conditional,
                          const std::vector<unsigned char>& skip, BarrierPlan storage = {});

/// Phase 7. Batches per queue and the semaphores between them (QueuePlan); empty when no live
/// pass is on the compute queue. `barriers` is the plan where every pass runs (the layouts it
/// starts each resource in); `conditional` as for plan_barriers: a pass that may be skipped.
QueuePlan plan_queues(const ValidatedGraph& g, const std::vector<int>& order, const Lifetimes& life,
                      const MemoryPlan& mem, const BarrierPlan& barriers, const std::vector<unsigned char>& conditional);

}  // namespace fg
