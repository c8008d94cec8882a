// tonemap on Vulkan: one compute dispatch over the output. Push constants and operator values are
// shaders/tonemap/tonemap_interface.h, included by both sides.
#include <cmath>
#include <cstring>

#include "framegraph/vk/compute.hpp"
#include "passes/tonemap/tonemap_params.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/tonemap/tonemap_interface.h"
#include "tonemap_shaders.hpp"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace tonemap_params;

class Tonemap : public vk::ComputePass {
 public:
  explicit Tonemap(vk::CreateContext& cc)
      : ComputePass(cc, shaders::tonemap::tonemap_comp(),
                    {{cc.input("color"), Kind::sampled}, {cc.output("color"), Kind::storage_image}},
                    sizeof(gpu::TonemapPush), cc.output("color")) {
    push_.exposure_scale = static_cast<float>(std::exp2(cc.params[kExposure]));
    push_.op = cc.params[kOperator];
  }
  void fill_push(vk::RecordContext&, std::vector<std::uint8_t>& push) override {
    std::memcpy(push.data(), &push_, sizeof(push_));
  }

 private:
  gpu::TonemapPush push_{};
};

}  // namespace

void register_tonemap_vk(vk::PassLibrary& lib) {
  lib.add("tonemap", [](vk::CreateContext& cc) { return std::make_unique<Tonemap>(cc); },
          {{kOperator,
            {{"aces", gpu::kTonemapAces},
             {"reinhard", gpu::kTonemapReinhard},
             {"hable", gpu::kTonemapHable},
             {"clamp", gpu::kTonemapClamp}}}});
}

}  // namespace fg::passes
