#include "framegraph/vk/compute.hpp"

#include "framegraph/vk/check.hpp"

namespace fg::vk {

Unique<VkShaderModule> make_shader_module(Context& ctx, std::span<const std::uint32_t> spirv) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = spirv.size() * sizeof(std::uint32_t);
  ci.pCode = spirv.data();
  VkShaderModule m = VK_NULL_HANDLE;
  check(vkCreateShaderModule(ctx.device(), &ci, nullptr, &m), "vkCreateShaderModule");
  return Unique<VkShaderModule>(m, [d = ctx.device()](VkShaderModule x) { vkDestroyShaderModule(d, x, nullptr); });
}

Unique<VkPipeline> make_compute_pipeline(Context& ctx, std::span<const std::uint32_t> spirv, VkPipelineLayout layout) {
  auto module = make_shader_module(ctx, spirv);
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module.get();
  ci.stage.pName = "main";
  ci.layout = layout;
  VkPipeline p = VK_NULL_HANDLE;
  check(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p), "vkCreateComputePipelines");
  return Unique<VkPipeline>(p, [d = ctx.device()](VkPipeline x) { vkDestroyPipeline(d, x, nullptr); });
}

ComputePass::ComputePass(CreateContext& cc, std::span<const std::uint32_t> spirv, std::vector<ComputeBinding> bindings,
                         std::uint32_t push_bytes, std::string extent_slot, std::uint32_t extent_mip)
    : ctx_(cc.ctx),
      bindings_(std::move(bindings)),
      push_bytes_(push_bytes),
      extent_slot_(std::move(extent_slot)),
      extent_mip_(extent_mip) {
  VkDevice dev = ctx_.device();
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  si.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler = VK_NULL_HANDLE;
  check(vkCreateSampler(dev, &si, nullptr, &sampler), "vkCreateSampler");
  sampler_ = Unique<VkSampler>(sampler, [dev](VkSampler s) { vkDestroySampler(dev, s, nullptr); });
  // Formats that cannot be filtered (depth on most devices, integers) get a nearest sampler.
  si.magFilter = si.minFilter = VK_FILTER_NEAREST;
  check(vkCreateSampler(dev, &si, nullptr, &sampler), "vkCreateSampler");
  nearest_ = Unique<VkSampler>(sampler, [dev](VkSampler s) { vkDestroySampler(dev, s, nullptr); });
  auto filterable = [&](VkFormat f) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx_.physical(), f, &fp);
    return (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
  };

  auto type_of = [](ComputeBinding::Kind k) {
    switch (k) {
      case ComputeBinding::Kind::sampled:
        return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      case ComputeBinding::Kind::storage_image:
      case ComputeBinding::Kind::storage_image_in:
        return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      case ComputeBinding::Kind::storage_buffer:
      case ComputeBinding::Kind::storage_buffer_in:
        return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  };
  std::vector<VkDescriptorSetLayoutBinding> lb;
  std::vector<VkDescriptorPoolSize> sizes;
  for (std::uint32_t i = 0; i < bindings_.size(); ++i) {
    lb.push_back({i, type_of(bindings_[i].kind), 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    sizes.push_back({type_of(bindings_[i].kind), 2});
  }
  VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.bindingCount = static_cast<std::uint32_t>(lb.size());
  li.pBindings = lb.data();
  VkDescriptorSetLayout sl = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(dev, &li, nullptr, &sl), "vkCreateDescriptorSetLayout");
  set_layout_ = Unique<VkDescriptorSetLayout>(
      sl, [dev](VkDescriptorSetLayout x) { vkDestroyDescriptorSetLayout(dev, x, nullptr); });
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_};
  VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &sl;
  pli.pushConstantRangeCount = push_bytes_ > 0 ? 1 : 0;
  pli.pPushConstantRanges = &range;
  VkPipelineLayout pl = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(dev, &pli, nullptr, &pl), "vkCreatePipelineLayout");
  layout_ = Unique<VkPipelineLayout>(pl, [dev](VkPipelineLayout x) { vkDestroyPipelineLayout(dev, x, nullptr); });
  pipeline_ = make_compute_pipeline(ctx_, spirv, pl);

  VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pi.maxSets = 2;
  pi.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  pi.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  if (!sizes.empty()) {
    check(vkCreateDescriptorPool(dev, &pi, nullptr, &pool), "vkCreateDescriptorPool");
    pool_ = Unique<VkDescriptorPool>(pool, [dev](VkDescriptorPool x) { vkDestroyDescriptorPool(dev, x, nullptr); });
  }
  for (int parity = 0; parity < 2 && pool; ++parity) {
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &sl;
    check(vkAllocateDescriptorSets(dev, &ai, &sets_[parity]), "vkAllocateDescriptorSets");
    std::vector<VkDescriptorImageInfo> infos(bindings_.size());
    std::vector<VkDescriptorBufferInfo> binfos(bindings_.size());
    std::vector<VkWriteDescriptorSet> writes;
    for (std::uint32_t i = 0; i < bindings_.size(); ++i) {
      const auto& b = bindings_[i];
      VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w.dstSet = sets_[parity];
      w.dstBinding = i;
      w.descriptorCount = 1;
      w.descriptorType = type_of(b.kind);
      const Side side = b.kind == ComputeBinding::Kind::sampled || b.kind == ComputeBinding::Kind::storage_image_in ||
                                b.kind == ComputeBinding::Kind::storage_buffer_in
                            ? Side::input
                            : Side::output;
      if (b.kind == ComputeBinding::Kind::storage_buffer || b.kind == ComputeBinding::Kind::storage_buffer_in) {
        const BoundBuffer* buf = cc.res.buffer(b.slot, parity, side);
        if (!buf) throw Error("pass '" + cc.pass.name + "' has no buffer bound to '" + b.slot + "'");
        binfos[i] = {buf->buffer, 0, VK_WHOLE_SIZE};
        w.pBufferInfo = &binfos[i];
      } else {
        const BoundImage* img = cc.res.image(b.slot, parity, side);
        if (!img && !b.fallback.empty()) img = cc.res.image(b.fallback, parity, Side::input);
        if (!img) throw Error("pass '" + cc.pass.name + "' has no image bound to '" + b.slot + "'");
        if (b.kind == ComputeBinding::Kind::sampled) {
          infos[i] = {filterable(img->format) ? sampler_.get() : nearest_.get(), img->view,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        } else {
          if (b.mip >= img->mip_views.size()) throw Error("pass '" + cc.pass.name + "': mip out of range");
          infos[i] = {VK_NULL_HANDLE, img->mip_views[b.mip], VK_IMAGE_LAYOUT_GENERAL};
        }
        w.pImageInfo = &infos[i];
      }
      writes.push_back(w);
    }
    vkUpdateDescriptorSets(dev, static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
  }
}

ComputePass::~ComputePass() = default;

void ComputePass::fill_push(RecordContext&, std::vector<std::uint8_t>&) {}

Extent2D ComputePass::dispatch_extent(const RecordContext& rc) const {
  const BoundImage* img = rc.res.image(extent_slot_, rc.frame.parity, Side::output);
  if (!img) img = rc.res.image(extent_slot_, rc.frame.parity, Side::input);
  if (!img) return {1, 1};
  return {std::max(1u, img->extent.width >> extent_mip_), std::max(1u, img->extent.height >> extent_mip_)};
}

void ComputePass::record(RecordContext& rc) {
  vkCmdBindPipeline(rc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  if (sets_[rc.frame.parity])
    vkCmdBindDescriptorSets(rc.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &sets_[rc.frame.parity], 0,
                            nullptr);
  if (push_bytes_ > 0) {
    std::vector<std::uint8_t> push(push_bytes_, 0);
    fill_push(rc, push);
    vkCmdPushConstants(rc.cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push.data());
  }
  const Extent2D e = dispatch_extent(rc);
  vkCmdDispatch(rc.cmd, (e.width + 7) / 8, (e.height + 7) / 8, 1);
}

}  // namespace fg::vk
