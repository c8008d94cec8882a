#include "framegraph/vk/bypass.hpp"

#include "fg_vk_shaders.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"

namespace fg::vk {
namespace {

// Clears a colour or depth attachment by an empty dynamic-rendering pass.
class AttachmentClear : public PassImpl {
 public:
  AttachmentClear(SlotRef slot, bool depth) : slot_(std::move(slot)), depth_(depth) {}
  void record(RecordContext& rc) override {
    const BoundImage* img = rc.res.image(slot_, rc.frame.phase);
    if (!img) return;
    VkRenderingAttachmentInfo att{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    att.imageView = img->view;
    att.imageLayout =
        depth_ ? VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    att.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {img->extent.width, img->extent.height}};
    ri.layerCount = 1;
    if (depth_) {
      ri.pDepthAttachment = &att;
    } else {
      ri.colorAttachmentCount = 1;
      ri.pColorAttachments = &att;
    }
    vkCmdBeginRendering(rc.cmd, &ri);
    vkCmdEndRendering(rc.cmd);
  }

 private:
  SlotRef slot_;
  bool depth_;
};

class Bypass : public PassImpl {
 public:
  explicit Bypass(CreateContext& cc) {
    std::vector<SlotRef> sampled;
    for (const auto& s : cc.type.inputs)
      if (s.access == Access::sampled && s.kind == ResourceKind::texture)
        if (SlotRef r = cc.optional_input(s.name)) sampled.push_back(r);
    for (const auto& s : cc.type.outputs) {
      const SlotRef out = cc.optional_output(s.name);
      // Buffers keep their contents; a scratch image holds nothing anyone reads.
      if (!out || s.kind != ResourceKind::texture || s.scratch) continue;
      if (s.access == Access::color || s.access == Access::depth_write) {
        steps_.push_back(std::make_unique<AttachmentClear>(out, s.access == Access::depth_write));
        continue;
      }
      if (s.access != Access::storage_write) continue;
      const SlotRef* from = nullptr;
      for (const auto& r : sampled)
        if (r.name == s.name) from = &r;
      if (!from && cc.pass.reads.size() == 1 && sampled.size() == 1) from = &sampled.front();
      if (from) {
        steps_.push_back(std::make_unique<ComputePass>(
            cc, shaders::util::copy_comp(),
            std::vector<ComputeBinding>{{*from, ComputeBinding::Kind::sampled}, {out, ComputeBinding::Kind::storage_image}},
            0, out));
      } else {
        steps_.push_back(std::make_unique<ComputePass>(
            cc, shaders::util::clear_comp(), std::vector<ComputeBinding>{{out, ComputeBinding::Kind::storage_image}}, 0,
            out));
      }
    }
  }
  void record(RecordContext& rc) override {
    for (auto& s : steps_) s->record(rc);
  }

 private:
  std::vector<std::unique_ptr<PassImpl>> steps_;
};

}  // namespace

std::unique_ptr<PassImpl> make_bypass(CreateContext& cc) { return std::make_unique<Bypass>(cc); }

}  // namespace fg::vk
