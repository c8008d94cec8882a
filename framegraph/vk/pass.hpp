#pragma once
// The interface between the executor and pass implementations. A pass type's implementation is
// a factory registered under the type's name; it builds a PassImpl once the graph's images exist
// and records it into the frame's command buffer.

#include <vulkan/vulkan.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/compile.hpp"
#include "framegraph/vk/context.hpp"

namespace fg::vk {

/// One image as a pass sees it.
struct BoundImage {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;   ///< every mip
  std::vector<VkImageView> mip_views;  ///< one per mip, for storage writes
  VkFormat format = VK_FORMAT_UNDEFINED;
  Format fg_format = Format::undefined;
  Extent2D extent{};
  std::uint32_t mips = 1;
};

/// One buffer as a pass sees it.
struct BoundBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
};

/// Per frame: what passes need to know about time and history.
struct FrameInfo {
  std::uint64_t index = 0;  ///< frames since the graph was built
  int parity = 0;           ///< which physical copy of each history resource is current
  double seconds = 0;       ///< scene time (index / 60)
};

/// Inputs and outputs are looked up apart: a type may name an input and an output alike (`color`).
enum class Side { input, output };

/// Looks up the resources bound to a pass's accesses, by slot name (typed passes) or resource
/// name (abstract ones), for a frame parity.
class PassResources {
 public:
  virtual ~PassResources() = default;
  virtual const BoundImage* image(const std::string& slot_or_name, int parity, Side side) const = 0;
  virtual const BoundBuffer* buffer(const std::string& slot_or_name, int parity, Side side) const = 0;
  /// For a `@prev` input: whether last frame's contents are valid in this frame (false on the
  /// first frame of a resource whose first-frame policy is `invalid`).
  virtual bool history_valid(const std::string& slot_or_name, const FrameInfo& frame) const = 0;
};

/// What a pass implementation records with.
struct RecordContext {
  Context& ctx;
  VkCommandBuffer cmd;
  const FrameInfo& frame;
  const PassResources& res;
};

/// A pass type's implementation for one pass of one graph.
class PassImpl {
 public:
  virtual ~PassImpl() = default;
  virtual void record(RecordContext& rc) = 0;
};

/// What a factory gets: the device, the pass as compiled, its params and its resources.
struct CreateContext {
  Context& ctx;
  const ResolvedPass& pass;
  const std::map<std::string, ParamValue>& params;
  const PassResources& res;
  void* user = nullptr;  ///< set by the runner (the scene, for scene passes)
};

using PassFactory = std::function<std::unique_ptr<PassImpl>(CreateContext&)>;

/// Pass implementations by type name.
class PassLibrary {
 public:
  void add(const std::string& type, PassFactory f) { factories_[type] = std::move(f); }
  const PassFactory* find(const std::string& type) const {
    auto it = factories_.find(type);
    return it == factories_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, PassFactory> factories_;
};

/// A param value by name with a fallback (params are complete after the registry, but a pass
/// declared from C++ may skip them).
double param_number(const std::map<std::string, ParamValue>& p, const std::string& name, double fallback);
std::string param_string(const std::map<std::string, ParamValue>& p, const std::string& name,
                         const std::string& fallback);
bool param_bool(const std::map<std::string, ParamValue>& p, const std::string& name, bool fallback);

}  // namespace fg::vk
