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
    hiz_ = cc.output("hiz");
    const vk::SlotRef depth = cc.input("depth");
    const vk::BoundImage& img = cc.image(hiz_);
    levels_.push_back(std::make_unique<vk::ComputeSets>(
        cc, copy_, std::vector<vk::ComputeBinding>{{depth, Kind::sampled}, {hiz_, Kind::storage_image}}));
    for (std::uint32_t mip = 1; mip < img.mips; ++mip)
      levels_.push_back(std::make_unique<vk::ComputeSets>(
          cc, reduce_,
          std::vector<vk::ComputeBinding>{{hiz_, Kind::storage_image, mip - 1}, {hiz_, Kind::storage_image, mip}}));
  }

  // The chain of the part of the pyramid this frame covers: below the largest render scale, the
  // full chain of that part (RecordContext::mips), each level the part's size by Vulkan's mip rule,
  // inside the larger levels of the image. What lies beyond is last frames' and is not touched.
  void record(vk::RecordContext& rc) override {
    const Extent2D base = rc.extent(hiz_);
    const std::uint32_t mips = rc.mips(hiz_);
    for (std::uint32_t i = 0; i < mips; ++i) {
      if (i > 0) vk::compute_barrier(rc.cmd);  // level i reads what level i - 1 wrote
      const Extent2D src = level_size(base, i == 0 ? 0 : i - 1), dst = level_size(base, i);
      const gpu::HizPush push{{static_cast<int>(src.width), static_cast<int>(src.height), static_cast<int>(dst.width),
                               static_cast<int>(dst.height)}};
      (i == 0 ? copy_ : reduce_).bind(rc.cmd, levels_[i]->get(rc.frame.phase), &push);
      vk::dispatch_8x8(rc.cmd, dst);
    }
  }

 private:
  static Extent2D level_size(Extent2D e, std::uint32_t mip) {
    return {std::max(1u, e.width >> mip), std::max(1u, e.height >> mip)};
  }
  vk::ComputeProgram copy_, reduce_;
  vk::SlotRef hiz_;
  std::vector<std::unique_ptr<vk::ComputeSets>> levels_;  // one per mip of the image
};

}  // namespace

void register_hiz_vk(vk::PassLibrary& lib) {
  lib.add("hiz.build", [](vk::CreateContext& cc) { return std::make_unique<HizBuild>(cc); });
}

}  // namespace fg::passes
