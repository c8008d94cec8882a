// probe.capture's program, face projections and material textures (probe_pipeline.hpp).
#include "passes/probe/probe_pipeline.hpp"

#include <span>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/observer.hpp"

namespace fg::passes {
namespace {

// Per face: the major axis, the axis the face's columns run along and the one its rows run down.
struct FaceAxes {
  glm::vec3 forward, right, down;
};
constexpr FaceAxes kFaces[6] = {
    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},
    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
};

vk::Unique<VkDescriptorSetLayout> set_layout(VkDevice dev, const VkDescriptorSetLayoutBinding* b) {
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = 2;
  ci.pBindings = b;
  VkDescriptorSetLayout l = VK_NULL_HANDLE;
  vk::check(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &l), "vkCreateDescriptorSetLayout");
  return vk::Unique<VkDescriptorSetLayout>(
      l, [dev](VkDescriptorSetLayout x) { vkDestroyDescriptorSetLayout(dev, x, nullptr); });
}

constexpr VkShaderStageFlags kStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
constexpr VkDescriptorSetLayoutBinding kFrameBindings[2] = {
    {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
    {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, kStages, nullptr}};
constexpr VkDescriptorSetLayoutBinding kMaterialBindings[2] = {
    {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
    {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};

vk::Unique<VkPipeline> make_pipeline(VkDevice dev, VkPipelineLayout pl, const ProbeShape& s,
                                     VkPipelineCreateFlags flags) {
  auto vs = vk::make_shader_module(dev, s.vs);
  auto fs = vk::make_shader_module(dev, s.fs);
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs.get();
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs.get();
  stages[1].pName = "main";
  const VkVertexInputBindingDescription vb{0, sizeof(scene::Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attrs[3] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12},
                                                      {2, 0, VK_FORMAT_R32G32_SFLOAT, 24}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &vb;
  vi.vertexAttributeDescriptionCount = 3;
  vi.pVertexAttributeDescriptions = attrs;
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vps{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vps.viewportCount = vps.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;  // as the G-buffer: both faces are drawn and shaded
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = ds.depthWriteEnable = VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_GREATER_OR_EQUAL;  // reverse-Z
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = 0xF;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &blend;
  const VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dy.dynamicStateCount = 2;
  dy.pDynamicStates = dyn;
  VkPipelineRenderingCreateInfo pr{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  pr.colorAttachmentCount = 1;
  pr.pColorAttachmentFormats = &s.color_format;
  pr.depthAttachmentFormat = s.depth_format;
  VkGraphicsPipelineCreateInfo gi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  gi.pNext = &pr;
  gi.stageCount = 2;
  gi.pStages = stages;
  gi.pVertexInputState = &vi;
  gi.pInputAssemblyState = &ia;
  gi.pViewportState = &vps;
  gi.pRasterizationState = &rs;
  gi.pMultisampleState = &ms;
  gi.pDepthStencilState = &ds;
  gi.pColorBlendState = &cb;
  gi.pDynamicState = &dy;
  gi.layout = pl;
  gi.flags = flags;
  VkPipeline p = VK_NULL_HANDLE;
  vk::check(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gi, nullptr, &p), "vkCreateGraphicsPipelines");
  return vk::Unique<VkPipeline>(p, [dev](VkPipeline x) { vkDestroyPipeline(dev, x, nullptr); });
}

vk::ProgramObjects make_program(VkDevice dev, const ProbeShape& s, VkPipelineCreateFlags flags) {
  vk::ProgramObjects o;
  o.set_layouts.push_back(set_layout(dev, kFrameBindings));
  o.set_layouts.push_back(set_layout(dev, kMaterialBindings));
  const VkDescriptorSetLayout sets[2] = {o.set_layouts[0].get(), o.set_layouts[1].get()};
  const VkPushConstantRange range{kStages, 0, s.push_bytes};
  VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  li.setLayoutCount = 2;
  li.pSetLayouts = sets;
  li.pushConstantRangeCount = 1;
  li.pPushConstantRanges = &range;
  VkPipelineLayout pl = VK_NULL_HANDLE;
  vk::check(vkCreatePipelineLayout(dev, &li, nullptr, &pl), "vkCreatePipelineLayout");
  o.layout = vk::Unique<VkPipelineLayout>(pl, [dev](VkPipelineLayout x) { vkDestroyPipelineLayout(dev, x, nullptr); });
  o.pipeline = make_pipeline(dev, pl, s, flags);
  return o;
}

}  // namespace

glm::mat4 cube_face_clip(int face, glm::vec3 eye, float near) {
  const FaceAxes& a = kFaces[face];
  glm::mat4 m(0.0f);  // column-major: m[column][row]
  for (int c = 0; c < 3; ++c) {
    m[c][0] = a.right[c];
    m[c][1] = a.down[c];
    m[c][3] = a.forward[c];
  }
  m[3][0] = -glm::dot(a.right, eye);
  m[3][1] = -glm::dot(a.down, eye);
  m[3][2] = near;
  m[3][3] = -glm::dot(a.forward, eye);
  return m;
}

glm::vec3 cube_direction(int face, glm::vec2 st) {
  const FaceAxes& a = kFaces[face];
  const glm::vec2 c = st * 2.0f - 1.0f;
  return glm::normalize(a.forward + c.x * a.right + c.y * a.down);
}

std::shared_ptr<const vk::ProgramObjects> make_probe_program(vk::Context& ctx, const ProbeShape& shape) {
  vk::ProgramKey key;
  key.spirv = shape.vs;
  key.spirv.insert(key.spirv.end(), shape.fs.begin(), shape.fs.end());
  key.spec = {static_cast<std::uint32_t>(shape.vs.size()), static_cast<std::uint32_t>(shape.color_format),
              static_cast<std::uint32_t>(shape.depth_format)};
  key.push_bytes = shape.push_bytes;
  auto program = ctx.programs().get(std::move(key), [&] { return make_program(ctx.device(), shape, 0); });
  if (vk::Observer* o = ctx.observer())
    o->graphics_program(program->pipeline.get(), {{shape.vs, shape.fs}, [shape](VkDevice dev, VkPipelineCreateFlags f) {
                                                    return make_program(dev, shape, f);
                                                  }});
  return program;
}

ProbeMaterials::ProbeMaterials(vk::Context& ctx, const scene::Scene& scene)
    : ctx_(ctx), scene_(scene), srgb_view_(scene.textures.size(), -1), linear_view_(scene.textures.size(), -1) {
  const std::uint8_t white[4] = {255, 255, 255, 255};
  textures_.reserve(1 + 2 * scene.textures.size());  // views stay put as textures are added
  textures_.emplace_back(ctx_, 1, 1, VK_FORMAT_R8G8B8A8_UNORM, std::span<const std::uint8_t>(white, 4));
  VkDevice dev = ctx_.device();
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  VkSampler s = VK_NULL_HANDLE;
  vk::check(vkCreateSampler(dev, &si, nullptr, &s), "vkCreateSampler");
  sampler_ = vk::Unique<VkSampler>(s, [dev](VkSampler x) { vkDestroySampler(dev, x, nullptr); });
  const std::size_t materials = std::max<std::size_t>(scene.materials.size(), 1);
  for (std::size_t m = 0; m < materials; ++m) {
    const scene::Material mat = m < scene.materials.size() ? scene.materials[m] : scene::Material{};
    material_views_.push_back({texture_for(mat.base_color_texture, true), texture_for(mat.metal_rough_texture, false)});
  }
}

VkImageView ProbeMaterials::texture_for(int index, bool srgb) {
  if (index < 0 || index >= static_cast<int>(scene_.textures.size())) return textures_.front().view();
  auto& slot = (srgb ? srgb_view_ : linear_view_)[static_cast<std::size_t>(index)];
  if (slot < 0) {
    const auto& t = scene_.textures[static_cast<std::size_t>(index)];
    textures_.emplace_back(ctx_, t.width, t.height, srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                           std::span<const std::uint8_t>(t.rgba8));
    slot = static_cast<int>(textures_.size()) - 1;
  }
  return textures_[static_cast<std::size_t>(slot)].view();
}

void ProbeMaterials::write_set(VkDescriptorSet set, std::size_t m) const {
  const auto& views = material_views_.at(m);
  VkDescriptorImageInfo ii[2] = {{sampler_.get(), views[0], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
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

}  // namespace fg::passes
