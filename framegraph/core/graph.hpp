#pragma once
// The graph description: what the user declares. Plain data; GraphBuilder fills it, the YAML
// loader fills it through GraphBuilder, and compile() turns it into a plan.

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "framegraph/core/access.hpp"
#include "framegraph/core/arena.hpp"
#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/format.hpp"
#include "framegraph/core/name.hpp"

namespace fg {

enum class ResourceKind : std::uint8_t { texture, buffer };

/// A 2D extent in texels.
struct Extent2D {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  bool operator==(const Extent2D&) const = default;
};

/// Which of a graph's two sizes a texture's extent follows. A graph has a display size (its
/// `size`, the output's) and a render size, the display size times `render_scale`: the scene and
/// what works on it render there, and an upscaler writes the display size from it.
enum class Resolution : std::uint8_t {
  fixed,    ///< an absolute extent (a probe's faces, a lookup table): either size's passes read it
  display,  ///< a scale of the display size
  render,   ///< a scale of the render size
};
const char* to_string(Resolution r);

/// A texture's extent: absolute, or a scale of the display size (`relative_to` empty, `render`
/// false), of the render size (`render`) or of another resource's resolved extent.
struct ExtentDesc {
  bool relative = true;
  Extent2D absolute{};
  float scale_x = 1.0f;
  float scale_y = 1.0f;
  Name relative_to;  ///< empty: the graph's output size
  /// A relative extent that rounds down to 0 becomes 1 instead of an error (a pass's quarter-size
  /// scratch image of a 1x1 target).
  bool at_least_one = false;
  /// With `relative_to` empty: a scale of the render size instead of the display size.
  bool render = false;

  static ExtentDesc fixed(std::uint32_t w, std::uint32_t h) { return {false, {w, h}, 1, 1, {}}; }
  static ExtentDesc output_scale(float s) { return {true, {}, s, s, {}}; }
  static ExtentDesc scale_of(std::string resource, float s) { return {true, {}, s, s, std::move(resource)}; }
};

/// The deepest history a graph may read: `name@prev3`, the contents of three frames ago. Each
/// frame deeper keeps one more full copy of the resource alive all frame, and the backend binds
/// copies by the frame's phase, the frame index modulo the least common multiple of 2 and every
/// resource's copy count (12 at most with 2, 3 and 4 copies): deeper would cost more memory and
/// descriptor sets than the few temporal filters that look further back are worth.
inline constexpr std::uint32_t kMaxHistoryDepth = 3;

/// What the first frames find in a history resource's `@prev` (or `@prevK`) copy: on frame f,
/// every copy older than f frames was never written.
enum class FirstFrame : std::uint8_t {
  clear,    ///< cleared to zero before the first read
  invalid,  ///< contents undefined; the reading pass is told to reset
};

/// When the writers of a cached resource run again after the frame that first wrote it.
enum class CacheUpdate : std::uint8_t {
  on_change,  ///< when invalidated: explicitly, by a resize, or by a param change of a pass it depends on
  once,       ///< never again, unless invalidated explicitly or the graph is made anew
  every,      ///< every `every` frames, and whenever invalidated as for on_change
};

/// How an imported resource enters and leaves the graph (engine-owned images).
struct ExternalState {
  Layout layout = Layout::undefined;
  StageMask stages = kStageNone;
  AccessMask access = kAccessNone;
};

/// What a resource is, as declared and as resolved alike: everything but its name, extent and mip
/// count, which the compiler resolves. ResolvedResource copies this part whole, so a new field
/// is added here once.
struct ResourceProps {
  ResourceKind kind = ResourceKind::texture;
  Format format = Format::undefined;
  std::uint32_t layers = 1;
  std::uint64_t buffer_bytes = 0;  ///< buffers
  bool history = false;            ///< readable as `name@prev` (and `name@prevK`, K <= kMaxHistoryDepth)
  bool imported = false;           ///< owned by the engine
  bool exported = false;           ///< kept for the engine after the frame
  FirstFrame first_frame = FirstFrame::invalid;
  ExternalState entry;        ///< imported: state on entry
  ExternalState exit;         ///< imported/exported: state wanted at frame end (undefined: leave as is)
  bool keep_contents = true;  ///< imported: contents on entry matter
  /// Textures: a cube map, six square layers (+X, -X, +Y, -Y, +Z, -Z) that shaders sample as
  /// samplerCube; validation checks the layers and the extent.
  bool cube = false;
  /// Kept across frames, one copy in memory of its own, and written only on frames where it is
  /// stale: its writers, and the passes only they need, are then conditional (plan.hpp).
  bool cached = false;
  CacheUpdate update = CacheUpdate::on_change;  ///< cached: when it goes stale besides the first frame
  std::uint32_t every = 0;                      ///< cached, CacheUpdate::every: the period in frames
};

/// One resource the graph knows.
struct ResourceDesc : ResourceProps {
  Name name;
  /// A loader already reported a problem with this resource (an unknown format, say); validation
  /// skips its own checks of the same fields so one mistake gives one error. Beside the name, in
  /// the bytes before the extent's 4-byte alignment, where it takes no room of its own.
  bool reported = false;
  ExtentDesc extent;       ///< textures
  std::uint32_t mips = 1;  ///< 0: the full chain
  SourceLoc loc;
};

/// A typed parameter value.
struct ParamValue {
  using Vec = std::vector<double>;
  std::variant<bool, std::int64_t, double, std::string, Vec> value;
  SourceLoc loc;
};

/// A pass's params: a std::map from name to value, held behind one pointer. A pass without params,
/// as most passes of a graph generated in C++ are, costs 8 bytes instead of a map's 48; a graph
/// holds one per pass. Reads and writes as the map does (find, at, operator[], insert, erase,
/// iteration in name order), converts to `const std::map&` for functions that take one, and
/// copies deeply. An empty ParamMap's iterators are value-initialized ones, which compare equal.
class ParamMap {
 public:
  using Map = std::map<std::string, ParamValue>;
  using key_type = Map::key_type;
  using mapped_type = Map::mapped_type;
  using value_type = Map::value_type;
  using size_type = Map::size_type;
  using iterator = Map::iterator;
  using const_iterator = Map::const_iterator;
  using node_type = Map::node_type;

  ParamMap() = default;
  ParamMap(Map m) { *this = std::move(m); }  // NOLINT(google-explicit-constructor)
  ParamMap(std::initializer_list<value_type> values) : ParamMap(Map(values)) {}
  ParamMap(const ParamMap& o) : map_(o.empty() ? nullptr : std::make_unique<Map>(*o.map_)) {}
  ParamMap(ParamMap&&) noexcept = default;
  ParamMap& operator=(const ParamMap& o) {
    if (this != &o) *this = Map(o.map());
    return *this;
  }
  ParamMap& operator=(ParamMap&&) noexcept = default;
  ParamMap& operator=(Map m) {
    if (m.empty())
      clear();
    else
      map() = std::move(m);
    return *this;
  }
  ~ParamMap() = default;

  /// The map itself; the mutable one is made on first use.
  const Map& map() const { return map_ ? *map_ : empty_map(); }
  Map& map() {
    if (!map_) map_ = std::make_unique<Map>();
    return *map_;
  }
  operator const Map&() const { return map(); }  // NOLINT(google-explicit-constructor)

  bool empty() const { return !map_ || map_->empty(); }
  size_type size() const { return map_ ? map_->size() : 0; }
  /// Empties it; the map's own allocation stays for the next params (a recycled pass).
  void clear() noexcept {
    if (map_) map_->clear();
  }

  iterator begin() { return map_ ? map_->begin() : iterator(); }
  iterator end() { return map_ ? map_->end() : iterator(); }
  const_iterator begin() const { return map_ ? map_->cbegin() : const_iterator(); }
  const_iterator end() const { return map_ ? map_->cend() : const_iterator(); }
  const_iterator cbegin() const { return begin(); }
  const_iterator cend() const { return end(); }

  iterator find(const std::string& key) { return map_ ? map_->find(key) : iterator(); }
  const_iterator find(const std::string& key) const { return map_ ? map_->find(key) : const_iterator(); }
  size_type count(const std::string& key) const { return map_ ? map_->count(key) : 0; }
  bool contains(const std::string& key) const { return map_ && map_->contains(key); }
  ParamValue& at(const std::string& key) { return const_cast<ParamValue&>(std::as_const(*this).at(key)); }
  const ParamValue& at(const std::string& key) const { return map().at(key); }
  ParamValue& operator[](const std::string& key) { return map()[key]; }
  ParamValue& operator[](std::string&& key) { return map()[std::move(key)]; }

  std::pair<iterator, bool> insert(const value_type& v) { return map().insert(v); }
  std::pair<iterator, bool> insert(value_type&& v) { return map().insert(std::move(v)); }
  Map::insert_return_type insert(node_type&& node) { return map().insert(std::move(node)); }
  template <typename... Args>
  std::pair<iterator, bool> emplace(Args&&... args) {
    return map().emplace(std::forward<Args>(args)...);
  }
  template <typename V>
  std::pair<iterator, bool> insert_or_assign(const std::string& key, V&& v) {
    return map().insert_or_assign(key, std::forward<V>(v));
  }
  size_type erase(const std::string& key) { return map_ ? map_->erase(key) : 0; }
  iterator erase(const_iterator it) { return map_->erase(it); }

 private:
  static const Map& empty_map() {
    static const Map kEmpty;
    return kEmpty;
  }
  std::unique_ptr<Map> map_;  ///< null: no params
};

/// One access of a pass to a resource. `prev` reads an earlier frame's contents of a history
/// resource: how many frames back (0: this frame's, 1: `@prev`, K: `@prevK`); validation refuses
/// more than kMaxHistoryDepth.
struct PassAccess {
  Name resource;
  Access access = Access::sampled;
  std::uint8_t prev = 0;
  /// Where `resource` was in GraphDesc::resources when the access was declared by handle
  /// (GraphBuilder, ResourceHandle); -1 otherwise. Only a hint: validation takes it when that
  /// resource still has this name, and looks the name up otherwise, so editing a description
  /// never needs to keep it right.
  std::int32_t declared_index = -1;
  Symbol slot;  ///< the slot name for typed passes; empty for abstract ones
  SourceLoc loc;
};

/// A reference as graphs write it, split: `name` (frames 0), `name@prev` (1) or `name@prevK` (K,
/// read as 255 past that). Anything else, `name@prev0` included, is all name.
struct HistoryRef {
  std::string_view name;
  std::uint32_t frames = 0;
};
HistoryRef split_history_ref(std::string_view ref);
/// The suffix that reads `frames` frames back: "" (0), "@prev" (1), "@prevK".
std::string history_suffix(std::uint32_t frames);

/// A resource as GraphBuilder declared it: its index in the description. Accesses declared
/// through one skip validation's name lookup (PassAccess::declared_index).
struct ResourceHandle {
  int index = -1;
};

/// A pass's reads or writes: a std::vector on an ArenaAllocator. A GraphBuilder makes them in
/// its arena (arena.hpp), one heap allocation for many lists; made otherwise, or copied, a list
/// uses the heap.
using AccessList = std::vector<PassAccess, ArenaAllocator<PassAccess>>;

/// One pass: a name, a type (a registry key; empty for an abstract pass), params and accesses.
struct PassDesc {
  Name name;
  Symbol type;  ///< a registry key: one interned id, shared by every pass of the type
  /// Submitted on the compute queue (async compute) rather than the main queue. Only a compute
  /// pass (no colour or depth attachment) may ask for it; the plan then carries the cross-queue
  /// synchronisation (QueuePlan). Beside the type, in bytes the alignment leaves free.
  bool async_compute = false;
  ParamMap params;
  AccessList reads;
  AccessList writes;
  Queue queue = Queue::compute;  // beside the flags, where it takes no room of its own
  bool side_effect = false;      ///< kept even when nothing reads its outputs
  /// Runs as a bypass (each output gets the input of the same slot, else is cleared) even when its
  /// type is implemented: a pass the scene does not need whose output must still be written.
  bool bypass = false;
  /// A loader already reported this pass as invalid and kept it with neutral accesses, so that
  /// validation still sees its dependencies; format and layout checks skip it.
  bool reported = false;
  SourceLoc loc;
};

// GraphBuilder's recycling constructor resets a recycled resource or pass field by field
// (builder.cpp). These checks, on the usual 64-bit ABI, stop the build when a field is added, so
// that it is reset there too.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(ResourceDesc) == 128,
              "a field was added to ResourceDesc: reset it in GraphBuilder::next_resource");
static_assert(sizeof(PassDesc) == 112, "a field was added to PassDesc: reset it in GraphBuilder::next_pass");
static_assert(sizeof(PassAccess) == 40, "a field was added to PassAccess: set it in the builder's add_access");
#endif

/// A whole graph: resources, passes in declaration order, and the outputs that keep passes alive.
/// How the compiler orders passes that do not depend on each other (the pipeline's `schedule:`).
enum class Schedule : std::uint8_t {
  declaration,  ///< the declaration order, topologically sorted (the default)
  memory,       ///< reordered to lower the peak of live bytes, never above the declaration order's
};

struct GraphDesc {
  Extent2D output_size{1920, 1080};  ///< the display size
  /// The render size is the display size times this (each side rounded down, at least 1).
  float render_scale = 1.0f;
  /// The largest render scale the graph may be switched to while it runs (dynamic resolution):
  /// render-size images are allocated at it. 0: `render_scale`.
  float max_render_scale = 0.0f;
  SourceLoc render_scale_loc;
  Schedule schedule = Schedule::declaration;  ///< CompileOptions::schedule overrides it
  std::vector<ResourceDesc> resources;
  std::vector<PassDesc> passes;
  std::vector<std::string> outputs;
  std::vector<SourceLoc> output_locs;  ///< parallel to outputs; may be shorter
  std::string source;                  ///< the file it came from, if any

  const ResourceDesc* find_resource(const std::string& name) const;
  ResourceDesc* find_resource(const std::string& name);
  /// Which size a resource's extent follows, through its `relative_to` chain (fixed for buffers
  /// and for a chain that does not end: validation reports that).
  Resolution resolution_of(const ResourceDesc& r) const;
  float allocated_render_scale() const { return max_render_scale > 0 ? max_render_scale : render_scale; }
};

}  // namespace fg
