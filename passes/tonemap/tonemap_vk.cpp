// tonemap on Vulkan: one compute dispatch over the output.
#include <cmath>
#include <cstring>

#include "fg_passes_vk_shaders.hpp"
#include "framegraph/vk/compute.hpp"
#include "passes/vk_builtin.hpp"

namespace fg::passes {
namespace {

class Tonemap : public vk::ComputePass {
 public:
  explicit Tonemap(vk::CreateContext& cc)
      : ComputePass(cc, vk::shaders::fg_passes_vk("tonemap/tonemap.comp"),
                    {{"color", vk::ComputeBinding::Kind::sampled}, {"color", vk::ComputeBinding::Kind::storage_image}},
                    8, "color") {
    scale_ = static_cast<float>(std::exp2(vk::param_number(cc.params, "exposure", 0.0)));
    const std::string op = vk::param_string(cc.params, "operator", "aces");
    op_ = op == "reinhard" ? 1 : op == "hable" ? 2 : op == "clamp" ? 3 : 0;
  }
  void fill_push(vk::RecordContext&, std::vector<std::uint8_t>& push) override {
    std::memcpy(push.data(), &scale_, 4);
    std::memcpy(push.data() + 4, &op_, 4);
  }

 private:
  float scale_ = 1;
  std::int32_t op_ = 0;
};

}  // namespace

void register_tonemap_vk(vk::PassLibrary& lib) {
  lib.add("tonemap", [](vk::CreateContext& cc) { return std::make_unique<Tonemap>(cc); });
}

}  // namespace fg::passes
