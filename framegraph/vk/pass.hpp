#pragma once
// The interface between the executor and pass implementations. A pass type's implementation is
// a factory registered in a PassLibrary under the type's name, beside the type's schema. When a
// graph is built on a device the factory makes one PassImpl per pass: it reads its params through
// the schema, resolves its slots to handles once, builds its pipelines, and then records each
// frame with the handles.

#include <vulkan/vulkan.h>

#include <algorithm>
#include <bit>
#include <functional>
#include <map>
#include <source_location>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/view.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/registry/registry.hpp"
#include "framegraph/vk/context.hpp"

namespace fg::scene {
struct Runtime;
}

namespace fg::vk {

/// One image as a pass sees it.
struct BoundImage {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;   ///< every mip (2D, or 2D_ARRAY when layers > 1)
  std::vector<VkImageView> mip_views;  ///< one per mip, for storage writes
  /// The same as 2D_ARRAY views whatever the layer count, for shaders that take a layered image
  /// (sampler2DArray, image2DArray). VK_NULL_HANDLE for imported images.
  VkImageView array_view = VK_NULL_HANDLE;
  std::vector<VkImageView> array_mip_views;
  /// Cube maps (ResourceProps::cube): a CUBE view of every mip, for samplerCube.
  VkImageView cube_view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  Format fg_format = Format::undefined;
  Extent2D extent{};
  std::uint32_t mips = 1;
  std::uint32_t layers = 1;
};

/// One buffer as a pass sees it.
struct BoundBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
};

/// Per frame: what passes need to know about time and history.
struct FrameInfo {
  std::uint64_t index = 0;  ///< the frame's number, as the caller of GpuGraph::record gives it
  int parity = 0;           ///< index & 1: which of a pass's own per-frame buffers (two in flight) to use
  double seconds = 0;       ///< scene time (index / 60)
  bool first = false;       ///< the first frame this graph records: no history holds a frame yet
  /// Which physical copy of each history resource is which: index modulo PassResources::phases().
  /// Resources are looked up by it (image(slot, phase)); phase & 1 is parity, and with no history
  /// deeper than `@prev` the two are equal.
  int phase = 0;
  /// How many frames this graph recorded before this one, up to kMaxHistoryDepth: a copy K frames
  /// old (`@prevK`) holds a frame written by this graph when K <= history_frames.
  std::uint32_t history_frames = 0;
  /// The render scale this frame renders at (GpuGraph::set_render_scale): render-size images are
  /// allocated for the graph's largest, and a frame at a lower scale writes and reads only their
  /// first PassResources::extent texels.
  float render_scale = 1.0f;
  /// The render scale of the frame before (equal to render_scale on the first frame).
  float prev_render_scale = 1.0f;
  /// The graph's display size (its output size), which render sizes are scales of.
  Extent2D display{};
  /// How many frames this graph recorded at this render scale right before this one: a
  /// render-size history copy K frames old holds this scale's pixel grid when K <= it.
  std::uint32_t frames_at_scale = 0;
};

/// Inputs and outputs are looked up apart: a type may name an input and an output alike (`color`).
enum class Side { input, output };

/// A slot of one pass resolved to the physical resource bound to it, once, when the pass is
/// created. Recording looks resources up by it, never by name. An optional slot left unbound
/// gives a handle that is not bound().
struct SlotRef {
  std::string name;  ///< the slot, for messages
  Side side = Side::input;
  int physical = -1;  ///< index into the plan's physical resources; -1: unbound
  bool bound() const { return physical >= 0; }
  explicit operator bool() const { return bound(); }
};

/// An implementation asked for a slot its type does not declare, or a required slot is unbound.
/// Like SchemaError, a problem found when the pass is created; the message names pass and slot.
class SlotError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// A pass implementation could not be created for reasons of its own (a plugin's create refused):
/// reported as an error at the pass, with `hint`, and the graph does not build.
class PassCreateError : public std::runtime_error {
 public:
  PassCreateError(const std::string& what, std::string hint) : std::runtime_error(what), hint_(std::move(hint)) {}
  const std::string& hint() const { return hint_; }

 private:
  std::string hint_;
};

/// The resources of the graph, by slot handle, for a frame phase (FrameInfo::phase).
class PassResources {
 public:
  virtual ~PassResources() = default;
  /// How many phases the resources go through before they repeat: 2, or the least common multiple
  /// of 2 and each history resource's copy count when some graph reads `@prev2` or deeper. A pass
  /// that writes descriptors once writes one per phase (ComputeSets does).
  virtual int phases() const { return 2; }
  /// nullptr for an unbound handle or a buffer.
  virtual const BoundImage* image(const SlotRef& slot, int phase) const = 0;
  /// nullptr for an unbound handle or a texture.
  virtual const BoundBuffer* buffer(const SlotRef& slot, int phase) const = 0;
  /// For a `@prev` (`@prevK`) input: whether that frame's contents are valid in this frame (false
  /// on the first frame (the first K frames) of a resource whose first-frame policy is `invalid`).
  /// True for this frame's resources; false for an unbound handle.
  virtual bool history_valid(const SlotRef& slot, const FrameInfo& frame) const = 0;
  /// The part of a slot's image this frame covers: its extent, except for a render-size image on a
  /// frame below the graph's largest render scale (FrameInfo::render_scale). Passes dispatch over
  /// it and take sizes from it, never from the image.
  virtual Extent2D extent(const SlotRef& slot, const FrameInfo& frame) const {
    const BoundImage* b = image(slot, frame.phase);
    return b ? b->extent : Extent2D{};
  }
  /// How many mips of a slot's image this frame covers: its mips, but no more than the full chain
  /// of extent() (1 + floor(log2 of the larger side), as the validator counts `mips: full`), so a
  /// frame below the largest render scale has the chain a graph compiled for that scale has. Mip
  /// k covers extent() >> k (at least 1) of the image's larger mip k. 0 for an unbound handle.
  std::uint32_t mips(const SlotRef& slot, const FrameInfo& frame) const {
    const BoundImage* b = image(slot, frame.phase);
    if (!b) return 0;
    const Extent2D e = extent(slot, frame);
    const auto full = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::bit_width(std::max(e.width, e.height))));
    return std::min(b->mips, full);
  }
  /// How many images a slot's resource can be from frame to frame beside its frame parity: the
  /// engine's ring for a per-frame import (GpuGraphOptions::per_frame_imports), 1 for the rest.
  /// A pass that writes descriptors once writes one per ring image and phase and picks this
  /// frame's with ring_position (ComputeSets does).
  virtual std::uint32_t ring_size(const SlotRef&) const { return 1; }
  /// Which image of its ring the slot's resource is this frame (image() gives it); 0 for the rest.
  virtual std::uint32_t ring_position(const SlotRef&) const { return 0; }
  /// Image `k` of the slot's ring (k < ring_size); for other resources image(slot, 0) at k 0.
  virtual const BoundImage* ring_image(const SlotRef& slot, std::uint32_t k) const {
    return k == 0 ? image(slot, 0) : nullptr;
  }
};

/// What a pass implementation records with.
struct RecordContext {
  Context& ctx;
  VkCommandBuffer cmd;
  const FrameInfo& frame;
  const PassResources& res;
  /// This frame's camera (View): the one the engine set (GpuGraph::set_view) or the one a pass
  /// that draws the G-buffer published earlier in the frame; empty when neither. Passes read it
  /// through view() and publish through publish_view().
  std::optional<View>* frame_view = nullptr;

  /// The part of a slot's image this frame covers (PassResources::extent).
  Extent2D extent(const SlotRef& slot) const { return res.extent(slot, frame); }
  /// How many of a slot's mips this frame covers (PassResources::mips).
  std::uint32_t mips(const SlotRef& slot) const { return res.mips(slot, frame); }
  /// This frame's view, or nullptr when the frame has none.
  const View* view() const { return frame_view && *frame_view ? &**frame_view : nullptr; }
  /// Makes `v` this frame's view for the passes recorded after this one (a G-buffer pass).
  void publish_view(const View& v) const {
    if (frame_view) *frame_view = v;
  }
};

/// A pass type's implementation for one pass of one graph.
class PassImpl {
 public:
  virtual ~PassImpl() = default;
  virtual void record(RecordContext& rc) = 0;
};

/// A pass's bound slots: slot name -> physical resource, for inputs and for outputs.
struct PassSlots {
  std::map<std::string, int, std::less<>> inputs;
  std::map<std::string, int, std::less<>> outputs;
};

/// What a factory gets: the device, the pass as compiled, its typed params, its slots and the
/// graph's resources.
struct CreateContext {
  Context& ctx;
  const ResolvedPass& pass;
  const PassType& type;
  const Params& params;
  const PassSlots& slots;
  const PassResources& res;
  /// The scene (GpuGraphOptions::runtime): what the scene passes draw, the cameras every pass
  /// reads this frame's matrices from. Null when the graph was built without one.
  scene::Runtime* runtime = nullptr;

  /// The resource bound to input `slot`. Throws SlotError naming the pass, the slot and the
  /// line of the implementation that asked (`at`) when the type declares no such input or
  /// nothing is bound to it.
  SlotRef input(std::string_view slot, std::source_location at = std::source_location::current()) const;
  /// The same for an optional input; unbound gives a handle that is not bound().
  SlotRef optional_input(std::string_view slot, std::source_location at = std::source_location::current()) const;
  SlotRef output(std::string_view slot, std::source_location at = std::source_location::current()) const;
  SlotRef optional_output(std::string_view slot, std::source_location at = std::source_location::current()) const;
  /// The image behind a bound handle on parity 0 (formats and extents are the same on both).
  /// Throws SlotError when the handle is unbound or not a texture.
  const BoundImage& image(const SlotRef& slot) const;

 private:
  SlotRef resolve(std::string_view slot, Side side, bool required, const std::source_location& at) const;
};

using PassFactory = std::function<std::unique_ptr<PassImpl>(CreateContext&)>;

/// The library is built wrongly: an implementation for a type with no schema, one registered
/// twice, or an enum map that leaves a choice unmapped. Thrown when the implementation is added.
class RegistrationError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Pass types' schemas and, for those implemented, their implementations.
class PassLibrary {
 public:
  /// What an implementation declares beside its factory.
  struct Implementation {
    PassFactory create;
    std::vector<EnumMap> enums;  ///< one per enum param: every choice to a shader constant
  };

  PassLibrary() = default;
  explicit PassLibrary(Registry schemas) : schemas_(std::move(schemas)) {}

  /// Implements `type`, which schemas() must hold. Throws RegistrationError when it does not,
  /// when the type is implemented already, or when `enums` does not map every choice of every
  /// enum param of the type (enum_map_problems).
  void add(const std::string& type, PassFactory create, std::vector<EnumMap> enums = {});
  /// Adds a schema (callback passes and plugins); false when the name is taken.
  bool add_schema(PassType type) { return schemas_.add(std::move(type)); }

  const Registry& schemas() const { return schemas_; }
  const Implementation* find(const std::string& type) const;
  /// Names of the implemented types.
  std::vector<std::string> implemented() const;

 private:
  Registry schemas_;
  std::map<std::string, Implementation> impls_;
};

}  // namespace fg::vk
