// taa and taa.fast on Vulkan: one compute dispatch per frame over graph-owned history
// (taa_out@prev). Both shaders share bindings, flags and rejection (shaders/taa/taa_common.glsl).
#include <cstring>

#include "fg_passes_vk_shaders.hpp"
#include "framegraph/vk/compute.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::passes {
namespace {

struct TaaPush {
  std::int32_t history_filter;
  std::int32_t rectification;
  float gamma;
  float blend;
  std::int32_t flags;
  float disocclusion;
};

// The kTaa* flags of shaders/taa/taa_common.glsl.
enum TaaFlag : std::int32_t {
  kLuma = 1,
  kDilate = 2,
  kHistoryValid = 4,
  kHasDepth = 8,
  kHasMotion = 16,
  kHasDepthHistory = 32,
  kMotionDepth = 64,
};

// A motion target with a third channel carries the surface's reverse-Z depth last frame.
bool motion_has_depth(vk::CreateContext& cc) {
  const auto* m = cc.res.image("motion", 0, vk::Side::input);
  return m && (m->fg_format == Format::rgba16f || m->fg_format == Format::rgba32f);
}

// The bindings both shaders declare, in binding order. Optional inputs fall back to `color`.
std::vector<vk::ComputeBinding> taa_bindings() {
  return {{"color", vk::ComputeBinding::Kind::sampled},
          {"history", vk::ComputeBinding::Kind::sampled},
          {"depth", vk::ComputeBinding::Kind::sampled, 0, "color"},
          {"motion", vk::ComputeBinding::Kind::sampled, 0, "color"},
          {"color", vk::ComputeBinding::Kind::storage_image},
          {"depth_history", vk::ComputeBinding::Kind::sampled, 0, "color"}};
}

// The flags known when the pass is created.
std::int32_t static_flags(vk::CreateContext& cc) {
  return (vk::param_bool(cc.params, "luma_weighting", true) ? kLuma : 0) |
         (vk::param_bool(cc.params, "dilate_motion", true) ? kDilate : 0) |
         (cc.res.image("depth", 0, vk::Side::input) ? kHasDepth : 0) |
         (cc.res.image("motion", 0, vk::Side::input) ? kHasMotion : 0) | (motion_has_depth(cc) ? kMotionDepth : 0);
}

// First frame (policy `invalid`) or no history: the output is this frame's colour. Last frame's
// depth is used only once it holds a frame (bound, and valid on this frame).
std::int32_t frame_flags(vk::RecordContext& rc) {
  const bool depth_history =
      rc.res.image("depth_history", 0, vk::Side::input) && rc.res.history_valid("depth_history", rc.frame);
  return (rc.res.history_valid("history", rc.frame) ? kHistoryValid : 0) | (depth_history ? kHasDepthHistory : 0);
}

// A TAA compute pass with push constants `Push` (which has `flags` and `disocclusion`): the
// flags known at creation plus, each frame, whether history and last frame's depth hold a frame.
template <typename Push>
class TaaPass : public vk::ComputePass {
 public:
  TaaPass(vk::CreateContext& cc, const std::string& shader)
      : ComputePass(cc, vk::shaders::fg_passes_vk(shader), taa_bindings(), sizeof(Push), "color") {
    push_.disocclusion = static_cast<float>(vk::param_number(cc.params, "disocclusion", 0.01));
    push_.flags = static_flags(cc);
  }
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    Push p = push_;
    p.flags |= frame_flags(rc);
    std::memcpy(push.data(), &p, sizeof(p));
  }

 protected:
  Push push_{};
};

class Taa : public TaaPass<TaaPush> {
 public:
  explicit Taa(vk::CreateContext& cc) : TaaPass(cc, "taa/taa.comp") {
    const auto filter = vk::param_string(cc.params, "history_filter", "catmull_rom");
    const auto rect = vk::param_string(cc.params, "rectification", "variance_clip");
    push_.history_filter = filter == "bilinear" ? 0 : 1;
    push_.rectification = rect == "none" ? 0 : rect == "aabb_clamp" ? 1 : rect == "aabb_clip" ? 2 : 3;
    push_.gamma = static_cast<float>(vk::param_number(cc.params, "variance_gamma", 1.25));
    push_.blend = static_cast<float>(vk::param_number(cc.params, "blend", 0.1));
  }
};

struct TaaFastPush {
  float feedback_min;
  float feedback_max;
  std::int32_t flags;
  float disocclusion;
};

class TaaFast : public TaaPass<TaaFastPush> {
 public:
  explicit TaaFast(vk::CreateContext& cc) : TaaPass(cc, "taa/taa_fast.comp") {
    push_.feedback_min = static_cast<float>(vk::param_number(cc.params, "feedback_min", 0.88));
    push_.feedback_max = static_cast<float>(vk::param_number(cc.params, "feedback_max", 0.97));
  }
};

}  // namespace

void register_taa_vk(vk::PassLibrary& lib) {
  lib.add("taa", [](vk::CreateContext& cc) { return std::make_unique<Taa>(cc); });
  lib.add("taa.fast", [](vk::CreateContext& cc) { return std::make_unique<TaaFast>(cc); });
}

}  // namespace fg::passes
