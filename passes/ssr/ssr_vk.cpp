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
    const vk::BoundImage& hit = cc.image(cc.output("hit"));
    extent_ = hit.extent;
    u_.size = glm::vec4(static_cast<float>(extent_.width), static_cast<float>(extent_.height),
                        1.0f / static_cast<float>(extent_.width), 1.0f / static_cast<float>(extent_.height));
    u_.ray = glm::vec4(cc.params[kThickness], cc.params[kMaxDistance], cc.params[kEdgeFade],
                       static_cast<float>(cc.params[kMaxRoughness]));
    const int rays = cc.params[kRaysPerPixel];
    if (hit.layers != static_cast<std::uint32_t>(rays))
      throw vk::Error("pass '" + name_ + "': 'hit' has " + std::to_string(hit.layers) + " layers for " +
                      std::to_string(rays) + " rays per pixel");
    u_.counts = glm::ivec4(cc.params[kMaxSteps], rays, 0, cc.params[kJitter] ? gpu::kSsrJitter : 0);
    seed_ = cc.params[kSeed];
    if (hiz) {
      const vk::BoundImage& pyramid = cc.image(cc.input("hiz"));
      const int levels = static_cast<int>(pyramid.mips);
      u_.hiz = glm::ivec4(std::min(cc.params[kStartLevel], levels - 1), levels, 0, 0);
      if (!(pyramid.extent == extent_))
        throw vk::Error("pass '" + name_ + "': the Hi-Z pyramid is " + std::to_string(pyramid.extent.width) + "x" +
                        std::to_string(pyramid.extent.height) + ", the hits " + std::to_string(extent_.width) + "x" +
                        std::to_string(extent_.height));
    } else {
      u_.march.x = cc.params[kStride];
    }
  }

  void record(vk::RecordContext& rc) override {
    const View* view = rc.view();
    if (!view) throw vk::Error("pass '" + name_ + "': frame " + std::to_string(rc.frame.index) + " has no view" + kNoView);
    const scene::ViewCamera cam = scene::view_camera(*view);
    gpu::SsrUniforms u = u_;
    u.proj = cam.proj_jittered;
    u.inv_proj = glm::inverse(cam.proj_jittered);
    u.depth_to_z = glm::vec4(u.inv_proj[2][2], u.inv_proj[3][2], u.inv_proj[2][3], u.inv_proj[3][3]);
    u.march.y = view->near;
    const std::uint64_t frame = (u.counts.w & gpu::kSsrJitter) != 0 ? rc.frame.index : 0;
    u.counts.z = static_cast<int>((frame + static_cast<std::uint64_t>(seed_)) & 0x7fffffff);
    uniforms_.write(rc.frame.parity, &u, sizeof(u));
    program_.bind(rc.cmd, sets_.get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, extent_);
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
  Extent2D extent_{};
  int seed_ = 0;
};

}  // namespace

void register_ssr_vk(vk::PassLibrary& lib) {
  lib.add("ssr.linear", [](vk::CreateContext& cc) { return std::make_unique<Ssr>(cc, false); });
  lib.add("ssr.hiz", [](vk::CreateContext& cc) { return std::make_unique<Ssr>(cc, true); });
}

}  // namespace fg::passes
