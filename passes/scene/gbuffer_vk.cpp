// scene.gbuffer on Vulkan: rasterises the run's scene with dynamic rendering into reverse-Z depth,
// view-space normal + roughness, base colour + metalness and motion vectors.
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <memory>
#include <span>

#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/mesh_pipeline.hpp"
#include "passes/scene/scene_params.hpp"
#include "passes/scene_textures.hpp"
#include "passes/vk_builtin.hpp"
#include "scene_shaders.hpp"
#include "shaders/scene/scene_interface.h"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;

using FrameUniforms = gpu::GBufferFrame;
using ObjectPush = gpu::GBufferObject;

class GBuffer : public vk::PassImpl {
 public:
  explicit GBuffer(vk::CreateContext& cc) : ctx_(cc.ctx) {
    rt_ = cc.runtime;
    if (!rt_) throw vk::Error("pass '" + cc.pass.name + "' (scene.gbuffer) needs a scene; run it through fg run");
    jitter_ = cc.params[scene_params::kJitter];
    phases_ = cc.params[scene_params::kJitterPhases];
    object_motion_ = cc.params[scene_params::kObjectMotion];
    lod_bias_ = cc.params[scene_params::kLodBias];
    depth_ = cc.output("depth");
    colors_ = {cc.output("normal"), cc.output("albedo"), cc.optional_output("motion")};
    VkDevice dev = ctx_.device();
    const auto& sc = rt_->scene;

    // Geometry: every mesh in one vertex and one index buffer.
    std::vector<scene::Vertex> vertices;
    std::vector<std::uint32_t> indices;
    for (const auto& m : sc.meshes) {
      draws_.push_back({static_cast<std::uint32_t>(indices.size()), static_cast<std::int32_t>(vertices.size()),
                        static_cast<std::uint32_t>(m.indices.size()), m.material});
      vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
      indices.insert(indices.end(), m.indices.begin(), m.indices.end());
    }
    vbo_ = vk::HostBuffer(ctx_, vertices.size() * sizeof(scene::Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!vertices.empty()) vbo_.write(vertices.data(), vertices.size() * sizeof(scene::Vertex));
    ibo_ = vk::HostBuffer(ctx_, indices.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!indices.empty()) ibo_.write(indices.data(), indices.size() * sizeof(std::uint32_t));
    for (auto& u : ubo_) u = vk::HostBuffer(ctx_, sizeof(FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    // Per-object data in a storage buffer indexed by a 4-byte push constant: lavapipe allows only
    // 128 bytes of push constants.
    const std::size_t objects = std::max<std::size_t>(sc.objects.size(), 1);
    for (auto& o : objects_) o = vk::HostBuffer(ctx_, objects * sizeof(ObjectPush), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

    textures_ = std::make_unique<SceneTextures>(ctx_, sc);

    // Set 0: per-frame uniforms (one set per parity). Set 1: one per material.
    const VkDescriptorSetLayoutBinding frame_bindings[2] = {
        {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    const VkDescriptorSetLayoutBinding mat_bindings[2] = {
        {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    build_program(cc, frame_bindings, mat_bindings);
    const std::size_t materials = std::max<std::size_t>(sc.materials.size(), 1);
    const VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 2},
                                           {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2},
                                           {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, static_cast<std::uint32_t>(2 * materials)}};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.maxSets = static_cast<std::uint32_t>(2 + materials);
    pi.poolSizeCount = 3;
    pi.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    vk::check(vkCreateDescriptorPool(dev, &pi, nullptr, &pool), "vkCreateDescriptorPool");
    pool_ = vk::Unique<VkDescriptorPool>(pool, [dev](VkDescriptorPool x) { vkDestroyDescriptorPool(dev, x, nullptr); });
    for (int parity = 0; parity < 2; ++parity) {
      frame_sets_[parity] = allocate(program_->set_layouts[0].get());
      const VkDescriptorBufferInfo bi[2] = {{ubo_[parity].get(), 0, sizeof(FrameUniforms)},
                                            {objects_[parity].get(), 0, VK_WHOLE_SIZE}};
      VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
      for (std::uint32_t i = 0; i < 2; ++i) {
        w[i].dstSet = frame_sets_[parity];
        w[i].dstBinding = i;
        w[i].descriptorCount = 1;
        w[i].descriptorType = i == 0 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        w[i].pBufferInfo = &bi[i];
      }
      vkUpdateDescriptorSets(dev, 2, w, 0, nullptr);
    }
    for (std::size_t m = 0; m < materials; ++m) {
      material_sets_.push_back(allocate(program_->set_layouts[1].get()));
      textures_->write_set(material_sets_.back(), m);
    }
  }

  void record(vk::RecordContext& rc) override {
    const vk::BoundImage* depth = rc.res.image(depth_, rc.frame.phase);
    // At a render scale below the graph's largest, the part of the images this frame covers.
    const Extent2D size = rc.extent(depth_);
    // Rendered below the display size, the image frames what the display does (its aspect), and
    // the jitter sequence is long enough to cover each display pixel: 8 x (display / render)^2
    // phases when the param leaves it to the graph (0), as FSR 2 does.
    const Extent2D display = rc.frame.display.width > 0 ? rc.frame.display : size;
    const float aspect = static_cast<float>(display.width) / static_cast<float>(std::max<std::uint32_t>(display.height, 1));
    const double ratio = static_cast<double>(display.width) / static_cast<double>(std::max<std::uint32_t>(size.width, 1));
    const int phases = phases_ > 0 ? phases_ : std::max(8, static_cast<int>(std::ceil(8.0 * ratio * ratio - 1e-6)));
    const bool scaled = size != display;
    const auto cur = rt_->camera(rc.frame.index, size, jitter_, phases, scaled ? aspect : 0.0f);
    // Frame 0 has no previous frame: motion is measured against the same pose (zero for statics).
    const auto prev =
        rt_->camera(rc.frame.index > 0 ? rc.frame.index - 1 : 0, size, jitter_, phases, scaled ? aspect : 0.0f);
    rt_->drawn = {rc.frame.index, cur, prev};
    rc.publish_view(scene::make_view(cur, prev));  // what the later passes of the frame read
    FrameUniforms u{};
    u.view = cur.view;
    u.view_proj_jittered = cur.view_proj_jittered;
    u.view_proj = cur.view_proj;
    u.prev_view_proj = prev.view_proj;
    u.size = glm::vec4(static_cast<float>(size.width), static_cast<float>(size.height),
                       1.0f / static_cast<float>(size.width), 1.0f / static_cast<float>(size.height));
    if (rt_->mirror) {
      u.clip_plane = *rt_->mirror;
      u.flags.x = 1.0f;
    }
    // Below the display size, textures are sampled as sharp as the display would sample them:
    // log2(render / display) more (FSR 2's rule), on top of the param.
    u.sampling.x = frame_lod_bias() + (scaled ? static_cast<float>(std::log2(1.0 / ratio)) : 0.0f);
    ubo_[rc.frame.parity].write(&u, sizeof(u));

    VkRenderingAttachmentInfo colors[3];
    for (int i = 0; i < 3; ++i) {
      colors[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      const vk::BoundImage* img = rc.res.image(colors_[static_cast<std::size_t>(i)], rc.frame.phase);
      colors[i].imageView = img ? img->view : VK_NULL_HANDLE;
      colors[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      colors[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      colors[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    }
    VkRenderingAttachmentInfo depth_att{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth_att.imageView = depth->view;
    depth_att.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    depth_att.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth_att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth_att.clearValue.depthStencil = {0.0f, 0};  // reverse-Z: far
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {size.width, size.height}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = colors[2].imageView ? 3 : 2;
    ri.pColorAttachments = colors;
    ri.pDepthAttachment = &depth_att;
    vkCmdBeginRendering(rc.cmd, &ri);
    const VkViewport vp{0, 0, static_cast<float>(size.width), static_cast<float>(size.height), 0, 1};
    const VkRect2D scissor{{0, 0}, {size.width, size.height}};
    vkCmdSetViewport(rc.cmd, 0, 1, &vp);
    vkCmdSetScissor(rc.cmd, 0, 1, &scissor);
    if (vk::Observer* o = vk::detail::recording_observer()) o->bound_graphics(rc.cmd, program_->pipeline.get());
    vkCmdBindPipeline(rc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, program_->pipeline.get());
    vkCmdBindDescriptorSets(rc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, program_->layout.get(), 0, 1,
                            &frame_sets_[rc.frame.parity], 0, nullptr);
    const VkDeviceSize zero = 0;
    VkBuffer vb = vbo_.get();
    vkCmdBindVertexBuffers(rc.cmd, 0, 1, &vb, &zero);
    vkCmdBindIndexBuffer(rc.cmd, ibo_.get(), 0, VK_INDEX_TYPE_UINT32);
    const auto& sc = rt_->scene;
    for (std::uint32_t oi = 0; oi < sc.objects.size(); ++oi) {
      const auto& obj = sc.objects[oi];
      if (obj.mesh < 0 || obj.mesh >= static_cast<int>(draws_.size())) continue;
      const auto& d = draws_[static_cast<std::size_t>(obj.mesh)];
      if (d.count == 0) continue;
      const int mi = d.material >= 0 && d.material < static_cast<int>(material_sets_.size()) ? d.material : 0;
      const scene::Material mat = mi < static_cast<int>(sc.materials.size()) ? sc.materials[static_cast<std::size_t>(mi)]
                                                                            : scene::Material{};
      ObjectPush push{obj.model_at(cur.seconds), obj.model_at(object_motion_ ? prev.seconds : cur.seconds),
                      mat.base_color, glm::vec4(mat.roughness, mat.metalness, 0, 0)};
      vkCmdBindDescriptorSets(rc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, program_->layout.get(), 1, 1,
                              &material_sets_[static_cast<std::size_t>(mi)], 0, nullptr);
      objects_[rc.frame.parity].write(&push, sizeof(push), oi * sizeof(ObjectPush));
      vkCmdPushConstants(rc.cmd, program_->layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(oi), &oi);
      vkCmdDrawIndexed(rc.cmd, d.count, 1, d.first, d.vertex_offset, 0);
    }
    vkCmdEndRendering(rc.cmd);
  }

 private:
  // The LOD bias of this frame's material textures (log2 texels; negative sharpens): the runtime's
  // override when a host sets one (an upscaler's log2(render width / display width)), else the param.
  float frame_lod_bias() const { return rt_->lod_bias_override.value_or(lod_bias_); }

  struct Draw {
    std::uint32_t first;
    std::int32_t vertex_offset;
    std::uint32_t count;
    int material;
  };

  static vk::Unique<VkDescriptorSetLayout> make_set_layout(VkDevice dev, const VkDescriptorSetLayoutBinding* b,
                                                           std::uint32_t n) {
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    ci.bindingCount = n;
    ci.pBindings = b;
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    vk::check(vkCreateDescriptorSetLayout(dev, &ci, nullptr, &l), "vkCreateDescriptorSetLayout");
    return vk::Unique<VkDescriptorSetLayout>(l, [dev](VkDescriptorSetLayout x) { vkDestroyDescriptorSetLayout(dev, x, nullptr); });
  }

  VkDescriptorSet allocate(VkDescriptorSetLayout layout) {
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool_.get();
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    vk::check(vkAllocateDescriptorSets(ctx_.device(), &ai, &set), "vkAllocateDescriptorSets");
    return set;
  }

  // What the program is made from, kept whole so the cost model can make it again elsewhere.
  struct Shape {
    std::vector<std::uint32_t> vs, fs;
    std::uint32_t colors = 2;
    VkFormat formats[3] = {VK_FORMAT_UNDEFINED, VK_FORMAT_UNDEFINED, VK_FORMAT_UNDEFINED};
    VkFormat depth_format = VK_FORMAT_UNDEFINED;
    VkDescriptorSetLayoutBinding frame_bindings[2], mat_bindings[2];
  };

  // The set layouts, pipeline layout and pipeline, from the context's program cache: made again
  // only when the shaders, the attachment formats or the bindings differ from a program made before.
  void build_program(vk::CreateContext& cc, const VkDescriptorSetLayoutBinding (&frame_bindings)[2],
                     const VkDescriptorSetLayoutBinding (&mat_bindings)[2]) {
    const bool motion = colors_[2].bound();
    const std::span<const std::uint32_t> vs_words = shaders::scene::gbuffer_vert();
    const std::span<const std::uint32_t> fs_words =
        motion ? shaders::scene::gbuffer_frag() : shaders::scene::gbuffer_no_motion_frag();
    Shape shape;
    shape.vs.assign(vs_words.begin(), vs_words.end());
    shape.fs.assign(fs_words.begin(), fs_words.end());
    shape.colors = motion ? 3 : 2;
    for (std::size_t i = 0; i < 3; ++i)
      shape.formats[i] = colors_[i] ? cc.image(colors_[i]).format : VK_FORMAT_UNDEFINED;
    shape.depth_format = cc.image(depth_).format;
    std::copy(std::begin(frame_bindings), std::end(frame_bindings), shape.frame_bindings);
    std::copy(std::begin(mat_bindings), std::end(mat_bindings), shape.mat_bindings);
    vk::ProgramKey key;
    key.spirv = shape.vs;
    key.spirv.insert(key.spirv.end(), shape.fs.begin(), shape.fs.end());
    key.spec = {static_cast<std::uint32_t>(shape.vs.size()), shape.colors,
                static_cast<std::uint32_t>(shape.depth_format)};
    for (const VkFormat f : shape.formats) key.spec.push_back(static_cast<std::uint32_t>(f));
    for (const auto* set : {&frame_bindings, &mat_bindings})
      for (const auto& b : *set)
        key.kinds.insert(key.kinds.end(), {b.binding, static_cast<std::uint32_t>(b.descriptorType), b.stageFlags});
    key.push_bytes = sizeof(std::uint32_t);
    program_ = ctx_.programs().get(std::move(key), [&] { return make_program(ctx_.device(), shape, 0); });
    if (vk::Observer* o = ctx_.observer())
      o->graphics_program(program_->pipeline.get(),
                          {{shape.vs, shape.fs}, [shape](VkDevice dev, VkPipelineCreateFlags flags) {
                             return make_program(dev, shape, flags);
                           }});
  }

  static vk::ProgramObjects make_program(VkDevice dev, const Shape& s, VkPipelineCreateFlags flags) {
    vk::ProgramObjects o;
    o.set_layouts.push_back(make_set_layout(dev, s.frame_bindings, 2));
    o.set_layouts.push_back(make_set_layout(dev, s.mat_bindings, 2));
    const VkDescriptorSetLayout sets[2] = {o.set_layouts[0].get(), o.set_layouts[1].get()};
    o.layout = make_pipeline_layout(dev, sets);
    o.pipeline = make_mesh_pipeline(dev, o.layout.get(), s.vs, s.fs, std::span<const VkFormat>(s.formats, s.colors),
                                    s.depth_format, flags);
    return o;
  }

  static vk::Unique<VkPipelineLayout> make_pipeline_layout(VkDevice dev, const VkDescriptorSetLayout (&sets)[2]) {
    const VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(std::uint32_t)};
    VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    li.setLayoutCount = 2;
    li.pSetLayouts = sets;
    li.pushConstantRangeCount = 1;
    li.pPushConstantRanges = &range;
    VkPipelineLayout pl = VK_NULL_HANDLE;
    vk::check(vkCreatePipelineLayout(dev, &li, nullptr, &pl), "vkCreatePipelineLayout");
    return vk::Unique<VkPipelineLayout>(pl, [dev](VkPipelineLayout x) { vkDestroyPipelineLayout(dev, x, nullptr); });
  }

  vk::Context& ctx_;
  scene::Runtime* rt_ = nullptr;
  bool jitter_ = true;
  int phases_ = 8;
  bool object_motion_ = true;
  vk::SlotRef depth_;
  std::array<vk::SlotRef, 3> colors_;  // normal, albedo, motion (optional)
  std::vector<Draw> draws_;
  vk::HostBuffer vbo_, ibo_;
  vk::HostBuffer ubo_[2];
  vk::HostBuffer objects_[2];
  float lod_bias_ = 0.0f;
  std::unique_ptr<SceneTextures> textures_;
  std::shared_ptr<const vk::ProgramObjects> program_;  // set layouts (frame, material), layout, pipeline
  vk::Unique<VkDescriptorPool> pool_;
  VkDescriptorSet frame_sets_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  std::vector<VkDescriptorSet> material_sets_;
};

// scene.lighting: one compute dispatch; the light direction goes to view space on the CPU.
class Lighting : public vk::ComputePass {
 public:
  explicit Lighting(vk::CreateContext& cc)
      : ComputePass(cc, shaders::scene::lighting_comp(),
                    {{cc.input("depth"), Kind::sampled},
                     {cc.input("normal"), Kind::sampled},
                     {cc.input("albedo"), Kind::sampled},
                     {cc.output("color"), Kind::storage_image}},
                    sizeof(gpu::LightingPush), cc.output("color")) {
    name_ = cc.pass.name;
    color_ = cc.output("color");
    auto vec3 = [&](Param<Vec<3>> key) {
      const auto v = cc.params[key];
      return glm::vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
    };
    sun_dir_ = vec3(scene_params::kSunDirection);
    sun_color_ = vec3(scene_params::kSunColor) * cc.params[scene_params::kSunIntensity];
    ambient_ = cc.params[scene_params::kAmbient];
  }
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    const View* view = rc.view();
    if (!view) throw vk::Error("pass '" + name_ + "' (scene.lighting): frame " + std::to_string(rc.frame.index) +
                               " has no view: draw a G-buffer before it, or set the engine's (GpuGraph::set_view)");
    const scene::ViewCamera cam = scene::view_camera(*view);
    gpu::LightingPush p;
    p.inv_proj = glm::inverse(cam.proj);
    const glm::vec3 towards = glm::normalize(glm::mat3(cam.view) * -glm::normalize(sun_dir_));
    p.light_dir = glm::vec4(towards, 0);
    p.light_color = glm::vec4(sun_color_, 0);
    p.ambient = glm::vec4(glm::vec3(ambient_), 0);
    const Extent2D e = rc.extent(color_);
    p.size = glm::vec4(static_cast<float>(e.width), static_cast<float>(e.height), 0, 0);
    std::memcpy(push.data(), &p, sizeof(p));
  }

 private:
  std::string name_;
  vk::SlotRef color_;
  glm::vec3 sun_dir_{0, -1, 0};
  glm::vec3 sun_color_{3.0f};
  float ambient_ = 0.3f;
};

}  // namespace

void register_scene_vk(vk::PassLibrary& lib) {
  lib.add("scene.gbuffer", [](vk::CreateContext& cc) { return std::make_unique<GBuffer>(cc); });
  lib.add("scene.lighting", [](vk::CreateContext& cc) { return std::make_unique<Lighting>(cc); });
}

}  // namespace fg::passes
