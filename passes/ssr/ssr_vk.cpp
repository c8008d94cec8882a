// ssr.linear and ssr.hiz on Vulkan: one dispatch per frame tracing every ray of every pixel.
// The matrices come from this frame's view (the engine's, or the one the G-buffer published),
// in a uniform buffer per frame parity; shaders/ssr/ssr_interface.h is the block both sides see.
#include <glm/glm.hpp>

#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/ssr/ssr_params.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/ssr/ssr_interface.h"
#include "ssr_shaders.hpp"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace ssr_params;

constexpr const char* kNoView = ": draw a G-buffer before it, or set the engine's (GpuGraph::set_view)";

class Ssr : public vk::PassImpl {
 public:
  Ssr(vk::CreateContext& cc, bool hiz)
      : name_(cc.pass.name),
        uniforms_(cc.ctx, sizeof(gpu::SsrUniforms)),
        program_(cc.ctx, hiz ? shaders::ssr::ssr_hiz_comp() : shaders::ssr::ssr_linear_comp(), kinds(hiz), 0),
        sets_(cc, program_, bindings(cc, hiz)) {
    hit_ = cc.output("hit");
    const vk::BoundImage& hit = cc.image(hit_);
    const Extent2D extent = hit.extent;
    u_.ray = glm::vec4(cc.params[kThickness], cc.params[kMaxDistance], cc.params[kEdgeFade],
                       static_cast<float>(cc.params[kMaxRoughness]));
    const int rays = cc.params[kRaysPerPixel];
    if (hit.layers != static_cast<std::uint32_t>(rays))
      throw vk::Error("pass '" + name_ + "': 'hit' has " + std::to_string(hit.layers) + " layers for " +
                      std::to_string(rays) + " rays per pixel");
    u_.counts = glm::ivec4(cc.params[kMaxSteps], rays, 0, cc.params[kJitter] ? gpu::kSsrJitter : 0);
    seed_ = cc.params[kSeed];
    if (hiz) {
      hiz_ = cc.input("hiz");
      const vk::BoundImage& pyramid = cc.image(hiz_);
      start_level_ = cc.params[kStartLevel];
      if (!(pyramid.extent == extent))
        throw vk::Error("pass '" + name_ + "': the Hi-Z pyramid is " + std::to_string(pyramid.extent.width) + "x" +
                        std::to_string(pyramid.extent.height) + ", the hits " + std::to_string(extent.width) + "x" +
                        std::to_string(extent.height));
    } else {
      u_.march.x = cc.params[kStride];
    }
  }

  void record(vk::RecordContext& rc) override {
    const View* view = rc.view();
    if (!view) throw vk::Error("pass '" + name_ + "': frame " + std::to_string(rc.frame.index) + " has no view" + kNoView);
    const scene::ViewCamera cam = scene::view_camera(*view);
    gpu::SsrUniforms u = u_;
    // The part of the images this frame covers (below the largest render scale, a part of them):
    // the screen the rays are traced on, and the pyramid's levels over it.
    const Extent2D extent = rc.extent(hit_);
    u.size = glm::vec4(static_cast<float>(extent.width), static_cast<float>(extent.height),
                       1.0f / static_cast<float>(extent.width), 1.0f / static_cast<float>(extent.height));
    if (hiz_) {
      const int levels = static_cast<int>(rc.mips(hiz_));
      u.hiz = glm::ivec4(std::min(start_level_, levels - 1), levels, 0, 0);
    }
    u.proj = cam.proj_jittered;
    u.inv_proj = glm::inverse(cam.proj_jittered);
    u.depth_to_z = glm::vec4(u.inv_proj[2][2], u.inv_proj[3][2], u.inv_proj[2][3], u.inv_proj[3][3]);
    u.march.y = view->near;
    const std::uint64_t frame = (u.counts.w & gpu::kSsrJitter) != 0 ? rc.frame.index : 0;
    u.counts.z = static_cast<int>((frame + static_cast<std::uint64_t>(seed_)) & 0x7fffffff);
    uniforms_.write(rc.frame.parity, &u, sizeof(u));
    program_.bind(rc.cmd, sets_.get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, extent);
  }

 private:
  static std::vector<Kind> kinds(bool hiz) {
    std::vector<Kind> k{Kind::sampled, Kind::sampled, Kind::storage_image, Kind::uniform_buffer};
    if (hiz) k.push_back(Kind::sampled);
    return k;
  }
  std::vector<vk::ComputeBinding> bindings(vk::CreateContext& cc, bool hiz) const {
    std::vector<vk::ComputeBinding> b{{cc.input("depth"), Kind::sampled},
                                      {cc.input("normal"), Kind::sampled},
                                      {cc.output("hit"), Kind::storage_image, 0, {}, true},
                                      {{}, Kind::uniform_buffer, 0, {}, false, uniforms_.buffers()}};
    if (hiz) b.push_back({cc.input("hiz"), Kind::sampled});
    return b;
  }

  std::string name_;
  vk::ParityUniforms uniforms_;
  vk::ComputeProgram program_;
  vk::ComputeSets sets_;
  gpu::SsrUniforms u_{};
  vk::SlotRef hit_, hiz_;  // hiz_: ssr.hiz's pyramid, unbound for ssr.linear
  int start_level_ = 0;
  int seed_ = 0;
};

}  // namespace

void register_ssr_vk(vk::PassLibrary& lib) {
  lib.add("ssr.linear", [](vk::CreateContext& cc) { return std::make_unique<Ssr>(cc, false); });
  lib.add("ssr.hiz", [](vk::CreateContext& cc) { return std::make_unique<Ssr>(cc, true); });
}

}  // namespace fg::passes
