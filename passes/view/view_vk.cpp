// view.convert on Vulkan: one compute dispatch per frame. The maps come from the frame's view
// (GpuGraph::set_view) each frame, so an engine may change its conventions between frames;
// shaders/view/view_interface.h is the push block both sides see.
#include <cstring>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/view/view_interface.h"
#include "view_shaders.hpp"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;

bool has_third_channel(Format f) { return f == Format::rgba16f || f == Format::rgba32f; }

class ViewConvert : public vk::ComputePass {
 public:
  explicit ViewConvert(vk::CreateContext& cc)
      : ComputePass(cc, shaders::view::convert_comp(),
                    {{cc.input("depth"), Kind::sampled},
                     {cc.input("motion"), Kind::sampled},
                     {cc.output("depth"), Kind::storage_image},
                     {cc.output("motion"), Kind::storage_image}},
                    sizeof(gpu::ViewConvertPush), cc.output("depth")),
        name_(cc.pass.name) {
    const Extent2D depth = cc.image(cc.output("depth")).extent, motion = cc.image(cc.output("motion")).extent;
    if (!(depth == motion))
      throw vk::SlotError("pass '" + name_ + "' (view.convert): depth is " + std::to_string(depth.width) + "x" +
                          std::to_string(depth.height) + ", motion " + std::to_string(motion.width) + "x" +
                          std::to_string(motion.height) + "; give both the G-buffer's size");
    motion_depth_ = has_third_channel(cc.image(cc.input("motion")).fg_format) ? 1 : 0;
  }

  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    const View* view = rc.view();
    if (!view)
      throw vk::Error("pass '" + name_ + "' (view.convert): frame " + std::to_string(rc.frame.index) +
                      " has no view; set the engine's, with its conventions (GpuGraph::set_view)");
    const DepthMap d = depth_to_internal(view->depth);
    const auto m = motion_to_internal(view->motion, view->size);
    gpu::ViewConvertPush p{};
    p.motion_scale = glm::vec2(m[0], m[1]);
    p.depth_scale = d.scale;
    p.depth_offset = d.offset;
    p.motion_depth = motion_depth_;
    std::memcpy(push.data(), &p, sizeof(p));
  }

 private:
  std::string name_;
  int motion_depth_ = 0;
};

}  // namespace

void register_view_vk(vk::PassLibrary& lib) {
  lib.add("view.convert", [](vk::CreateContext& cc) { return std::make_unique<ViewConvert>(cc); });
}

}  // namespace fg::passes
