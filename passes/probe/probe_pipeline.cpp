// probe.capture's program and face projections (probe_pipeline.hpp).
#include "passes/probe/probe_pipeline.hpp"

#include <span>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/observer.hpp"
#include "passes/mesh_pipeline.hpp"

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
  o.pipeline =
      make_mesh_pipeline(dev, pl, s.vs, s.fs, std::span<const VkFormat>(&s.color_format, 1), s.depth_format, flags);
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

}  // namespace fg::passes
