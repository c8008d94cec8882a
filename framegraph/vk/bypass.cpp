#include "framegraph/vk/bypass.hpp"

#include "fg_vk_shaders.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"

namespace fg::vk {
namespace {

// Clears a colour or depth attachment by an empty dynamic-rendering pass.
class AttachmentClear : public PassImpl {
 public:
  AttachmentClear(std::string slot, bool depth) : slot_(std::move(slot)), depth_(depth) {}
  void record(RecordContext& rc) override {
    const BoundImage* img = rc.res.image(slot_, rc.frame.parity, Side::output);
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
  std::string slot_;
  bool depth_;
};

class Bypass : public PassImpl {
 public:
  explicit Bypass(CreateContext& cc) {
    const auto& p = cc.pass;
    auto key = [](const ResolvedAccess& a, const std::string& fallback) { return a.slot.empty() ? fallback : a.slot; };
    std::vector<const ResolvedAccess*> inputs;
    for (const auto& a : p.reads)
      if (a.access == Access::sampled) inputs.push_back(&a);
    for (const auto& w : p.writes) {
      const std::string out = key(w, "");
      const BoundImage* img = cc.res.image(out, 0, Side::output);
      if (!img) continue;  // buffers keep their contents
      if (w.access == Access::color || w.access == Access::depth_write) {
        steps_.push_back(std::make_unique<AttachmentClear>(out, w.access == Access::depth_write));
        continue;
      }
      if (w.access != Access::storage_write) continue;
      const ResolvedAccess* from = nullptr;
      for (const auto* a : inputs)
        if (!a->slot.empty() && a->slot == w.slot) from = a;
      if (!from && p.reads.size() == 1 && inputs.size() == 1) from = inputs.front();
      if (from) {
        steps_.push_back(
            std::make_unique<ComputePass>(cc, shaders::fg_vk("util/copy.comp"),
                                          std::vector<ComputeBinding>{{key(*from, ""), ComputeBinding::Kind::sampled},
                                                                      {out, ComputeBinding::Kind::storage_image}},
                                          0, out));
      } else {
        steps_.push_back(std::make_unique<ComputePass>(
            cc, shaders::fg_vk("util/clear.comp"),
            std::vector<ComputeBinding>{{out, ComputeBinding::Kind::storage_image}}, 0, out));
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
