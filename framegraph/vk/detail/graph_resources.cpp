#include "framegraph/vk/detail/graph_resources.hpp"

#include <numeric>
#include <tuple>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::vk::detail {

GraphResources::GraphResources(Context& ctx, const GraphDesc& g) : ctx_(ctx) {
  for (std::size_t i = 0; i < g.resources.size(); ++i) index_[g.resources[i].name] = i;
  img_usage_.assign(g.resources.size(), VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  buf_usage_.assign(g.resources.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  for (const auto& p : g.passes)
    for (const auto* list : {&p.reads, &p.writes})
      for (const auto& a : *list) {
        auto it = index_.find(a.resource);
        if (it == index_.end()) continue;
        img_usage_[it->second] |= image_usage(a.access);
        buf_usage_[it->second] |= buffer_usage(a.access);
      }
  // With a compute-only queue family, what passes on both queues touch is shared concurrently
  // (QueuePlan::shared, known here before compiling: requirements are queried with it).
  shared_.assign(g.resources.size(), 0);
  families_[0] = ctx.queue_family();
  families_[1] = ctx.compute_queue_family();
  if (ctx.has_compute_family() && ctx.timeline_semaphores())
    for (const auto& p : g.passes)
      for (const auto* list : {&p.reads, &p.writes})
        for (const auto& a : *list)
          if (auto it = index_.find(a.resource); it != index_.end())
            shared_[it->second] |= static_cast<unsigned char>(p.async_compute ? 2u : 1u);
  for (auto& s : shared_) s = s == 3;
  type_bits_.assign(g.resources.size(), ~0u);
  bool has_buffers = false, has_images = false;
  for (const auto& r : g.resources) (r.kind == ResourceKind::buffer ? has_buffers : has_images) = true;
  granularity_ = has_buffers && has_images ? ctx.properties().limits.bufferImageGranularity : VkDeviceSize{1};
}

VkImageCreateInfo GraphResources::image_info(const ResolvedResource& r, std::size_t logical) const {
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = to_vk(r.format);
  ci.extent = {std::max(r.extent.width, 1u), std::max(r.extent.height, 1u), 1};
  ci.mipLevels = std::max(r.mips, 1u);
  ci.arrayLayers = std::max(r.layers, 1u);
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = img_usage_[logical];
  share(ci, logical);
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  if (r.cube) ci.flags |= VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT;
  return ci;
}

VkBufferCreateInfo GraphResources::buffer_info(const ResolvedResource& r, std::size_t logical) const {
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = r.buffer_bytes;
  ci.usage = buf_usage_[logical];
  share(ci, logical);
  return ci;
}

MemoryRequirements GraphResources::requirements(const ResolvedResource& r) {
  VkDevice dev = ctx_.device();
  const std::size_t li = index_.at(r.name);
  VkMemoryRequirements req{};
  if (r.kind == ResourceKind::texture) {
    const auto ci = image_info(r, li);
    VkImage img = VK_NULL_HANDLE;
    check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage (requirements)");
    vkGetImageMemoryRequirements(dev, img, &req);
    vkDestroyImage(dev, img, nullptr);
  } else {
    const auto ci = buffer_info(r, li);
    VkBuffer buf = VK_NULL_HANDLE;
    check(vkCreateBuffer(dev, &ci, nullptr, &buf), "vkCreateBuffer (requirements)");
    vkGetBufferMemoryRequirements(dev, buf, &req);
    vkDestroyBuffer(dev, buf, nullptr);
  }
  type_bits_[li] = req.memoryTypeBits;
  return MemoryRequirements{req.size, std::max<VkDeviceSize>(req.alignment, granularity_)};
}

namespace {

// The phases a plan's resources go through: the least common multiple of 2 and every history
// resource's copy count (Heap::copies).
int phases_of(const MemoryPlan& mem) {
  int phases = 2;
  for (const auto& h : mem.heaps)
    if (h.copies > 0) phases = std::lcm(phases, static_cast<int>(h.copies));
  return phases;
}

}  // namespace

// One allocation per general or cached heap, the same on every phase; N per history resource of N
// copies, the slot of age a bound on phase p to allocation (p - a) mod N.
void GraphResources::allocate_heaps(const MemoryPlan& mem) {
  std::uint32_t all_bits = ~0u;
  for (const auto& p : plan_->lifetimes.phys)
    if (p.role != Role::imported) all_bits &= type_bits_[static_cast<std::size_t>(p.logical)];
  auto allocate = [&](VkDeviceSize bytes) {
    const VkMemoryRequirements req{std::max<VkDeviceSize>(bytes, 1), 1, all_bits};
    memories_.push_back(
        allocate_memory(ctx_, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "a graph heap (device-local, every resource)"));
    allocated_bytes_ += req.size;
    return memories_.back().get();
  };
  phases_ = phases_of(mem);
  const auto phases = static_cast<std::size_t>(phases_);
  heap_memory_.assign(mem.heaps.size(), std::vector<VkDeviceMemory>(phases, VK_NULL_HANDLE));
  std::map<int, std::vector<VkDeviceMemory>> rotating;  // per history resource: its N allocations
  for (const auto& h : mem.heaps) {
    if (h.copies > 0) {
      rotating[h.history_resource];  // made once its slots' largest size is known, below
      continue;
    }
    const VkDeviceMemory m = allocate(h.bytes);  // a cached heap's resource is one image, kept
    heap_memory_[static_cast<std::size_t>(h.index)].assign(phases, m);
  }
  for (auto& [logical, memories] : rotating) {
    VkDeviceSize bytes = 0;
    int copies = 0;
    for (const auto& h : mem.heaps) {
      if (h.copies == 0 || h.history_resource != logical) continue;
      bytes = std::max<VkDeviceSize>(bytes, h.bytes);
      copies = h.copies;
    }
    for (int k = 0; k < copies; ++k) memories.push_back(allocate(bytes));
    for (const auto& h : mem.heaps) {
      if (h.copies == 0 || h.history_resource != logical) continue;
      for (std::size_t p = 0; p < phases; ++p) {
        const int k = ((static_cast<int>(p) - h.age) % copies + copies) % copies;
        heap_memory_[static_cast<std::size_t>(h.index)][p] = memories[static_cast<std::size_t>(k)];
      }
    }
  }
}

namespace {

// What is wrong with `given` as the image of imported `r`; empty when nothing.
std::string import_problem(const ResolvedResource& r, const ImportedImage* given) {
  if (!given || !given->image || !given->view) return "was not given an image";
  if (!(given->extent == r.extent))
    return "is " + std::to_string(given->extent.width) + "x" + std::to_string(given->extent.height) +
           " but the graph resolves it to " + std::to_string(r.extent.width) + "x" + std::to_string(r.extent.height);
  return {};
}

}  // namespace

void GraphResources::check_imports(const CompiledGraph& plan, const std::map<std::string, ImportedImage>& imports,
                                   const std::string& source, Diagnostics& diags) const {
  const std::string size_hint = "give the resource an absolute extent or import an image of that size";
  for (const auto& p : plan.lifetimes.phys) {
    if (p.role != Role::imported) continue;
    const auto& r = plan.graph.resources[static_cast<std::size_t>(p.logical)];
    if (r.kind != ResourceKind::texture) {
      diags.error({source, 0, 0},
                  "imported buffer '" + r.name + "' is not supported by the Vulkan backend yet" +
                      (per_frame(r.name) ? ", per frame or not" : ""),
                  "import images only, or let the graph own the buffer");
      continue;
    }
    if (const auto ring = per_frame_.find(r.name); ring != per_frame_.end()) {
      if (ring->second.empty())
        diags.error({source, 0, 0}, "per-frame import '" + r.name + "' was given no images",
                    "list every image it can be (its ring) in GpuGraphOptions::per_frame_imports");
      for (std::size_t k = 0; k < ring->second.size(); ++k) {
        const ImportedImage& given = ring->second[k];
        const std::string problem = import_problem(r, &given);
        if (!problem.empty())
          diags.error({source, 0, 0}, "image " + std::to_string(k) + " of per-frame import '" + r.name + "' " + problem,
                      given.image && given.view ? size_hint : "give each image of the ring its VkImage and view");
        for (std::size_t j = 0; j < k; ++j)
          if (given.image && ring->second[j].image == given.image)
            diags.error({source, 0, 0},
                        "per-frame import '" + r.name + "' lists the same image twice (" + std::to_string(j) + " and " +
                            std::to_string(k) + ")",
                        "list each image of the ring once");
      }
      continue;
    }
    const auto it = imports.find(r.name);
    const std::string problem = import_problem(r, it == imports.end() ? nullptr : &it->second);
    if (problem == "was not given an image")
      diags.error({source, 0, 0}, "imported resource '" + r.name + "' was not given an image",
                  "pass it in GpuGraphOptions::imports, or its ring in per_frame_imports");
    else if (!problem.empty())
      diags.error({source, 0, 0}, "imported image '" + r.name + "' " + problem, size_hint);
  }
}

// The engine's image, owned by the engine: check_imports has vetted it.
int GraphResources::import_image(const ResolvedResource& r, const ImportedImage& given) {
  auto o = std::make_unique<OwnedImage>();
  o->bound.image = given.image;
  o->bound.view = given.view;
  o->bound.mip_views.push_back(given.view);
  o->bound.format = to_vk(r.format);
  o->bound.fg_format = r.format;
  o->bound.extent = r.extent;
  o->bound.mips = given.mips;
  o->bound.layers = given.layers;
  o->bound.array_view = given.array_view;
  if (given.array_view) o->bound.array_mip_views.push_back(given.array_view);
  images_.push_back(std::move(o));
  return static_cast<int>(images_.size()) - 1;
}

int GraphResources::create_image(const ResolvedResource& r, std::size_t logical, VkDeviceMemory m,
                                 VkDeviceSize offset) {
  VkDevice dev = ctx_.device();
  auto o = std::make_unique<OwnedImage>();
  const auto ci = image_info(r, logical);
  VkImage img = VK_NULL_HANDLE;
  check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage");
  o->image = Unique<VkImage>(img, [dev](VkImage x) { vkDestroyImage(dev, x, nullptr); });
  check(vkBindImageMemory(dev, img, m, offset), "vkBindImageMemory");
  auto make_view = [&](std::uint32_t base, std::uint32_t count, bool array = false, bool cube = false) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img;
    vi.viewType = cube                          ? VK_IMAGE_VIEW_TYPE_CUBE
                  : array || ci.arrayLayers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                                : VK_IMAGE_VIEW_TYPE_2D;
    vi.format = ci.format;
    // Views see the depth aspect only: sampling depth-stencil needs one aspect.
    vi.subresourceRange = {is_depth(r.format) ? VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT) : aspect_of(r.format),
                           base, count, 0, ci.arrayLayers};
    VkImageView v = VK_NULL_HANDLE;
    check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView");
    return Unique<VkImageView>(v, [dev](VkImageView x) { vkDestroyImageView(dev, x, nullptr); });
  };
  o->view = make_view(0, ci.mipLevels);
  for (std::uint32_t mip = 0; mip < ci.mipLevels; ++mip) o->mip_views.push_back(make_view(mip, 1));
  if (!is_depth(r.format)) {  // depth is sampled and attached, never layered in a shader
    o->array_view = make_view(0, ci.mipLevels, true);
    for (std::uint32_t mip = 0; mip < ci.mipLevels; ++mip) o->array_mip_views.push_back(make_view(mip, 1, true));
  }
  if (r.cube) o->cube_view = make_view(0, ci.mipLevels, false, true);
  o->bound.image = img;
  o->bound.view = o->view.get();
  o->bound.cube_view = o->cube_view.get();
  for (const auto& v : o->mip_views) o->bound.mip_views.push_back(v.get());
  o->bound.array_view = o->array_view.get();
  for (const auto& v : o->array_mip_views) o->bound.array_mip_views.push_back(v.get());
  o->bound.layers = ci.arrayLayers;
  o->bound.format = ci.format;
  o->bound.fg_format = r.format;
  o->bound.extent = r.extent;
  o->bound.mips = ci.mipLevels;
  images_.push_back(std::move(o));
  return static_cast<int>(images_.size()) - 1;
}

int GraphResources::create_buffer(const ResolvedResource& r, std::size_t logical, VkDeviceMemory m,
                                  VkDeviceSize offset) {
  VkDevice dev = ctx_.device();
  auto o = std::make_unique<OwnedBuffer>();
  const auto ci = buffer_info(r, logical);
  VkBuffer buf = VK_NULL_HANDLE;
  check(vkCreateBuffer(dev, &ci, nullptr, &buf), "vkCreateBuffer");
  o->buffer = Unique<VkBuffer>(buf, [dev](VkBuffer x) { vkDestroyBuffer(dev, x, nullptr); });
  check(vkBindBufferMemory(dev, buf, m, offset), "vkBindBufferMemory");
  o->bound = {buf, ci.size};
  buffers_.push_back(std::move(o));
  return static_cast<int>(buffers_.size()) - 1;
}

void GraphResources::create(const CompiledGraph& plan, const std::map<std::string, ImportedImage>& imports) {
  plan_ = &plan;
  const auto& phys = plan.lifetimes.phys;
  allocate_heaps(plan.memory);
  const auto phases = static_cast<std::size_t>(phases_);
  phys_image_.assign(phys.size(), std::vector<int>(phases, -1));
  phys_buffer_.assign(phys.size(), std::vector<int>(phases, -1));
  ring_.assign(phys.size(), {});
  ring_position_.assign(phys.size(), 0);
  // Two history copies bound to the same memory are the same object.
  std::map<std::tuple<VkDeviceMemory, VkDeviceSize, int>, int> shared;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    const auto& p = phys[i];
    const auto logical = static_cast<std::size_t>(p.logical);
    const auto& r = plan.graph.resources[logical];
    if (p.role == Role::imported) {
      // A per-frame import is bound to the first image of its ring until a frame selects another.
      if (const auto ring = per_frame_.find(r.name); ring != per_frame_.end())
        for (const auto& given : ring->second) ring_[i].push_back(import_image(r, given));
      else
        ring_[i].push_back(import_image(r, imports.at(r.name)));
      phys_image_[i].assign(phases, ring_[i].front());
      if (!per_frame(r.name)) ring_[i].clear();
      continue;
    }
    const auto& pl = plan.memory.placements[i];
    const bool history = p.role == Role::history_current || p.role == Role::history_prev;
    auto& table = r.kind == ResourceKind::texture ? phys_image_ : phys_buffer_;
    for (std::size_t phase = 0; phase < phases; ++phase) {
      VkDeviceMemory m = heap_memory_[static_cast<std::size_t>(pl.heap)][phase];
      const auto key = std::make_tuple(m, pl.offset, history ? p.logical : -1 - static_cast<int>(i));
      auto it = shared.find(key);
      const int idx = it != shared.end()                ? it->second
                      : r.kind == ResourceKind::texture ? create_image(r, logical, m, pl.offset)
                                                        : create_buffer(r, logical, m, pl.offset);
      table[i][phase] = idx;
      shared[key] = idx;
    }
  }
}

const BoundImage* GraphResources::image(int physical, int phase) const {
  if (physical < 0 || static_cast<std::size_t>(physical) >= phys_image_.size()) return nullptr;
  const int i = phys_image_[static_cast<std::size_t>(physical)][static_cast<std::size_t>(phase % phases_)];
  return i < 0 ? nullptr : &images_[static_cast<std::size_t>(i)]->bound;
}

const BoundBuffer* GraphResources::buffer(int physical, int phase) const {
  if (physical < 0 || static_cast<std::size_t>(physical) >= phys_buffer_.size()) return nullptr;
  const int i = phys_buffer_[static_cast<std::size_t>(physical)][static_cast<std::size_t>(phase % phases_)];
  return i < 0 ? nullptr : &buffers_[static_cast<std::size_t>(i)]->bound;
}

std::uint32_t GraphResources::ring_size(const SlotRef& s) const {
  if (!s.bound() || static_cast<std::size_t>(s.physical) >= ring_.size()) return 1;
  return std::max<std::uint32_t>(1, static_cast<std::uint32_t>(ring_[static_cast<std::size_t>(s.physical)].size()));
}

std::uint32_t GraphResources::ring_position(const SlotRef& s) const {
  if (!s.bound() || static_cast<std::size_t>(s.physical) >= ring_position_.size()) return 0;
  return ring_position_[static_cast<std::size_t>(s.physical)];
}

const BoundImage* GraphResources::ring_image(const SlotRef& s, std::uint32_t k) const {
  if (!s.bound() || static_cast<std::size_t>(s.physical) >= ring_.size()) return nullptr;
  const auto& ring = ring_[static_cast<std::size_t>(s.physical)];
  if (ring.empty()) return k == 0 ? image(s.physical, 0) : nullptr;
  return k < ring.size() ? &images_[static_cast<std::size_t>(ring[k])]->bound : nullptr;
}

int GraphResources::find_in_ring(int physical, VkImage image) const {
  if (physical < 0 || static_cast<std::size_t>(physical) >= ring_.size()) return -1;
  const auto& ring = ring_[static_cast<std::size_t>(physical)];
  for (std::size_t k = 0; k < ring.size(); ++k)
    if (images_[static_cast<std::size_t>(ring[k])]->bound.image == image) return static_cast<int>(k);
  return -1;
}

void GraphResources::select(int physical, std::uint32_t k) {
  const auto i = static_cast<std::size_t>(physical);
  const int idx = ring_.at(i).at(k);
  phys_image_[i].assign(phys_image_[i].size(), idx);
  ring_position_[i] = k;
}

Extent2D GraphResources::extent(const SlotRef& s, const FrameInfo& frame) const {
  if (!s.bound() || !plan_) return {};
  const auto& ph = plan_->lifetimes.phys[static_cast<std::size_t>(s.physical)];
  const auto& r = plan_->graph.resources[static_cast<std::size_t>(ph.logical)];
  if (r.kind != ResourceKind::texture) return {};
  // A `@prev` copy was written last frame, at last frame's scale.
  const float scale = ph.role == Role::history_prev ? frame.prev_render_scale : frame.render_scale;
  return render_extent_at(plan_->graph, r, scale);
}

bool GraphResources::history_valid(const SlotRef& s, const FrameInfo& frame) const {
  if (!s.bound() || !plan_) return false;
  const auto& ph = plan_->lifetimes.phys[static_cast<std::size_t>(s.physical)];
  if (ph.role != Role::history_prev) return true;
  const auto& r = plan_->graph.resources[static_cast<std::size_t>(ph.logical)];
  // Rendered at another render scale, a render-size copy is another pixel grid: not a frame the
  // readers can use (even with first_frame: clear, whose zeros the clear gave only once).
  if (r.resolution == Resolution::render && ph.age > frame.frames_at_scale && !frame.first) return false;
  if (r.first_frame == FirstFrame::clear) return true;
  // A carried `@prev` copy held a frame on the first frame already; the copies older than it
  // hold it as it ages.
  const int carried_prev = plan_->lifetimes.prev_of[static_cast<std::size_t>(ph.logical)];
  const std::uint32_t held = (frame.first ? 0u : frame.history_frames) + (carried_.count(carried_prev) ? 1u : 0u);
  return ph.age <= held;
}

}  // namespace fg::vk::detail
