// hiz.build on Vulkan: one dispatch copies the depth buffer into mip 0, then one dispatch per
// level reduces the level below, with a compute-to-compute barrier between levels (all inside
// the pass: the graph sees one storage write of the whole pyramid).
#include <cstring>

#include "framegraph/vk/compute.hpp"
#include "hiz_shaders.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/hiz/hiz_interface.h"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;

class HizBuild : public vk::PassImpl {
 public:
  explicit HizBuild(vk::CreateContext& cc)
      : copy_(cc.ctx, shaders::hiz::hiz_copy_comp(), {Kind::sampled, Kind::storage_image}, sizeof(gpu::HizPush)),
        reduce_(cc.ctx,
                cc.image(cc.output("hiz")).fg_format == Format::rg32f ? shaders::hiz::hiz_reduce_rg32f_comp()
                                                                      : shaders::hiz::hiz_reduce_r32f_comp(),
                {Kind::storage_image, Kind::storage_image}, sizeof(gpu::HizPush)) {
    const vk::SlotRef depth = cc.input("depth"), hiz = cc.output("hiz");
    const vk::BoundImage& img = cc.image(hiz);
    levels_.push_back({std::make_unique<vk::ComputeSets>(
                           cc, copy_, std::vector<vk::ComputeBinding>{{depth, Kind::sampled}, {hiz, Kind::storage_image}}),
                       img.extent, img.extent});
    for (std::uint32_t mip = 1; mip < img.mips; ++mip) {
      const Extent2D src{std::max(1u, img.extent.width >> (mip - 1)), std::max(1u, img.extent.height >> (mip - 1))};
      const Extent2D dst{std::max(1u, img.extent.width >> mip), std::max(1u, img.extent.height >> mip)};
      levels_.push_back({std::make_unique<vk::ComputeSets>(
                             cc, reduce_,
                             std::vector<vk::ComputeBinding>{{hiz, Kind::storage_image, mip - 1},
                                                             {hiz, Kind::storage_image, mip}}),
                         src, dst});
    }
  }

  void record(vk::RecordContext& rc) override {
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      if (i > 0) vk::compute_barrier(rc.cmd);  // level i reads what level i - 1 wrote
      const auto& l = levels_[i];
      const gpu::HizPush push{{static_cast<int>(l.src.width), static_cast<int>(l.src.height), 0, 0}};
      (i == 0 ? copy_ : reduce_).bind(rc.cmd, l.sets->get(rc.frame.phase), &push);
      vk::dispatch_8x8(rc.cmd, l.dst);
    }
  }

 private:
  struct Level {
    std::unique_ptr<vk::ComputeSets> sets;
    Extent2D src, dst;
  };
  vk::ComputeProgram copy_, reduce_;
  std::vector<Level> levels_;
};

}  // namespace

void register_hiz_vk(vk::PassLibrary& lib) {
  lib.add("hiz.build", [](vk::CreateContext& cc) { return std::make_unique<HizBuild>(cc); });
}

}  // namespace fg::passes
