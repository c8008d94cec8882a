// testkit on Vulkan: each type one dispatch of its test shader.
#include <cstring>

#include "framegraph/vk/compute.hpp"
#include "testkit_params.hpp"
#include "testkit_shaders.hpp"

namespace fg::test {
namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace testkit_params;

// A pass whose push constants are `floats`, fixed at creation.
class FixedPush : public vk::ComputePass {
 public:
  FixedPush(vk::CreateContext& cc, std::span<const std::uint32_t> spirv, std::vector<vk::ComputeBinding> b,
            std::vector<float> floats)
      : ComputePass(cc, spirv, std::move(b), static_cast<std::uint32_t>(floats.size() * 4), cc.output("out")),
        floats_(std::move(floats)) {}
  void fill_push(vk::RecordContext&, std::vector<std::uint8_t>& push) override {
    std::memcpy(push.data(), floats_.data(), floats_.size() * 4);
  }

 private:
  std::vector<float> floats_;
};

class Accumulate : public vk::ComputePass {
 public:
  explicit Accumulate(vk::CreateContext& cc)
      : ComputePass(cc, shaders::test::accumulate_comp(),
                    {{cc.input("prev"), Kind::sampled}, {cc.output("out"), Kind::storage_image}}, 8, cc.output("out")),
        prev_(cc.input("prev")) {}
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    const float k[2] = {rc.res.history_valid(prev_, rc.frame) ? 1.0f : 0.0f, 100.0f};
    std::memcpy(push.data(), k, 8);
  }

 private:
  vk::SlotRef prev_;
};

}  // namespace

void register_testkit_vk(vk::PassLibrary& lib) {
  lib.add("test.fill", [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
    return std::make_unique<FixedPush>(cc, shaders::test::fill_comp(),
                                       std::vector<vk::ComputeBinding>{{cc.output("out"), Kind::storage_image}},
                                       std::vector<float>{cc.params[kBase]});
  });
  lib.add("test.mad", [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
    return std::make_unique<FixedPush>(
        cc, shaders::test::mad_comp(),
        std::vector<vk::ComputeBinding>{{cc.input("in"), Kind::sampled}, {cc.output("out"), Kind::storage_image}},
        std::vector<float>{cc.params[kScale], cc.params[kOffset]});
  });
  lib.add("test.accumulate", [](vk::CreateContext& cc) { return std::make_unique<Accumulate>(cc); });
  lib.add("test.gradient", [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
    return std::make_unique<FixedPush>(cc, shaders::test::gradient_comp(),
                                       std::vector<vk::ComputeBinding>{{cc.output("out"), Kind::storage_image}},
                                       std::vector<float>{cc.params[kRange]});
  });
  lib.add("test.loop", [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
    return std::make_unique<FixedPush>(
        cc, shaders::test::loop_comp(), std::vector<vk::ComputeBinding>{{cc.output("out"), Kind::storage_image}},
        std::vector<float>{static_cast<float>(cc.params[kTrips]), cc.params[kByLane] ? 1.0f : 0.0f});
  });
  lib.add("test.cube_mip", [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
    return std::make_unique<FixedPush>(
        cc, shaders::test::cube_mip_comp(),
        std::vector<vk::ComputeBinding>{{cc.input("cube"), Kind::sampled},
                                        {cc.output("out"), Kind::storage_image, 0, {}, true}},
        std::vector<float>{static_cast<float>(cc.params[kMip])});
  });
  // test.select runs the mad shader with scale = the factor's value and no offset.
  lib.add(
      "test.select",
      [](vk::CreateContext& cc) -> std::unique_ptr<vk::PassImpl> {
        return std::make_unique<FixedPush>(
            cc, shaders::test::mad_comp(),
            std::vector<vk::ComputeBinding>{{cc.input("in"), Kind::sampled}, {cc.output("out"), Kind::storage_image}},
            std::vector<float>{static_cast<float>(cc.params[kFactor]), 0.0f});
      },
      {{kFactor, {{"one", 1}, {"two", 2}, {"three", 3}}}});
}

}  // namespace fg::test
