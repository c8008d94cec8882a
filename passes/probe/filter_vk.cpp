// probe.prefilter and probe.brdf_lut on Vulkan: compute dispatches, one per output mip for the
// prefilter (each reads the capture and writes its mip), one for the table.
#include <cstring>
#include <memory>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "passes/probe/probe_params.hpp"
#include "passes/vk_builtin.hpp"
#include "probe_shaders.hpp"
#include "shaders/probe/probe_interface.h"

namespace fg::passes {

void register_probe_capture_vk(vk::PassLibrary& lib);  // capture_vk.cpp

namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace probe_params;

class Prefilter : public vk::PassImpl {
 public:
  explicit Prefilter(vk::CreateContext& cc)
      : program_(cc.ctx, shaders::probe::prefilter_comp(), {Kind::sampled, Kind::storage_image},
                 sizeof(gpu::PrefilterPush)) {
    const vk::SlotRef src = cc.input("cube"), dst = cc.output("prefiltered");
    const vk::BoundImage& in = cc.image(src);
    const vk::BoundImage& out = cc.image(dst);
    if (!out.cube_view || out.extent.width != out.extent.height)
      throw vk::Error("pass '" + cc.pass.name +
                      "' (probe.prefilter) writes a cube map: declare its output with "
                      "`cube: true` and a square extent");
    size_ = out.extent.width;
    source_size_ = in.extent.width;
    samples_ = cc.params[kSamples];
    for (std::uint32_t m = 0; m < out.mips; ++m)
      sets_.push_back(std::make_unique<vk::ComputeSets>(
          cc, program_,
          std::vector<vk::ComputeBinding>{{src, Kind::sampled}, {dst, Kind::storage_image, m, {}, /*array=*/true}}));
  }

  void record(vk::RecordContext& rc) override {
    const auto mips = static_cast<std::uint32_t>(sets_.size());
    for (std::uint32_t m = 0; m < mips; ++m) {
      gpu::PrefilterPush p{};
      const std::uint32_t size = std::max(1u, size_ >> m);
      p.counts = glm::ivec4(static_cast<int>(size), samples_, static_cast<int>(m), 0);
      p.params = glm::vec4(mips > 1 ? static_cast<float>(m) / static_cast<float>(mips - 1) : 0.0f,
                           static_cast<float>(source_size_), 0, 0);
      program_.bind(rc.cmd, sets_[m]->get(rc.frame.phase), &p);
      vk::dispatch(rc.cmd, (size + 7) / 8, (size + 7) / 8, 6);
    }
  }

 private:
  vk::ComputeProgram program_;
  std::vector<std::unique_ptr<vk::ComputeSets>> sets_;
  std::uint32_t size_ = 0, source_size_ = 0;
  int samples_ = 64;
};

class BrdfLut : public vk::ComputePass {
 public:
  explicit BrdfLut(vk::CreateContext& cc)
      : ComputePass(cc, shaders::probe::brdf_lut_comp(), {{cc.output("lut"), Kind::storage_image}},
                    sizeof(gpu::BrdfLutPush), cc.output("lut")),
        samples_(cc.params[kSamples]) {}
  void fill_push(vk::RecordContext&, std::vector<std::uint8_t>& push) override {
    gpu::BrdfLutPush p{};
    p.counts = glm::ivec4(samples_, 0, 0, 0);
    std::memcpy(push.data(), &p, sizeof(p));
  }

 private:
  int samples_;
};

}  // namespace

void register_probe_vk(vk::PassLibrary& lib) {
  register_probe_capture_vk(lib);
  lib.add("probe.prefilter", [](vk::CreateContext& cc) { return std::make_unique<Prefilter>(cc); });
  lib.add("probe.brdf_lut", [](vk::CreateContext& cc) { return std::make_unique<BrdfLut>(cc); });
}

}  // namespace fg::passes
