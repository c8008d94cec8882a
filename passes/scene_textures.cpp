// The scene's material textures on the device, with their mips (scene_textures.hpp).
#include "passes/scene_textures.hpp"

#include <algorithm>
#include <span>

#include "framegraph/scene/mip_chain.hpp"
#include "framegraph/vk/check.hpp"

namespace fg::passes {

SceneTextures::SceneTextures(vk::Context& ctx, const scene::Scene& scene)
    : ctx_(ctx), scene_(scene), srgb_slot_(scene.textures.size(), -1), linear_slot_(scene.textures.size(), -1) {
  const std::uint8_t white[4] = {255, 255, 255, 255};
  textures_.emplace_back(ctx_, 1, 1, VK_FORMAT_R8G8B8A8_UNORM, std::span<const std::uint8_t>(white, 4));
  VkDevice dev = ctx_.device();
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  si.mipLodBias = 0.0f;  // the G-buffer adds its bias in the shader, per frame
  si.anisotropyEnable = VK_FALSE;
  si.minLod = 0.0f;
  si.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler s = VK_NULL_HANDLE;
  vk::check(vkCreateSampler(dev, &si, nullptr, &s), "vkCreateSampler (scene textures)");
  sampler_ = vk::Unique<VkSampler>(s, [dev](VkSampler x) { vkDestroySampler(dev, x, nullptr); });
  const std::size_t materials = std::max<std::size_t>(scene.materials.size(), 1);
  for (std::size_t m = 0; m < materials; ++m) {
    const scene::Material mat = m < scene.materials.size() ? scene.materials[m] : scene::Material{};
    material_views_.push_back({view_for(mat.base_color_texture, true), view_for(mat.metal_rough_texture, false)});
  }
}

VkImageView SceneTextures::view_for(int index, bool srgb) {
  if (index < 0 || index >= static_cast<int>(scene_.textures.size())) return textures_.front().view();
  int& slot = (srgb ? srgb_slot_ : linear_slot_)[static_cast<std::size_t>(index)];
  if (slot < 0) {
    const scene::Texture& t = scene_.textures[static_cast<std::size_t>(index)];
    const auto encoding = srgb ? scene::TextureEncoding::srgb : scene::TextureEncoding::linear;
    std::vector<scene::MipLevel> made;
    const std::vector<scene::MipLevel>* chain = scene::stored_mip_chain(t, encoding);
    if (!chain) {
      made = scene::make_mip_chain(t.width, t.height, t.rgba8, encoding);
      chain = &made;
    }
    std::vector<vk::TextureLevel> levels{{t.width, t.height, t.rgba8}};
    for (const scene::MipLevel& l : *chain) levels.push_back({l.width, l.height, l.rgba8});
    textures_.emplace_back(ctx_, srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM, levels);
    slot = static_cast<int>(textures_.size()) - 1;
  }
  return textures_[static_cast<std::size_t>(slot)].view();
}

void SceneTextures::write_set(VkDescriptorSet set, std::size_t m) const {
  const auto& views = material_views_.at(m);
  const VkDescriptorImageInfo ii[2] = {{sampler_.get(), views[0], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                       {sampler_.get(), views[1], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
  for (std::uint32_t i = 0; i < 2; ++i) {
    w[i].dstSet = set;
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
    w[i].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[i].pImageInfo = &ii[i];
  }
  vkUpdateDescriptorSets(ctx_.device(), 2, w, 0, nullptr);
}

VkDeviceSize SceneTextures::device_bytes() const {
  VkDeviceSize total = 0;
  for (const vk::Texture2D& t : textures_) total += t.device_bytes();
  return total;
}

}  // namespace fg::passes
