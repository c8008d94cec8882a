// composite on Vulkan: one compute dispatch over the output.
#include <cstring>

#include "composite_shaders.hpp"
#include "framegraph/scene/runtime.hpp"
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
        rt_(cc.runtime),
        name_(cc.pass.name) {
    if (!rt_) throw vk::Error("pass '" + name_ + "' (composite) needs a scene's cameras; run it through fg run");
    const auto fade = cc.params[kRoughnessFade];
    push_.params = glm::vec4(cc.params[kReflectionIntensity], static_cast<float>(fade[0]),
                             static_cast<float>(fade[1]), 0.0f);
  }
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    const scene::DrawnFrame* drawn = rt_->drawn_for(rc.frame.index);
    if (!drawn) throw vk::Error("pass '" + name_ + "': no G-buffer drew frame " + std::to_string(rc.frame.index));
    gpu::CompositePush p = push_;
    p.inv_proj = glm::inverse(drawn->cur.proj_jittered);
    std::memcpy(push.data(), &p, sizeof(p));
  }

 private:
  const scene::Runtime* rt_;
  std::string name_;
  gpu::CompositePush push_{};
};

}  // namespace

void register_composite_vk(vk::PassLibrary& lib) {
  lib.add("composite", [](vk::CreateContext& cc) { return std::make_unique<Composite>(cc); });
}

}  // namespace fg::passes
