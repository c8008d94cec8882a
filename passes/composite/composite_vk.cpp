// composite on Vulkan: one compute dispatch over the output.
#include <cstring>

#include "composite_shaders.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "passes/composite/composite_params.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/composite/composite_interface.h"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace composite_params;

class Composite : public vk::ComputePass {
 public:
  explicit Composite(vk::CreateContext& cc)
      : ComputePass(cc, shaders::composite::composite_comp(),
                    {{cc.input("color"), Kind::sampled},
                     {cc.input("reflection"), Kind::sampled},
                     {cc.input("normal"), Kind::sampled},
                     {cc.input("albedo"), Kind::sampled},
                     {cc.output("color"), Kind::storage_image}},
                    sizeof(gpu::CompositePush), cc.output("color")),
        name_(cc.pass.name) {
    const auto fade = cc.params[kRoughnessFade];
    push_.params = glm::vec4(cc.params[kReflectionIntensity], static_cast<float>(fade[0]),
                             static_cast<float>(fade[1]), 0.0f);
  }
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    const View* view = rc.view();
    if (!view)
      throw vk::Error("pass '" + name_ + "': frame " + std::to_string(rc.frame.index) +
                      " has no view: draw a G-buffer before it, or set the engine's (GpuGraph::set_view)");
    gpu::CompositePush p = push_;
    p.inv_proj = glm::inverse(scene::view_camera(*view).proj_jittered);
    std::memcpy(push.data(), &p, sizeof(p));
  }

 private:
  std::string name_;
  gpu::CompositePush push_{};
};

}  // namespace

void register_composite_vk(vk::PassLibrary& lib) {
  lib.add("composite", [](vk::CreateContext& cc) { return std::make_unique<Composite>(cc); });
}

}  // namespace fg::passes
