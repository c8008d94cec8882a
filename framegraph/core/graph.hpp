#pragma once
// The graph description: what the user declares. Plain data; GraphBuilder fills it, the YAML
// loader fills it through GraphBuilder, and compile() turns it into a plan.

#include <cstdint>
#include <map>
#include <string>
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

/// A texture's extent: absolute, or a scale of the output (`relative_to` empty) or of another
/// resource's resolved extent.
struct ExtentDesc {
  bool relative = true;
  Extent2D absolute{};
  float scale_x = 1.0f;
  float scale_y = 1.0f;
  Name relative_to;  ///< empty: the graph's output size
  /// A relative extent that rounds down to 0 becomes 1 instead of an error (a pass's quarter-size
  /// scratch image of a 1x1 target).
  bool at_least_one = false;

  static ExtentDesc fixed(std::uint32_t w, std::uint32_t h) { return {false, {w, h}, 1, 1, {}}; }
  static ExtentDesc output_scale(float s) { return {true, {}, s, s, {}}; }
  static ExtentDesc scale_of(std::string resource, float s) { return {true, {}, s, s, std::move(resource)}; }
};

/// What the first frame finds in a history resource's `@prev` copy.
enum class FirstFrame : std::uint8_t {
  clear,    ///< cleared to zero before the first read
  invalid,  ///< contents undefined; the reading pass is told to reset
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
  bool history = false;            ///< readable as `name@prev`
  bool imported = false;           ///< owned by the engine
  bool exported = false;           ///< kept for the engine after the frame
  FirstFrame first_frame = FirstFrame::invalid;
  ExternalState entry;        ///< imported: state on entry
  ExternalState exit;         ///< imported/exported: state wanted at frame end (undefined: leave as is)
  bool keep_contents = true;  ///< imported: contents on entry matter
};

/// One resource the graph knows.
struct ResourceDesc : ResourceProps {
  Name name;
  ExtentDesc extent;       ///< textures
  std::uint32_t mips = 1;  ///< 0: the full chain
  /// A loader already reported a problem with this resource (an unknown format, say); validation
  /// skips its own checks of the same fields so one mistake gives one error.
  bool reported = false;
  SourceLoc loc;
};

/// A typed parameter value.
struct ParamValue {
  using Vec = std::vector<double>;
  std::variant<bool, std::int64_t, double, std::string, Vec> value;
  SourceLoc loc;
};

/// One access of a pass to a resource. `prev` reads last frame's contents of a history resource.
struct PassAccess {
  Name resource;
  Access access = Access::sampled;
  bool prev = false;
  /// Where `resource` was in GraphDesc::resources when the access was declared by handle
  /// (GraphBuilder, ResourceHandle); -1 otherwise. Only a hint: validation takes it when that
  /// resource still has this name, and looks the name up otherwise, so editing a description
  /// never needs to keep it right.
  std::int32_t declared_index = -1;
  Symbol slot;  ///< the slot name for typed passes; empty for abstract ones
  SourceLoc loc;
};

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
  std::map<std::string, ParamValue> params;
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
static_assert(sizeof(PassDesc) == 152, "a field was added to PassDesc: reset it in GraphBuilder::next_pass");
static_assert(sizeof(PassAccess) == 40, "a field was added to PassAccess: set it in the builder's add_access");
#endif

/// A whole graph: resources, passes in declaration order, and the outputs that keep passes alive.
struct GraphDesc {
  Extent2D output_size{1920, 1080};
  std::vector<ResourceDesc> resources;
  std::vector<PassDesc> passes;
  std::vector<std::string> outputs;
  std::vector<SourceLoc> output_locs;  ///< parallel to outputs; may be shorter
  std::string source;                  ///< the file it came from, if any

  const ResourceDesc* find_resource(const std::string& name) const;
  ResourceDesc* find_resource(const std::string& name);
};

}  // namespace fg
