// taa and taa.fast on Vulkan: one compute dispatch per frame over graph-owned history
// (taa_out@prev). Both shaders share bindings, flags and rejection (shaders/taa/taa_common.glsl);
// push constants, flags and enum values are shaders/taa/taa_interface.h, included by both sides.
#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

#include "framegraph/vk/compute.hpp"
#include "passes/taa/taa_params.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/taa/taa_interface.h"
#include "taa_shaders.hpp"

namespace fg::passes {
namespace {

using namespace taa_params;

using vk::ComputeBinding;
using Kind = vk::ComputeBinding::Kind;

// The slots both types read, resolved once.
struct TaaSlots {
  explicit TaaSlots(vk::CreateContext& cc)
      : color(cc.input("color")),
        history(cc.input("history")),
        depth(cc.optional_input("depth")),
        motion(cc.optional_input("motion")),
        depth_history(cc.optional_input("depth_history")),
        out(cc.output("color")) {}
  vk::SlotRef color, history, depth, motion, depth_history, out;

  // The bindings both shaders declare, in binding order. Optional inputs fall back to `color`.
  std::vector<ComputeBinding> bindings() const {
    return {{color, Kind::sampled},          {history, Kind::sampled},     {depth, Kind::sampled, 0, color},
            {motion, Kind::sampled, 0, color}, {out, Kind::storage_image}, {depth_history, Kind::sampled, 0, color}};
  }
};

// The flags known when the pass is created. A motion target with a third channel carries the
// surface's reverse-Z depth last frame.
std::int32_t static_flags(vk::CreateContext& cc, const TaaSlots& s) {
  const bool motion_depth = s.motion && (cc.image(s.motion).fg_format == Format::rgba16f ||
                                         cc.image(s.motion).fg_format == Format::rgba32f);
  return (cc.params[kLumaWeighting] ? gpu::kTaaLuma : 0) |
         (cc.params[kDilateMotion] ? gpu::kTaaDilate : 0) | (s.depth ? gpu::kTaaHasDepth : 0) |
         (s.motion ? gpu::kTaaHasMotion : 0) | (motion_depth ? gpu::kTaaMotionDepth : 0);
}

// Specialization constant 0 of both shaders: the flags known at creation, with whether a last
// frame's depth is bound.
vk::SpecConstants static_spec(vk::CreateContext& cc, const TaaSlots& s) {
  return {static_cast<std::uint32_t>(static_flags(cc, s) | (s.depth_history ? gpu::kTaaDepthHistoryBound : 0))};
}

// A TAA compute pass with push constants `Push` (which has `flags` and `disocclusion`): the
// flags known at creation plus, each frame, whether history and last frame's depth hold a frame
// (first frame with policy `invalid`: the output is this frame's colour; last frame's depth is
// used only once it holds a frame).
template <typename Push>
class TaaPass : public vk::ComputePass {
 public:
  TaaPass(vk::CreateContext& cc, const TaaSlots& s, std::span<const std::uint32_t> spirv, const vk::SpecConstants& spec)
      : ComputePass(cc, spirv, s.bindings(), sizeof(Push), s.out, 0, spec),
        slots_(s) {
    push_.disocclusion = cc.params[kDisocclusion];
    push_.flags = static_flags(cc, s);
  }
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    Push p = push_;
    if constexpr (requires { p.jitter; }) {
      // The jitter this frame was drawn with, from its view (the engine's, or the one our G-buffer
      // published); a frame without a view is taken as unjittered.
      const View* view = rc.view();
      p.jitter = view ? glm::vec2(view->jitter_px[0], view->jitter_px[1]) : glm::vec2(0.0f);
    }
    if (rc.res.history_valid(slots_.history, rc.frame)) p.flags |= gpu::kTaaHistoryValid;
    if (rc.res.history_valid(slots_.depth_history, rc.frame)) p.flags |= gpu::kTaaHasDepthHistory;
    std::memcpy(push.data(), &p, sizeof(p));
  }

 protected:
  TaaSlots slots_;
  Push push_{};
};

class Taa : public TaaPass<gpu::TaaPush> {
 public:
  explicit Taa(vk::CreateContext& cc) : Taa(cc, TaaSlots(cc)) {}

 private:
  Taa(vk::CreateContext& cc, const TaaSlots& s) : TaaPass(cc, s, shaders::taa::taa_comp(), spec(cc, s)) {
    push_.history_filter = cc.params[kHistoryFilter];
    push_.rectification = cc.params[kRectification];
    push_.gamma = cc.params[kVarianceGamma];
    push_.blend = cc.params[kBlend];
    push_.reconstruction = cc.params[kReconstruction];
    push_.motion_blend = cc.params[kMotionBlend];
    push_.cubic_a = static_cast<float>(-0.5 - 0.5 * cc.params[kHistorySharpness]);
  }
  // Constants 1 to 3: the filter, the rectification and the reconstruction.
  static vk::SpecConstants spec(vk::CreateContext& cc, const TaaSlots& s) {
    auto v = static_spec(cc, s);
    for (const auto key : {kHistoryFilter, kRectification, kReconstruction})
      v.push_back(static_cast<std::uint32_t>(cc.params[key]));
    return v;
  }
};

class TaaFast : public TaaPass<gpu::TaaFastPush> {
 public:
  explicit TaaFast(vk::CreateContext& cc) : TaaFast(cc, TaaSlots(cc)) {}

 private:
  TaaFast(vk::CreateContext& cc, const TaaSlots& s) : TaaPass(cc, s, shaders::taa::taa_fast_comp(), static_spec(cc, s)) {
    push_.feedback_min = cc.params[kFeedbackMin];
    push_.feedback_max = cc.params[kFeedbackMax];
  }
};

// The upscaler: TAA's slots (this frame at the render size) plus a display-size depth output.
class TaaUpscale : public vk::ComputePass {
 public:
  explicit TaaUpscale(vk::CreateContext& cc)
      : TaaUpscale(cc, TaaSlots(cc), cc.optional_output("depth"),
                   {cc.optional_input("color_history"), cc.optional_input("color_history2"),
                    cc.optional_input("motion_history"), cc.optional_input("color_history3"),
                    cc.optional_input("motion_history2")}) {}

  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    gpu::TaaUpscalePush p = push_;
    const View* view = rc.view();
    p.jitter = view ? glm::vec2(view->jitter_px[0], view->jitter_px[1]) : glm::vec2(0.0f);
    p.prev_jitter = view ? glm::vec2(view->prev_jitter_px[0], view->prev_jitter_px[1]) : glm::vec2(0.0f);
    // No view carries the older frames' jitters: each frame's is remembered as it is recorded,
    // by frame number (a frame recorded again overwrites its own). `back` frames before this one:
    // whether it was recorded, and its jitter (0 when not).
    jitters_[rc.frame.index % jitters_.size()] = {rc.frame.index, p.jitter};
    const auto jitter_back = [&](std::uint64_t back, glm::vec2& jitter) {
      const auto& e = jitters_[(rc.frame.index + jitters_.size() - back) % jitters_.size()];
      const bool known = rc.frame.index >= back && e.first == rc.frame.index - back;
      jitter = known ? e.second : glm::vec2(0.0f);
      return known;
    };
    const bool known = jitter_back(2, p.prev2_jitter);
    const bool known3 = jitter_back(3, p.prev3_jitter);
    const Extent2D render = rc.extent(slots_.color);
    const Extent2D display = rc.extent(slots_.out);
    p.render_size = glm::vec2(static_cast<float>(render.width), static_cast<float>(render.height));
    p.display_size = glm::vec2(static_cast<float>(display.width), static_cast<float>(display.height));
    // The weight of one sample per display pixel: the kernel's integral. History keeps at most
    // (1 / blend - 1) of it, as many samples as TAA keeps at the display size; below it each frame
    // brings fewer, so history spans more frames (measured better than as many frames: at rest
    // the samples are what converges, and under motion motion_blend shortens it).
    p.frame_weight = p.kernel == gpu::kTaaKernelBox ? 1.0f : 2.0f * 3.14159265f * p.sigma * p.sigma;
    if (rc.res.history_valid(slots_.history, rc.frame)) p.flags |= gpu::kTaaHistoryValid;
    if (rc.res.history_valid(slots_.depth_history, rc.frame)) p.flags |= gpu::kTaaHasDepthHistory;
    if (rc.res.history_valid(earlier_.color, rc.frame)) p.flags |= gpu::kTaaHasColorHistory;
    if (earlier_.before_last() && known && rc.res.history_valid(earlier_.color2, rc.frame) &&
        rc.res.history_valid(earlier_.motion, rc.frame))
      p.flags |= gpu::kTaaHasColorHistory2;
    if ((p.flags & gpu::kTaaHasColorHistory2) && earlier_.third_back() && known3 &&
        rc.res.history_valid(earlier_.color3, rc.frame) && rc.res.history_valid(earlier_.motion2, rc.frame))
      p.flags |= gpu::kTaaHasColorHistory3;
    std::memcpy(push.data(), &p, sizeof(p));
  }

 private:
  // The earlier frames' slots: the colour of the last three frames, the motion of the last two.
  struct Earlier {
    vk::SlotRef color, color2, motion, color3, motion2;
    bool before_last() const { return color && color2 && motion; }
    bool third_back() const { return before_last() && color3 && motion2; }
  };
  TaaUpscale(vk::CreateContext& cc, const TaaSlots& s, vk::SlotRef depth_out, const Earlier& earlier)
      : ComputePass(cc, shaders::taa::taa_upscale_comp(), bindings(s, depth_out, earlier),
                    sizeof(gpu::TaaUpscalePush), s.out, 0, spec(cc, s, depth_out, earlier)),
        slots_(s),
        earlier_(earlier) {
    push_.flags = static_flags(cc, s) | (depth_out ? gpu::kTaaWriteDepth : 0) |
                  (earlier.color ? gpu::kTaaColorHistoryBound : 0) |
                  (earlier.before_last() ? gpu::kTaaColorHistory2Bound : 0) |
                  (earlier.third_back() ? gpu::kTaaColorHistory3Bound : 0);
    push_.disocclusion = cc.params[kDisocclusion];
    push_.rectification = cc.params[kRectification];
    push_.gamma = cc.params[kVarianceGamma];
    push_.blend = cc.params[kBlend];
    push_.cubic_a = static_cast<float>(-0.5 - 0.5 * cc.params[kHistorySharpness]);
    push_.kernel = cc.params[kKernel];
    push_.sigma = cc.params[kSigma];
    push_.motion_blend = cc.params[kMotionBlend];
    push_.motion_box = cc.params[kMotionBox];
    push_.previous_weight = cc.params[kPreviousWeight];
    push_.before_last_weight = cc.params[kBeforeLastWeight];
    push_.still_blend = cc.params[kStillBlend];
    push_.history_filter = cc.params[kHistoryFilter];
    push_.edge_box = cc.params[kEdgeBox];
    push_.third_back_weight = cc.params[kThirdBackWeight];
  }
  static std::vector<ComputeBinding> bindings(const TaaSlots& s, vk::SlotRef depth_out, const Earlier& earlier) {
    auto b = s.bindings();
    b.push_back({depth_out, Kind::storage_image, 0, s.out});
    b.push_back({earlier.color, Kind::sampled, 0, s.color});
    b.push_back({earlier.color2, Kind::sampled, 0, s.color});
    b.push_back({earlier.motion, Kind::sampled, 0, s.color});
    b.push_back({earlier.color3, Kind::sampled, 0, s.color});
    b.push_back({earlier.motion2, Kind::sampled, 0, s.color});
    return b;
  }
  // Constant 0: the static flags; 1 to 3: the kernel, the rectification and the history filter.
  static vk::SpecConstants spec(vk::CreateContext& cc, const TaaSlots& s, vk::SlotRef depth_out,
                                const Earlier& earlier) {
    auto v = static_spec(cc, s);
    v[0] |= depth_out ? static_cast<std::uint32_t>(gpu::kTaaWriteDepth) : 0u;
    v[0] |= earlier.color ? static_cast<std::uint32_t>(gpu::kTaaColorHistoryBound) : 0u;
    v[0] |= earlier.before_last() ? static_cast<std::uint32_t>(gpu::kTaaColorHistory2Bound) : 0u;
    v[0] |= earlier.third_back() ? static_cast<std::uint32_t>(gpu::kTaaColorHistory3Bound) : 0u;
    for (const auto key : {kKernel, kRectification, kHistoryFilter}) v.push_back(static_cast<std::uint32_t>(cc.params[key]));
    return v;
  }
  TaaSlots slots_;
  Earlier earlier_;
  std::array<std::pair<std::uint64_t, glm::vec2>, 4> jitters_{};  // (frame number, jitter) by number mod 4
  gpu::TaaUpscalePush push_{};
};

}  // namespace

void register_taa_vk(vk::PassLibrary& lib) {
  lib.add("taa", [](vk::CreateContext& cc) { return std::make_unique<Taa>(cc); },
          {{kHistoryFilter, {{"bilinear", gpu::kTaaFilterBilinear}, {"catmull_rom", gpu::kTaaFilterCatmullRom}}},
           {kRectification,
            {{"none", gpu::kTaaRectNone},
             {"aabb_clamp", gpu::kTaaRectAabbClamp},
             {"aabb_clip", gpu::kTaaRectAabbClip},
             {"variance_clip", gpu::kTaaRectVarianceClip}}},
           {kReconstruction, {{"centre", gpu::kTaaReconCentre}, {"unjitter", gpu::kTaaReconUnjitter}}}});
  lib.add("taa.fast", [](vk::CreateContext& cc) { return std::make_unique<TaaFast>(cc); });
  lib.add("taa.upscale", [](vk::CreateContext& cc) { return std::make_unique<TaaUpscale>(cc); },
          {{kKernel,
            {{"gaussian", gpu::kTaaKernelGaussian}, {"lanczos2", gpu::kTaaKernelLanczos2}, {"box", gpu::kTaaKernelBox}}},
           {kRectification,
            {{"none", gpu::kTaaRectNone},
             {"aabb_clamp", gpu::kTaaRectAabbClamp},
             {"aabb_clip", gpu::kTaaRectAabbClip},
             {"variance_clip", gpu::kTaaRectVarianceClip}}},
           {kHistoryFilter, {{"lanczos3", gpu::kTaaUpscaleFilterLanczos3}, {"cubic", gpu::kTaaUpscaleFilterCubic}}}});
}

}  // namespace fg::passes
