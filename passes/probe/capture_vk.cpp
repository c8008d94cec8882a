// probe.capture on Vulkan: draws the run's scene six times, once per face of the output cube,
// from the probe's position, shading each fragment as scene.lighting shades a pixel.
#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cstring>
#include <map>
#include <memory>
#include <span>

#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/probe/probe_params.hpp"
#include "passes/probe/probe_pipeline.hpp"
#include "passes/scene_textures.hpp"
#include "passes/vk_builtin.hpp"
#include "probe_shaders.hpp"
#include "shaders/probe/probe_interface.h"

namespace fg::passes {
namespace {

using namespace probe_params;

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr float kSkyDistance = 60000.0f;  // metres; within rgba16f's range

class Capture : public vk::PassImpl {
 public:
  explicit Capture(vk::CreateContext& cc) : ctx_(cc.ctx) {
    rt_ = cc.runtime;
    if (!rt_) throw vk::Error("pass '" + cc.pass.name + "' (probe.capture) needs a scene; run it through fg run");
    cube_ = cc.output("cube");
    const vk::BoundImage& img = cc.image(cube_);
    if (img.layers != 6 || img.extent.width != img.extent.height || !img.cube_view)
      throw vk::Error("pass '" + cc.pass.name + "' (probe.capture) writes a cube map: declare its output '" +
                      cc.pass.name + "' resource with `cube: true` and a square `extent`");
    size_ = img.extent.width;
    moving_ = cc.params[kMovingObjects];
    near_ = cc.params[kNear];
    const auto& sc = rt_->scene;
    probe_ = scene::default_probe(sc);
    fill_light(cc);
    upload_geometry(sc);
    make_depth();
    for (int parity = 0; parity < 2; ++parity) face_views(cc.res.image(cube_, parity)->image, img.format);
    textures_ = std::make_unique<SceneTextures>(ctx_, sc);
    build_program(img.format);
    make_sets(sc);
  }

  void record(vk::RecordContext& rc) override {
    const vk::BoundImage* img = rc.res.image(cube_, rc.frame.phase);
    const auto& sc = rt_->scene;
    std::vector<gpu::CaptureObject> objects(std::max<std::size_t>(sc.objects.size(), 1));
    for (std::size_t i = 0; i < sc.objects.size(); ++i) {
      const auto& obj = sc.objects[i];
      const int mi = material_of(obj.mesh);
      const scene::Material mat = mi >= 0 ? sc.materials[static_cast<std::size_t>(mi)] : scene::Material{};
      objects[i] = {obj.model_at(rc.frame.seconds), mat.base_color, glm::vec4(mat.roughness, mat.metalness, 0, 0)};
    }
    objects_[rc.frame.parity].write(objects.data(), objects.size() * sizeof(gpu::CaptureObject));
    for (int face = 0; face < 6; ++face) draw_face(rc, views_.at(img->image)[static_cast<std::size_t>(face)], face);
  }

 private:
  struct Draw {
    std::uint32_t first;
    std::int32_t vertex_offset;
    std::uint32_t count;
    int material;
  };

  void fill_light(vk::CreateContext& cc) {
    auto vec3 = [&](Param<Vec<3>> key) {
      const auto v = cc.params[key];
      return glm::vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
    };
    gpu::CaptureLight l{};
    l.light_dir = glm::vec4(glm::normalize(-glm::normalize(vec3(kSunDirection))), 0);
    l.light_color = glm::vec4(vec3(kSunColor) * cc.params[kSunIntensity], 0);
    l.ambient = glm::vec4(glm::vec3(cc.params[kAmbient]), 0);
    light_ = vk::HostBuffer(ctx_, sizeof(l), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    light_.write(&l, sizeof(l));
    sky_ = glm::vec3(l.ambient) * glm::vec3(0.6f, 0.75f, 1.0f);  // sky_radiance, shaders/common/lit_shading.glsl
  }

  void upload_geometry(const scene::Scene& sc) {
    std::vector<scene::Vertex> vertices;
    std::vector<std::uint32_t> indices;
    for (const auto& m : sc.meshes) {
      draws_.push_back({static_cast<std::uint32_t>(indices.size()), static_cast<std::int32_t>(vertices.size()),
                        static_cast<std::uint32_t>(m.indices.size()), m.material});
      vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
      indices.insert(indices.end(), m.indices.begin(), m.indices.end());
    }
    vbo_ = vk::HostBuffer(ctx_, std::max<std::size_t>(vertices.size(), 1) * sizeof(scene::Vertex),
                          VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!vertices.empty()) vbo_.write(vertices.data(), vertices.size() * sizeof(scene::Vertex));
    ibo_ = vk::HostBuffer(ctx_, std::max<std::size_t>(indices.size(), 1) * sizeof(std::uint32_t),
                          VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!indices.empty()) ibo_.write(indices.data(), indices.size() * sizeof(std::uint32_t));
    const std::size_t objects = std::max<std::size_t>(sc.objects.size(), 1);
    for (auto& o : objects_)
      o = vk::HostBuffer(ctx_, objects * sizeof(gpu::CaptureObject), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  }

  // The depth buffer the faces share, the pass's own: it lives only while one face is drawn.
  void make_depth() {
    VkDevice dev = ctx_.device();
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = kDepthFormat;
    ci.extent = {size_, size_, 1};
    ci.mipLevels = ci.arrayLayers = 1;
    ci.samples = VK_SAMPLE_COUNT_1_BIT;
    ci.tiling = VK_IMAGE_TILING_OPTIMAL;
    ci.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    VkImage image = VK_NULL_HANDLE;
    vk::check(vkCreateImage(dev, &ci, nullptr, &image), "vkCreateImage (probe depth)");
    depth_ = vk::Unique<VkImage>(image, [dev](VkImage x) { vkDestroyImage(dev, x, nullptr); });
    VkMemoryRequirements req{};
    vkGetImageMemoryRequirements(dev, image, &req);
    depth_memory_ = vk::allocate_memory(ctx_, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "the probe capture's depth");
    vk::check(vkBindImageMemory(dev, image, depth_memory_.get(), 0), "vkBindImageMemory (probe depth)");
    depth_view_ = make_view(image, kDepthFormat, VK_IMAGE_ASPECT_DEPTH_BIT, 0);
  }

  vk::Unique<VkImageView> make_view(VkImage image, VkFormat format, VkImageAspectFlags aspect, std::uint32_t layer) {
    VkDevice dev = ctx_.device();
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {aspect, 0, 1, layer, 1};
    VkImageView v = VK_NULL_HANDLE;
    vk::check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView (probe face)");
    return vk::Unique<VkImageView>(v, [dev](VkImageView x) { vkDestroyImageView(dev, x, nullptr); });
  }

  // One colour view per face of mip 0, for each physical copy of the output.
  void face_views(VkImage image, VkFormat format) {
    if (views_.count(image)) return;
    auto& faces = views_[image];
    for (std::uint32_t f = 0; f < 6; ++f) {
      owned_views_.push_back(make_view(image, format, VK_IMAGE_ASPECT_COLOR_BIT, f));
      faces[f] = owned_views_.back().get();
    }
  }

  int material_of(int mesh) const {
    const auto& sc = rt_->scene;
    if (mesh < 0 || mesh >= static_cast<int>(draws_.size())) return -1;
    const int m = draws_[static_cast<std::size_t>(mesh)].material;
    return m >= 0 && m < static_cast<int>(sc.materials.size()) ? m : -1;
  }

  void build_program(VkFormat color_format) {
    ProbeShape shape;
    const auto vs = shaders::probe::capture_vert();
    const auto fs = shaders::probe::capture_frag();
    shape.vs.assign(vs.begin(), vs.end());
    shape.fs.assign(fs.begin(), fs.end());
    shape.color_format = color_format;
    shape.depth_format = kDepthFormat;
    shape.push_bytes = sizeof(gpu::CapturePush);
    program_ = make_probe_program(ctx_, shape);
  }

  void make_sets(const scene::Scene& sc) {
    VkDevice dev = ctx_.device();
    const std::size_t materials = std::max<std::size_t>(sc.materials.size(), 1);
    const VkDescriptorPoolSize sizes[3] = {
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 2},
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
      const VkDescriptorBufferInfo bi[2] = {{light_.get(), 0, VK_WHOLE_SIZE},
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

  VkDescriptorSet allocate(VkDescriptorSetLayout layout) {
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool_.get();
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    vk::check(vkAllocateDescriptorSets(ctx_.device(), &ai, &set), "vkAllocateDescriptorSets");
    return set;
  }

  void draw_face(vk::RecordContext& rc, VkImageView color, int face) {
    // The depth buffer's last face is done with before this one clears it.
    vk::image_barrier(rc.cmd, depth_.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = color;
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    ca.clearValue.color = {{sky_.r, sky_.g, sky_.b, kSkyDistance}};  // where nothing is drawn: the sky, far away
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = depth_view_.get();
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    da.clearValue.depthStencil = {0.0f, 0};  // reverse-Z: far
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {size_, size_}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    ri.pDepthAttachment = &da;
    vkCmdBeginRendering(rc.cmd, &ri);
    const VkViewport vp{0, 0, static_cast<float>(size_), static_cast<float>(size_), 0, 1};
    const VkRect2D scissor{{0, 0}, {size_, size_}};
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
    gpu::CapturePush push{};
    push.face_clip = cube_face_clip(face, probe_.position, near_);
    push.eye = glm::vec4(probe_.position, 1.0f);
    const auto& sc = rt_->scene;
    for (std::uint32_t oi = 0; oi < sc.objects.size(); ++oi) {
      const auto& obj = sc.objects[oi];
      if (obj.mesh < 0 || obj.mesh >= static_cast<int>(draws_.size())) continue;
      if (!moving_ && obj.motion.moves()) continue;  // moving objects are SSR's to reflect
      const auto& d = draws_[static_cast<std::size_t>(obj.mesh)];
      if (d.count == 0) continue;
      const int mi = std::max(material_of(obj.mesh), 0);
      vkCmdBindDescriptorSets(rc.cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, program_->layout.get(), 1, 1,
                              &material_sets_[static_cast<std::size_t>(mi)], 0, nullptr);
      push.index.x = static_cast<int>(oi);
      vkCmdPushConstants(rc.cmd, program_->layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(push), &push);
      vkCmdDrawIndexed(rc.cmd, d.count, 1, d.first, d.vertex_offset, 0);
    }
    vkCmdEndRendering(rc.cmd);
  }

  vk::Context& ctx_;
  scene::Runtime* rt_ = nullptr;
  vk::SlotRef cube_;
  std::uint32_t size_ = 0;
  bool moving_ = false;
  float near_ = 0.05f;
  scene::Probe probe_;
  glm::vec3 sky_{0.0f};
  std::vector<Draw> draws_;
  vk::HostBuffer vbo_, ibo_, light_;
  vk::HostBuffer objects_[2];
  vk::Unique<VkImage> depth_;
  vk::Unique<VkDeviceMemory> depth_memory_;
  vk::Unique<VkImageView> depth_view_;
  std::vector<vk::Unique<VkImageView>> owned_views_;
  std::map<VkImage, std::array<VkImageView, 6>> views_;
  std::unique_ptr<SceneTextures> textures_;
  std::shared_ptr<const vk::ProgramObjects> program_;
  vk::Unique<VkDescriptorPool> pool_;
  VkDescriptorSet frame_sets_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  std::vector<VkDescriptorSet> material_sets_;
};

}  // namespace

void register_probe_capture_vk(vk::PassLibrary& lib) {
  lib.add("probe.capture", [](vk::CreateContext& cc) { return std::make_unique<Capture>(cc); });
}

}  // namespace fg::passes
