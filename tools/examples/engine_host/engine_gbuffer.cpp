// An example engine that draws its own G-buffer and hands the graph its camera. Its G-buffer is
// not ours: its own raster pipeline (engine_gbuffer.vert/.frag), forward Z (0 at the near plane,
// 1 at the far plane, cleared to 1, LESS_OR_EQUAL) and motion vectors in uv pointing from last
// frame's position to this frame's, the conventions our scene.gbuffer does not use. It declares
// them in an fg::View each frame (GpuGraph::set_view), and runs the graph's view.convert, then
// lighting, Hi-Z, SSR, reflection reprojection, composite and TAA on its images.
//
// The test: the same scene (the built-in room, at rest, textures off since this engine draws
// plain materials) through our own G-buffer and the same passes, on the same frames and the same
// device. After --frames frames the last frame's composite (the SSR chain) and TAA outputs of both
// must agree to a PSNR of at least 40 dB (on the colour clamped to [0, 1], peak 1), and the
// validation layer (synchronization included) must report nothing.
//
//   ./build/fg_example_engine_gbuffer [--frames N] [--no-validation]
//
// Exit 0 when both match and validation is clean, 1 otherwise.
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "engine_gbuffer_frag_spirv.h"
#include "engine_gbuffer_vert_spirv.h"
#include "framegraph/core/builder.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/gpu_graph.hpp"
#include "passes/vk_builtin.hpp"

namespace {

constexpr std::uint32_t kW = 256, kH = 144;
constexpr int kJitterPhases = 8;  // the engine's Halton cycle, the same length as our G-buffer's
constexpr double kMinPsnr = 40.0;

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) {
    std::fprintf(stderr, "engine_gbuffer: %s failed (VkResult %d)\n", what, static_cast<int>(r));
    std::exit(1);
  }
}

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
};

std::uint32_t memory_type(const fg::vk::Context& ctx, std::uint32_t bits, VkMemoryPropertyFlags props) {
  const int t = ctx.find_memory_type(bits, props);
  if (t < 0) {
    std::fprintf(stderr, "engine_gbuffer: no suitable memory type\n");
    std::exit(1);
  }
  return static_cast<std::uint32_t>(t);
}

Image make_image(const fg::vk::Context& ctx, VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect) {
  Image img;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {kW, kH, 1};
  ci.mipLevels = 1;
  ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.usage = usage;
  check(vkCreateImage(ctx.device(), &ci, nullptr, &img.image), "vkCreateImage");
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx.device(), img.image, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = memory_type(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  check(vkAllocateMemory(ctx.device(), &ai, nullptr, &img.memory), "vkAllocateMemory");
  check(vkBindImageMemory(ctx.device(), img.image, img.memory, 0), "vkBindImageMemory");
  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = img.image;
  vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vi.format = format;
  vi.subresourceRange = {aspect, 0, 1, 0, 1};
  check(vkCreateImageView(ctx.device(), &vi, nullptr, &img.view), "vkCreateImageView");
  return img;
}

Buffer make_buffer(const fg::vk::Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage) {
  Buffer b;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = size;
  bci.usage = usage;
  check(vkCreateBuffer(ctx.device(), &bci, nullptr, &b.buffer), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), b.buffer, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex =
      memory_type(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  check(vkAllocateMemory(ctx.device(), &ai, nullptr, &b.memory), "vkAllocateMemory");
  check(vkBindBufferMemory(ctx.device(), b.buffer, b.memory, 0), "vkBindBufferMemory");
  check(vkMapMemory(ctx.device(), b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
  return b;
}

// The engine's camera: its own matrices from the scene's scripted pose, forward Z, Vulkan's
// y-down clip space, its own Halton jitter.
struct EngineCamera {
  glm::mat4 view{1.0f}, proj{1.0f}, proj_jittered{1.0f};
  glm::vec2 jitter_px{0.0f};
  glm::vec3 eye{0.0f};
};

EngineCamera engine_camera(const fg::scene::Runtime& rt, int frame) {
  const fg::scene::CameraPose pose = rt.path.pose_at(fg::scene::frame_time(frame));
  EngineCamera c;
  c.eye = pose.position;
  c.view = glm::lookAtRH(pose.position, pose.target, pose.up);
  c.proj = glm::perspectiveRH_ZO(rt.fov_y_radians, static_cast<float>(kW) / static_cast<float>(kH), rt.near, rt.far);
  c.proj[1][1] = -c.proj[1][1];  // Vulkan's clip space has y down
  c.jitter_px = fg::scene::halton_jitter(frame, kJitterPhases);
  const glm::vec3 ndc(2.0f * c.jitter_px.x / kW, 2.0f * c.jitter_px.y / kH, 0.0f);
  c.proj_jittered = glm::translate(glm::mat4(1.0f), ndc) * c.proj;
  return c;
}

// What the engine tells the graph: its matrices and its conventions.
fg::View engine_view(const fg::scene::Runtime& rt, int frame) {
  const EngineCamera cur = engine_camera(rt, frame), prev = engine_camera(rt, std::max(frame - 1, 0));
  fg::View v;
  v.view = fg::scene::from_glm(cur.view);
  v.proj = fg::scene::from_glm(cur.proj);
  v.prev_view = fg::scene::from_glm(prev.view);
  v.prev_proj = fg::scene::from_glm(prev.proj);
  v.jitter_px = {cur.jitter_px.x, cur.jitter_px.y};
  v.prev_jitter_px = {prev.jitter_px.x, prev.jitter_px.y};
  v.eye = {cur.eye.x, cur.eye.y, cur.eye.z};
  v.prev_eye = {prev.eye.x, prev.eye.y, prev.eye.z};
  v.near = rt.near;
  v.far = rt.far;
  v.size = {kW, kH};
  v.depth = {fg::DepthDirection::forward, fg::DepthRange::zero_to_one};
  v.motion = {fg::MotionUnits::uv, fg::MotionDirection::previous_to_current, {1.0f, 1.0f}};
  return v;
}

struct FrameBlock {
  glm::mat4 view, view_proj_jittered, view_proj, prev_view_proj;
};
struct ObjectBlock {
  glm::mat4 model, prev_model;
  glm::vec4 base_color, material;
};
static_assert(sizeof(FrameBlock) == 256 && sizeof(ObjectBlock) == 160);

VkShaderModule shader_module(VkDevice dev, const std::uint32_t* words, std::size_t bytes) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = bytes;
  ci.pCode = words;
  VkShaderModule m = VK_NULL_HANDLE;
  check(vkCreateShaderModule(dev, &ci, nullptr, &m), "vkCreateShaderModule");
  return m;
}

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat kColorFormats[3] = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R8G8B8A8_UNORM,
                                       VK_FORMAT_R16G16_SFLOAT};  // normal, albedo, motion

// The engine's G-buffer: its images, the scene's geometry in one vertex and one index buffer,
// and the pipeline that draws it.
struct EngineGBuffer {
  Image depth;
  Image colors[3];
  Buffer vertices, indices, frame, objects;
  struct Draw {
    std::uint32_t first_index = 0, index_count = 0;
    std::int32_t vertex_offset = 0;
  };
  std::vector<Draw> draws;  // one per scene object, in order
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

void upload_geometry(const fg::vk::Context& ctx, const fg::scene::Scene& scene, EngineGBuffer& g) {
  std::vector<fg::scene::Vertex> verts;
  std::vector<std::uint32_t> idx;
  for (const auto& o : scene.objects) {
    const auto& mesh = scene.meshes[static_cast<std::size_t>(o.mesh)];
    g.draws.push_back({static_cast<std::uint32_t>(idx.size()), static_cast<std::uint32_t>(mesh.indices.size()),
                       static_cast<std::int32_t>(verts.size())});
    verts.insert(verts.end(), mesh.vertices.begin(), mesh.vertices.end());
    idx.insert(idx.end(), mesh.indices.begin(), mesh.indices.end());
  }
  g.vertices = make_buffer(ctx, verts.size() * sizeof(fg::scene::Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  std::memcpy(g.vertices.mapped, verts.data(), verts.size() * sizeof(fg::scene::Vertex));
  g.indices = make_buffer(ctx, idx.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  std::memcpy(g.indices.mapped, idx.data(), idx.size() * sizeof(std::uint32_t));
  g.frame = make_buffer(ctx, sizeof(FrameBlock), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  g.objects = make_buffer(ctx, scene.objects.size() * sizeof(ObjectBlock), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

void create_descriptors(VkDevice dev, EngineGBuffer& g) {
  const VkDescriptorSetLayoutBinding b[2] = {
      {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.bindingCount = 2;
  li.pBindings = b;
  check(vkCreateDescriptorSetLayout(dev, &li, nullptr, &g.set_layout), "vkCreateDescriptorSetLayout");
  const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 4};
  VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &g.set_layout;
  pli.pushConstantRangeCount = 1;
  pli.pPushConstantRanges = &push;
  check(vkCreatePipelineLayout(dev, &pli, nullptr, &g.layout), "vkCreatePipelineLayout");
  const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                         {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pci.maxSets = 1;
  pci.poolSizeCount = 2;
  pci.pPoolSizes = sizes;
  check(vkCreateDescriptorPool(dev, &pci, nullptr, &g.pool), "vkCreateDescriptorPool");
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = g.pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &g.set_layout;
  check(vkAllocateDescriptorSets(dev, &ai, &g.set), "vkAllocateDescriptorSets");
  const VkDescriptorBufferInfo bi[2] = {{g.frame.buffer, 0, VK_WHOLE_SIZE}, {g.objects.buffer, 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
  for (std::uint32_t i = 0; i < 2; ++i) {
    w[i].dstSet = g.set;
    w[i].dstBinding = i;
    w[i].descriptorCount = 1;
    w[i].descriptorType = b[i].descriptorType;
    w[i].pBufferInfo = &bi[i];
  }
  vkUpdateDescriptorSets(dev, 2, w, 0, nullptr);
}

// The raster pipeline: forward Z (LESS_OR_EQUAL against a clear of 1), both faces drawn.
void create_pipeline(VkDevice dev, EngineGBuffer& g) {
  VkShaderModule vs = shader_module(dev, engine_gbuffer_vert_spirv, sizeof(engine_gbuffer_vert_spirv));
  VkShaderModule fs = shader_module(dev, engine_gbuffer_frag_spirv, sizeof(engine_gbuffer_frag_spirv));
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs;
  stages[1].pName = "main";
  const VkVertexInputBindingDescription vb{0, sizeof(fg::scene::Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                   {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vi.vertexBindingDescriptionCount = 1;
  vi.pVertexBindingDescriptions = &vb;
  vi.vertexAttributeDescriptionCount = 2;
  vi.pVertexAttributeDescriptions = va;
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  const VkViewport viewport{0, 0, float(kW), float(kH), 0, 1};
  const VkRect2D scissor{{0, 0}, {kW, kH}};
  VkPipelineViewportStateCreateInfo vps{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vps.viewportCount = 1;
  vps.pViewports = &viewport;
  vps.scissorCount = 1;
  vps.pScissors = &scissor;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = VK_TRUE;
  ds.depthWriteEnable = VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;  // forward Z
  VkPipelineColorBlendAttachmentState blend[3]{};
  for (auto& b : blend) b.colorWriteMask = 0xF;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 3;
  cb.pAttachments = blend;
  VkPipelineRenderingCreateInfo pr{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  pr.colorAttachmentCount = 3;
  pr.pColorAttachmentFormats = kColorFormats;
  pr.depthAttachmentFormat = kDepthFormat;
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
  gi.layout = g.layout;
  check(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gi, nullptr, &g.pipeline), "vkCreateGraphicsPipelines");
  vkDestroyShaderModule(dev, vs, nullptr);
  vkDestroyShaderModule(dev, fs, nullptr);
}

EngineGBuffer create_gbuffer(const fg::vk::Context& ctx, const fg::scene::Scene& scene) {
  EngineGBuffer g;
  g.depth = make_image(ctx, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                       VK_IMAGE_ASPECT_DEPTH_BIT);
  for (int i = 0; i < 3; ++i)
    g.colors[i] = make_image(ctx, kColorFormats[i], VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                             VK_IMAGE_ASPECT_COLOR_BIT);
  upload_geometry(ctx, scene, g);
  create_descriptors(ctx.device(), g);
  create_pipeline(ctx.device(), g);
  return g;
}

void destroy_gbuffer(const fg::vk::Context& ctx, EngineGBuffer& g) {
  VkDevice dev = ctx.device();
  vkDestroyPipeline(dev, g.pipeline, nullptr);
  vkDestroyPipelineLayout(dev, g.layout, nullptr);
  vkDestroyDescriptorPool(dev, g.pool, nullptr);
  vkDestroyDescriptorSetLayout(dev, g.set_layout, nullptr);
  for (Buffer* b : {&g.vertices, &g.indices, &g.frame, &g.objects}) {
    vkDestroyBuffer(dev, b->buffer, nullptr);
    vkFreeMemory(dev, b->memory, nullptr);
  }
  for (Image* img : {&g.depth, &g.colors[0], &g.colors[1], &g.colors[2]}) {
    vkDestroyImageView(dev, img->view, nullptr);
    vkDestroyImage(dev, img->image, nullptr);
    vkFreeMemory(dev, img->memory, nullptr);
  }
}

// This frame's matrices and objects, written where the draw reads them (the previous frame has
// completed: every frame is submitted and waited for).
void write_frame_data(const fg::scene::Runtime& rt, int frame, EngineGBuffer& g) {
  const EngineCamera cur = engine_camera(rt, frame), prev = engine_camera(rt, std::max(frame - 1, 0));
  const FrameBlock fb{cur.view, cur.proj_jittered * cur.view, cur.proj * cur.view, prev.proj * prev.view};
  std::memcpy(g.frame.mapped, &fb, sizeof(fb));
  const double t = fg::scene::frame_time(frame), t_prev = fg::scene::frame_time(std::max(frame - 1, 0));
  auto* objects = static_cast<ObjectBlock*>(g.objects.mapped);
  for (std::size_t i = 0; i < rt.scene.objects.size(); ++i) {
    const auto& o = rt.scene.objects[i];
    const auto& m =
        rt.scene.materials[static_cast<std::size_t>(rt.scene.meshes[static_cast<std::size_t>(o.mesh)].material)];
    objects[i] = {o.model_at(t), o.model_at(t_prev), m.base_color, glm::vec4(m.roughness, m.metalness, 0, 0)};
  }
}

VkImageMemoryBarrier2 to_attachment(VkImage image, bool depth) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;  // whatever the graph did with it last frame
  b.srcAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
  b.dstStageMask = depth ? VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT
                         : VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  b.dstAccessMask = depth
                        ? VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT
                        : VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;  // cleared: last frame's contents are not needed
  b.newLayout = depth ? VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {
      depth ? VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT) : VkImageAspectFlags(VK_IMAGE_ASPECT_COLOR_BIT), 0, 1, 0,
      1};
  return b;
}

// The engine's G-buffer pass: clears (depth to 1, the far plane in forward Z) and draws every
// object. Leaves the images as the graph's imports declare them on entry.
void draw_gbuffer(VkCommandBuffer cmd, const EngineGBuffer& g) {
  VkImageMemoryBarrier2 barriers[4] = {to_attachment(g.depth.image, true), to_attachment(g.colors[0].image, false),
                                       to_attachment(g.colors[1].image, false),
                                       to_attachment(g.colors[2].image, false)};
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.imageMemoryBarrierCount = 4;
  di.pImageMemoryBarriers = barriers;
  vkCmdPipelineBarrier2(cmd, &di);
  VkRenderingAttachmentInfo colors[3];
  for (int i = 0; i < 3; ++i) {
    colors[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    colors[i].imageView = g.colors[i].view;
    colors[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    colors[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    colors[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  }
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = g.depth.view;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  depth.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {kW, kH}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 3;
  ri.pColorAttachments = colors;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g.pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g.layout, 0, 1, &g.set, 0, nullptr);
  const VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(cmd, 0, 1, &g.vertices.buffer, &offset);
  vkCmdBindIndexBuffer(cmd, g.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
  for (std::uint32_t i = 0; i < g.draws.size(); ++i) {
    vkCmdPushConstants(cmd, g.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, 4, &i);
    vkCmdDrawIndexed(cmd, g.draws[i].index_count, 1, g.draws[i].first_index, g.draws[i].vertex_offset, 0);
  }
  vkCmdEndRendering(cmd);
}

// What both graphs run on a G-buffer (depth, normal, albedo, motion, in the internal conventions):
// lighting, Hi-Z, SSR, reflection reprojection and composite (the SSR chain, into `lit`), then TAA.
void post_chain(fg::GraphBuilder& b) {
  b.texture("hdr", fg::Format::rgba16f);
  b.texture("hiz", fg::Format::r32f);
  b.texture("ssr_hit", fg::Format::rgba32f);
  b.texture("reflection", fg::Format::rgba16f).history();
  b.texture("lit", fg::Format::rgba16f);
  b.texture("taa_out", fg::Format::rgba16f).history();
  b.pass("lighting", "scene.lighting")
      .read("depth", fg::Access::sampled, "depth")
      .read("normal", fg::Access::sampled, "normal")
      .read("albedo", fg::Access::sampled, "albedo")
      .write("hdr", fg::Access::storage_write, "color");
  b.pass("hiz", "hiz.build").read("depth", fg::Access::sampled, "depth").write("hiz", fg::Access::storage_write, "hiz");
  b.pass("ssr", "ssr.hiz")
      .read("depth", fg::Access::sampled, "depth")
      .read("normal", fg::Access::sampled, "normal")
      .read("hiz", fg::Access::sampled, "hiz")
      .write("ssr_hit", fg::Access::storage_write, "hit");
  b.pass("reflections", "reflect.reproject")
      .param("method", {std::string("candidates"), {}})
      .param("clamp", {std::string("variance"), {}})
      .read("ssr_hit", fg::Access::sampled, "hit")
      .read("hdr", fg::Access::sampled, "color")
      .read("depth", fg::Access::sampled, "depth")
      .read("normal", fg::Access::sampled, "normal")
      .read("motion", fg::Access::sampled, "motion")
      .read_prev("reflection", fg::Access::sampled, "history")
      .write("reflection", fg::Access::storage_write, "reflection");
  b.pass("composite", "composite")
      .read("hdr", fg::Access::sampled, "color")
      .read("reflection", fg::Access::sampled, "reflection")
      .read("normal", fg::Access::sampled, "normal")
      .read("albedo", fg::Access::sampled, "albedo")
      .write("lit", fg::Access::storage_write, "color");
  b.pass("taa", "taa")
      .read("lit", fg::Access::sampled, "color")
      .read_prev("taa_out", fg::Access::sampled, "history")
      .read("depth", fg::Access::sampled, "depth")
      .read("motion", fg::Access::sampled, "motion")
      .write("taa_out", fg::Access::storage_write, "color");
  b.output("lit");
  b.output("taa_out");
  b.output("motion");  // kept to the end of the frame (not aliased), so it can be read back
}

// Ours: scene.gbuffer draws the G-buffer in the internal conventions and publishes its view.
fg::GraphDesc our_graph() {
  fg::GraphBuilder b({kW, kH});
  b.texture("depth", fg::Format::d32f);
  b.texture("normal", fg::Format::rgba16f);
  b.texture("albedo", fg::Format::rgba8);
  b.texture("motion", fg::Format::rg16f);
  b.pass("gbuffer", "scene.gbuffer")
      .write("depth", fg::Access::depth_write, "depth")
      .write("normal", fg::Access::color, "normal")
      .write("albedo", fg::Access::color, "albedo")
      .write("motion", fg::Access::color, "motion");
  post_chain(b);
  return std::move(b).build();
}

// The engine's: its four images imported as its G-buffer pass leaves them, then view.convert
// turning its depth and motion into the internal conventions, then the same passes.
fg::GraphDesc engine_graph() {
  fg::GraphBuilder b({kW, kH});
  const fg::ExternalState depth_state{fg::Layout::depth_attachment, fg::kStageLateFragmentTests,
                                      fg::kAccessDepthStencilWrite};
  const fg::ExternalState color_state{fg::Layout::color_attachment, fg::kStageColorAttachmentOutput,
                                      fg::kAccessColorAttachmentWrite};
  b.texture("engine_depth", fg::Format::d32f).extent(kW, kH).imported(depth_state, depth_state, true);
  b.texture("normal", fg::Format::rgba16f).extent(kW, kH).imported(color_state, color_state, true);
  b.texture("albedo", fg::Format::rgba8).extent(kW, kH).imported(color_state, color_state, true);
  b.texture("engine_motion", fg::Format::rg16f).extent(kW, kH).imported(color_state, color_state, true);
  b.texture("depth", fg::Format::r32f);
  b.texture("motion", fg::Format::rg16f);
  b.pass("convert", "view.convert")
      .read("engine_depth", fg::Access::sampled, "depth")
      .read("engine_motion", fg::Access::sampled, "motion")
      .write("depth", fg::Access::storage_write, "depth")
      .write("motion", fg::Access::storage_write, "motion");
  post_chain(b);
  return std::move(b).build();
}

float half_to_float(std::uint16_t h) {
  const int e = (h >> 10) & 0x1f, m = h & 0x3ff;
  const float sign = (h & 0x8000) ? -1.0f : 1.0f;
  if (e == 0) return sign * std::ldexp(static_cast<float>(m), -24);
  if (e == 31) return m ? std::nanf("") : sign * INFINITY;
  return sign * std::ldexp(static_cast<float>(m + 1024), e - 25);
}

// PSNR (dB, peak 1) between two rgba16f readbacks on their rgb clamped to [0, 1]; a non-finite
// value counts as the largest error. +infinity when they are equal.
double psnr(const fg::vk::Readback& a, const fg::vk::Readback& b) {
  const std::size_t n = std::size_t{kW} * kH;
  if (a.bytes.size() != n * 8 || b.bytes.size() != n * 8) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      std::uint16_t ha, hb;
      std::memcpy(&ha, &a.bytes[i * 8 + k * 2], 2);
      std::memcpy(&hb, &b.bytes[i * 8 + k * 2], 2);
      const float x = half_to_float(ha), y = half_to_float(hb);
      const double d =
          std::isfinite(x) && std::isfinite(y) ? std::clamp(x, 0.0f, 1.0f) - std::clamp(y, 0.0f, 1.0f) : 1.0;
      sum += d * d;
    }
  const double mse = sum / static_cast<double>(n * 3);
  return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : INFINITY;
}

// How the engine's motion, converted by view.convert, agrees with our G-buffer's (both rg16f,
// pixels, current to previous): pixels that differ by more than 0.01 px, and pixels of ours that
// move by at least 0.1 px (so the comparison is not of zeros alone; the room's sphere moves about
// 0.45 px a frame at this size).
struct MotionAgreement {
  int differ = 0, moving = 0;
  float max_diff = 0.0f;
};

MotionAgreement compare_motion(const fg::vk::Readback& engine, const fg::vk::Readback& ours) {
  MotionAgreement m;
  const std::size_t n = std::size_t{kW} * kH;
  if (engine.bytes.size() != n * 4 || ours.bytes.size() != n * 4) return {static_cast<int>(n), 0, INFINITY};
  for (std::size_t i = 0; i < n; ++i) {
    float e[2], o[2];
    for (std::size_t k = 0; k < 2; ++k) {
      std::uint16_t he, ho;
      std::memcpy(&he, &engine.bytes[i * 4 + k * 2], 2);
      std::memcpy(&ho, &ours.bytes[i * 4 + k * 2], 2);
      e[k] = half_to_float(he);
      o[k] = half_to_float(ho);
    }
    const float d = std::max(std::abs(e[0] - o[0]), std::abs(e[1] - o[1]));
    if (!(d <= 0.01f)) ++m.differ;
    if (std::isfinite(d)) m.max_diff = std::max(m.max_diff, d);
    if (std::max(std::abs(o[0]), std::abs(o[1])) >= 0.1f) ++m.moving;
  }
  return m;
}

bool parse_args(int argc, char** argv, int& frames, bool& validation) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::max(2, std::atoi(argv[++i]));
    else if (a == "--no-validation")
      validation = false;
    else
      return false;
  }
  return true;
}

// The built-in room at rest, with plain materials (this engine draws no textures).
bool make_runtime(fg::scene::Runtime& rt) {
  fg::Diagnostics diags;
  auto scene = fg::scene::make_builtin_scene("room", diags);
  if (!scene) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return false;
  }
  for (auto& m : scene->materials) m.base_color_texture = m.metal_rough_texture = -1;
  rt.scene = std::move(*scene);
  auto path = fg::scene::camera_path("static", rt.scene, diags);
  if (!path) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return false;
  }
  rt.path = *path;
  return true;
}

// Renders `frames` frames through both graphs and compares the last one's outputs. 0 or 1.
int render_and_compare(fg::vk::Context& ctx, fg::scene::Runtime& rt, EngineGBuffer& g, int frames) {
  const auto lib = fg::passes::builtin_pass_library();
  fg::Diagnostics diags;
  fg::vk::GpuGraphOptions eo;  // no scene runtime: the engine's view is all the passes get
  eo.imports["engine_depth"] = {g.depth.image, g.depth.view, {kW, kH}};
  eo.imports["normal"] = {g.colors[0].image, g.colors[0].view, {kW, kH}};
  eo.imports["albedo"] = {g.colors[1].image, g.colors[1].view, {kW, kH}};
  eo.imports["engine_motion"] = {g.colors[2].image, g.colors[2].view, {kW, kH}};
  fg::vk::GpuGraph engine(ctx, engine_graph(), lib, eo, diags);
  fg::vk::GpuGraphOptions oo;
  oo.runtime = &rt;
  fg::vk::GpuGraph ours(ctx, our_graph(), lib, oo, diags);
  if (!engine.ok() || !ours.ok()) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return 1;
  }
  for (int f = 0; f < frames; ++f) {
    write_frame_data(rt, f, g);
    ctx.submit_and_wait([&](VkCommandBuffer cmd) {
      draw_gbuffer(cmd, g);
      engine.set_view(engine_view(rt, f));
      engine.record(cmd, static_cast<std::uint64_t>(f));
      ours.record(cmd, static_cast<std::uint64_t>(f));
    });
  }
  const auto last = static_cast<std::uint64_t>(frames - 1);
  int status = 0;
  for (const char* out : {"lit", "taa_out"}) {
    const auto a = engine.read(out, last), b = ours.read(out, last);
    const double db = a && b ? psnr(*a, *b) : 0.0;
    std::printf("engine_gbuffer: %-7s (%s) engine's forward-Z, uv G-buffer vs ours: PSNR %.2f dB (at least %.0f)\n",
                out, std::string(out) == "lit" ? "SSR chain" : "TAA", db, kMinPsnr);
    if (!(db >= kMinPsnr)) status = 1;
  }
  const auto em = engine.read("motion", last), om = ours.read("motion", last);
  const MotionAgreement m = em && om ? compare_motion(*em, *om) : MotionAgreement{int(kW * kH), 0, INFINITY};
  std::printf(
      "engine_gbuffer: motion converted from uv previous-to-current vs ours: %d pixel(s) moving, %d of %u "
      "differ by more than 0.01 px (largest %.4f px)\n",
      m.moving, m.differ, kW * kH, m.max_diff);
  if (m.moving < 100 || m.differ > static_cast<int>(kW * kH / 500)) status = 1;
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 16;
  bool validation = true;
  if (!parse_args(argc, argv, frames, validation)) {
    std::fprintf(stderr, "usage: %s [--frames N] [--no-validation]\n", argv[0]);
    return 2;
  }
  fg::scene::Runtime rt;
  if (!make_runtime(rt)) return 1;
  fg::vk::ContextOptions opts;
  opts.validation = validation;
  fg::vk::Context ctx(opts);
  EngineGBuffer g = create_gbuffer(ctx, rt.scene);
  int status = render_and_compare(ctx, rt, g, frames);
  check(vkDeviceWaitIdle(ctx.device()), "vkDeviceWaitIdle");
  destroy_gbuffer(ctx, g);
  const fg::vk::ValidationCounts counts = ctx.close();
  std::printf(
      "engine_gbuffer: %d frames of %ux%u on the same device; validation (synchronization included): %s, %d "
      "error(s)\n",
      frames, kW, kH, validation ? "on" : "off", counts.errors);
  for (std::size_t i = 0; i < counts.messages.size() && i < 5; ++i)
    std::fprintf(stderr, "  %s\n", counts.messages[i].c_str());
  if (counts.errors > 0) status = 1;
  return status;
}
