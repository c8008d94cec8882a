#include "framegraph/vk/gpu_graph.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <cstring>
#include <map>
#include <set>

#include "framegraph/vk/bypass.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::vk {
namespace {

VkImageUsageFlags image_usage(Access a) {
  switch (a) {
    case Access::sampled:
      return VK_IMAGE_USAGE_SAMPLED_BIT;
    case Access::storage_read:
    case Access::storage_write:
      return VK_IMAGE_USAGE_STORAGE_BIT;
    case Access::color:
      return VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    case Access::depth_read:
    case Access::depth_write:
      return VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    case Access::transfer_src:
      return VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    case Access::transfer_dst:
      return VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    case Access::present:
      return 0;
  }
  return 0;
}

VkBufferUsageFlags buffer_usage(Access a) {
  switch (a) {
    case Access::storage_read:
    case Access::storage_write:
      return VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    case Access::transfer_src:
      return VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    case Access::transfer_dst:
      return VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    default:
      return 0;
  }
}

}  // namespace

double param_number(const std::map<std::string, ParamValue>& p, const std::string& name, double fallback) {
  auto it = p.find(name);
  if (it == p.end()) return fallback;
  if (const auto* d = std::get_if<double>(&it->second.value)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&it->second.value)) return static_cast<double>(*i);
  return fallback;
}

std::string param_string(const std::map<std::string, ParamValue>& p, const std::string& name,
                         const std::string& fallback) {
  auto it = p.find(name);
  if (it == p.end()) return fallback;
  if (const auto* s = std::get_if<std::string>(&it->second.value)) return *s;
  return fallback;
}

bool param_bool(const std::map<std::string, ParamValue>& p, const std::string& name, bool fallback) {
  auto it = p.find(name);
  if (it == p.end()) return fallback;
  if (const auto* b = std::get_if<bool>(&it->second.value)) return *b;
  return fallback;
}

struct GpuGraph::Impl : PassResources {
  Context& ctx;
  const CompiledGraph* plan = nullptr;
  std::vector<VkImageUsageFlags> img_usage;   // per logical
  std::vector<VkBufferUsageFlags> buf_usage;  // per logical
  std::vector<std::uint32_t> type_bits;       // per logical, from the requirements query

  std::vector<Unique<VkDeviceMemory>> memories;
  std::vector<std::array<VkDeviceMemory, 2>> heap_memory;  // per heap, per parity

  struct OwnedImage {
    Unique<VkImage> image;
    Unique<VkImageView> view;
    std::vector<Unique<VkImageView>> mip_views;
    BoundImage bound;
  };
  struct OwnedBuffer {
    Unique<VkBuffer> buffer;
    BoundBuffer bound;
  };
  std::vector<std::unique_ptr<OwnedImage>> images;
  std::vector<std::unique_ptr<OwnedBuffer>> buffers;
  std::vector<std::array<int, 2>> phys_image;   // per physical, per parity: index into images or -1
  std::vector<std::array<int, 2>> phys_buffer;  // per physical, per parity: index into buffers or -1

  // Per pass declaration index and side: slot or resource name -> physical index.
  using Slots = std::array<std::map<std::string, int>, 2>;
  std::vector<Slots> pass_slots;
  const Slots* current_slots = nullptr;
  std::vector<std::unique_ptr<PassImpl>> impls;  // per schedule position

  Unique<VkQueryPool> queries[2];  // per frame parity: a frame in flight keeps its own results
  std::uint64_t last_recorded = 0;
  bool timing = false;
  bool serialize = false;
  PFN_vkCmdBeginDebugUtilsLabelEXT begin_label = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT end_label = nullptr;

  explicit Impl(Context& c) : ctx(c) {}

  int phys_for(const std::string& key, Side side) const {
    if (!current_slots) return -1;
    const auto& m = (*current_slots)[side == Side::input ? 0 : 1];
    auto it = m.find(key);
    return it == m.end() ? -1 : it->second;
  }
  const BoundImage* image(const std::string& key, int parity, Side side) const override {
    const int p = phys_for(key, side);
    if (p < 0) return nullptr;
    const int i = phys_image[static_cast<std::size_t>(p)][static_cast<std::size_t>(parity & 1)];
    return i < 0 ? nullptr : &images[static_cast<std::size_t>(i)]->bound;
  }
  const BoundBuffer* buffer(const std::string& key, int parity, Side side) const override {
    const int p = phys_for(key, side);
    if (p < 0) return nullptr;
    const int i = phys_buffer[static_cast<std::size_t>(p)][static_cast<std::size_t>(parity & 1)];
    return i < 0 ? nullptr : &buffers[static_cast<std::size_t>(i)]->bound;
  }
  bool history_valid(const std::string& key, const FrameInfo& frame) const override {
    const int p = phys_for(key, Side::input);
    if (p < 0) return false;
    const auto& ph = plan->lifetimes.phys[static_cast<std::size_t>(p)];
    if (ph.role != Role::history_prev) return true;
    const auto& r = plan->graph.resources[static_cast<std::size_t>(ph.logical)];
    return frame.index > 0 || r.first_frame == FirstFrame::clear;
  }

  VkImageCreateInfo image_info(const ResolvedResource& r, std::size_t logical) const {
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.imageType = VK_IMAGE_TYPE_2D;
    ci.format = to_vk(r.format);
    ci.extent = {std::max(r.extent.width, 1u), std::max(r.extent.height, 1u), 1};
    ci.mipLevels = std::max(r.mips, 1u);
    ci.arrayLayers = std::max(r.layers, 1u);
    ci.samples = VK_SAMPLE_COUNT_1_BIT;
    ci.tiling = VK_IMAGE_TILING_OPTIMAL;
    ci.usage = img_usage[logical];
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    return ci;
  }
  VkBufferCreateInfo buffer_info(const ResolvedResource& r, std::size_t logical) const {
    VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    ci.size = r.buffer_bytes;
    ci.usage = buf_usage[logical];
    ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    return ci;
  }
};

GpuGraph::GpuGraph(Context& ctx, const GraphDesc& g, const PassLibrary& lib, const GpuGraphOptions& opts,
                   Diagnostics& diags)
    : impl_(std::make_unique<Impl>(ctx)), ctx_(ctx) {
  auto& im = *impl_;
  VkDevice dev = ctx.device();

  // Usage flags from every declared access, plus transfers for readback and history clears.
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < g.resources.size(); ++i) index[g.resources[i].name] = i;
  im.img_usage.assign(g.resources.size(), VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  im.buf_usage.assign(g.resources.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  for (const auto& p : g.passes) {
    for (const auto* list : {&p.reads, &p.writes})
      for (const auto& a : *list) {
        auto it = index.find(a.resource);
        if (it == index.end()) continue;
        im.img_usage[it->second] |= image_usage(a.access);
        im.buf_usage[it->second] |= buffer_usage(a.access);
      }
  }
  im.type_bits.assign(g.resources.size(), ~0u);
  bool has_buffers = false, has_images = false;
  for (const auto& r : g.resources) (r.kind == ResourceKind::buffer ? has_buffers : has_images) = true;
  const VkDeviceSize granularity =
      has_buffers && has_images ? ctx.properties().limits.bufferImageGranularity : VkDeviceSize{1};

  CompileOptions copts = opts.compile;
  // Heaps split where the device's largest allocation ends (2 GiB on lavapipe).
  copts.max_heap_bytes = std::min<std::uint64_t>(copts.max_heap_bytes, ctx.max_allocation_bytes());
  copts.requirements = [&](const ResolvedResource& r) {
    const std::size_t li = index.at(r.name);
    VkMemoryRequirements req{};
    if (r.kind == ResourceKind::texture) {
      const auto ci = im.image_info(r, li);
      VkImage img = VK_NULL_HANDLE;
      check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage (requirements)");
      vkGetImageMemoryRequirements(dev, img, &req);
      vkDestroyImage(dev, img, nullptr);
    } else {
      const auto ci = im.buffer_info(r, li);
      VkBuffer buf = VK_NULL_HANDLE;
      check(vkCreateBuffer(dev, &ci, nullptr, &buf), "vkCreateBuffer (requirements)");
      vkGetBufferMemoryRequirements(dev, buf, &req);
      vkDestroyBuffer(dev, buf, nullptr);
    }
    im.type_bits[li] = req.memoryTypeBits;
    return MemoryRequirements{req.size, std::max<VkDeviceSize>(req.alignment, granularity)};
  };
  plan_ = compile(g, copts, diags);
  if (diags.has_errors()) return;
  im.plan = &plan_;
  const auto& phys = plan_.lifetimes.phys;
  const auto& mem = plan_.memory;

  // Passes first, so a graph we cannot run fails before any allocation.
  for (int p : plan_.order) {
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    if (rp.type.empty()) {
      diags.error({g.source, 0, 0}, "pass '" + rp.name + "' is abstract (no type), so it cannot run",
                  "abstract passes model a schedule for `fg plan`; give it a type to run it");
    } else if (!lib.find(rp.type)) {
      if (opts.require_implementations)
        diags.error({g.source, 0, 0}, "pass type '" + rp.type + "' of pass '" + rp.name + "' has no implementation",
                    "it can be planned but not run yet");
      else
        bypassed_.push_back(rp.name);
    }
  }
  if (diags.has_errors()) return;

  // Device memory: one allocation per general heap; two per history pair, which swap roles.
  std::uint32_t all_bits = ~0u;
  for (const auto& p : phys)
    if (p.role != Role::imported) all_bits &= im.type_bits[static_cast<std::size_t>(p.logical)];
  auto allocate = [&](VkDeviceSize bytes) {
    const VkMemoryRequirements req{std::max<VkDeviceSize>(bytes, 1), 1, all_bits};
    im.memories.push_back(
        allocate_memory(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "a graph heap (device-local, every resource)"));
    allocated_bytes_ += req.size;
    return im.memories.back().get();
  };
  im.heap_memory.assign(mem.heaps.size(), {VK_NULL_HANDLE, VK_NULL_HANDLE});
  for (const auto& h : mem.heaps) {
    auto& slot = im.heap_memory[static_cast<std::size_t>(h.index)];
    if (h.role == HeapRole::general) {
      slot[0] = slot[1] = allocate(h.bytes);
    } else if (h.role == HeapRole::history_prev_slot) {
      const auto& partner = mem.heaps[static_cast<std::size_t>(h.partner)];
      const VkDeviceSize bytes = std::max(h.bytes, partner.bytes);
      VkDeviceMemory a = allocate(bytes), b = allocate(bytes);
      // Parity p: the prev slot is pair[p], the current slot pair[1 - p].
      slot = {a, b};
      im.heap_memory[static_cast<std::size_t>(h.partner)] = {b, a};
    }
  }

  // Images and buffers, bound where the plan put them. Two history copies bound to the same
  // memory are the same image: this frame's current copy is next frame's previous one.
  im.phys_image.assign(phys.size(), {-1, -1});
  im.phys_buffer.assign(phys.size(), {-1, -1});
  std::map<std::tuple<VkDeviceMemory, VkDeviceSize, int>, int> shared;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    const auto& p = phys[i];
    const auto& r = plan_.graph.resources[static_cast<std::size_t>(p.logical)];
    if (p.role == Role::imported) {
      auto it = opts.imports.find(r.name);
      if (r.kind != ResourceKind::texture) {
        diags.error({g.source, 0, 0}, "imported buffer '" + r.name + "' is not supported by the Vulkan backend yet",
                    "import images only, or let the graph own the buffer");
        continue;
      }
      if (it == opts.imports.end() || !it->second.image || !it->second.view) {
        diags.error({g.source, 0, 0}, "imported resource '" + r.name + "' was not given an image",
                    "pass it in GpuGraphOptions::imports");
        continue;
      }
      if (!(it->second.extent == r.extent)) {
        diags.error({g.source, 0, 0},
                    "imported image '" + r.name + "' is " + std::to_string(it->second.extent.width) + "x" +
                        std::to_string(it->second.extent.height) + " but the graph resolves it to " +
                        std::to_string(r.extent.width) + "x" + std::to_string(r.extent.height),
                    "give the resource an absolute extent or import an image of that size");
        continue;
      }
      auto o = std::make_unique<Impl::OwnedImage>();  // owns nothing: the engine's handles
      o->bound.image = it->second.image;
      o->bound.view = it->second.view;
      o->bound.mip_views.push_back(it->second.view);
      o->bound.format = to_vk(r.format);
      o->bound.fg_format = r.format;
      o->bound.extent = r.extent;
      o->bound.mips = it->second.mips;
      im.images.push_back(std::move(o));
      im.phys_image[i] = {static_cast<int>(im.images.size()) - 1, static_cast<int>(im.images.size()) - 1};
      continue;
    }
    const auto& pl = mem.placements[i];
    for (int parity = 0; parity < 2; ++parity) {
      VkDeviceMemory m = im.heap_memory[static_cast<std::size_t>(pl.heap)][static_cast<std::size_t>(parity)];
      const bool history = p.role == Role::history_current || p.role == Role::history_prev;
      const auto key = std::make_tuple(m, pl.offset, history ? p.logical : -1 - static_cast<int>(i));
      if (auto it = shared.find(key); it != shared.end()) {
        (r.kind == ResourceKind::texture ? im.phys_image : im.phys_buffer)[i][static_cast<std::size_t>(parity)] =
            it->second;
        continue;
      }
      if (r.kind == ResourceKind::texture) {
        auto o = std::make_unique<Impl::OwnedImage>();
        const auto ci = im.image_info(r, static_cast<std::size_t>(p.logical));
        VkImage img = VK_NULL_HANDLE;
        check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage");
        o->image = Unique<VkImage>(img, [dev](VkImage x) { vkDestroyImage(dev, x, nullptr); });
        check(vkBindImageMemory(dev, img, m, pl.offset), "vkBindImageMemory");
        auto make_view = [&](std::uint32_t base, std::uint32_t count) {
          VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
          vi.image = img;
          vi.viewType = ci.arrayLayers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
          vi.format = ci.format;
          // Views see the depth aspect only: sampling depth-stencil needs one aspect.
          vi.subresourceRange = {
              is_depth(r.format) ? VkImageAspectFlags(VK_IMAGE_ASPECT_DEPTH_BIT) : aspect_of(r.format), base, count, 0,
              ci.arrayLayers};
          VkImageView v = VK_NULL_HANDLE;
          check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView");
          return Unique<VkImageView>(v, [dev](VkImageView x) { vkDestroyImageView(dev, x, nullptr); });
        };
        o->view = make_view(0, ci.mipLevels);
        for (std::uint32_t mip = 0; mip < ci.mipLevels; ++mip) o->mip_views.push_back(make_view(mip, 1));
        o->bound.image = img;
        o->bound.view = o->view.get();
        for (const auto& v : o->mip_views) o->bound.mip_views.push_back(v.get());
        o->bound.format = ci.format;
        o->bound.fg_format = r.format;
        o->bound.extent = r.extent;
        o->bound.mips = ci.mipLevels;
        im.images.push_back(std::move(o));
        const int idx = static_cast<int>(im.images.size()) - 1;
        im.phys_image[i][static_cast<std::size_t>(parity)] = idx;
        shared[key] = idx;
      } else {
        auto o = std::make_unique<Impl::OwnedBuffer>();
        const auto ci = im.buffer_info(r, static_cast<std::size_t>(p.logical));
        VkBuffer buf = VK_NULL_HANDLE;
        check(vkCreateBuffer(dev, &ci, nullptr, &buf), "vkCreateBuffer");
        o->buffer = Unique<VkBuffer>(buf, [dev](VkBuffer x) { vkDestroyBuffer(dev, x, nullptr); });
        check(vkBindBufferMemory(dev, buf, m, pl.offset), "vkBindBufferMemory");
        o->bound = {buf, ci.size};
        im.buffers.push_back(std::move(o));
        const int idx = static_cast<int>(im.buffers.size()) - 1;
        im.phys_buffer[i][static_cast<std::size_t>(parity)] = idx;
        shared[key] = idx;
      }
    }
  }

  if (diags.has_errors()) return;

  // Pass instances, each seeing its own slots.
  im.pass_slots.assign(plan_.graph.passes.size(), {});
  for (int p : plan_.order) {
    auto& slots = im.pass_slots[static_cast<std::size_t>(p)];
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    for (int side = 0; side < 2; ++side)
      for (const auto& a : side == 0 ? rp.reads : rp.writes) {
        const int pi = plan_.lifetimes.physical_of(a);
        const auto& name = plan_.graph.resources[static_cast<std::size_t>(a.resource)].name;
        if (!a.slot.empty()) slots[static_cast<std::size_t>(side)][a.slot] = pi;
        slots[static_cast<std::size_t>(side)][a.prev ? name + "@prev" : name] = pi;
      }
  }
  for (int p : plan_.order) {
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    im.current_slots = &im.pass_slots[static_cast<std::size_t>(p)];
    CreateContext cc{ctx, rp, g.passes[static_cast<std::size_t>(p)].params, im, opts.user};
    const PassFactory* f = lib.find(rp.type);
    im.impls.push_back(f ? (*f)(cc) : make_bypass(cc));
  }
  im.current_slots = nullptr;
  if (!bypassed_.empty()) {
    std::string names;
    for (const auto& n : bypassed_) names += (names.empty() ? "" : ", ") + n;
    spdlog::warn("not implemented yet, bypassed (inputs forwarded to outputs): {}", names);
  }

  im.timing = ctx.timestamp_period_ns() > 0 && !plan_.order.empty();
  im.serialize = opts.serialize_for_timing;
  if (im.timing) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = static_cast<std::uint32_t>(2 * plan_.order.size());
    for (auto& q : im.queries) {
      VkQueryPool pool = VK_NULL_HANDLE;
      check(vkCreateQueryPool(dev, &qi, nullptr, &pool), "vkCreateQueryPool");
      q = Unique<VkQueryPool>(pool, [dev](VkQueryPool x) { vkDestroyQueryPool(dev, x, nullptr); });
    }
  }
  im.begin_label = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
      vkGetInstanceProcAddr(ctx.instance(), "vkCmdBeginDebugUtilsLabelEXT"));
  im.end_label = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
      vkGetInstanceProcAddr(ctx.instance(), "vkCmdEndDebugUtilsLabelEXT"));
  ok_ = true;
}

GpuGraph::~GpuGraph() {
  if (ctx_.device()) vkDeviceWaitIdle(ctx_.device());
  impl_->impls.clear();  // pass objects before the images they reference
}

namespace {

struct BarrierBatch {
  std::vector<VkImageMemoryBarrier2> images;
  std::vector<VkBufferMemoryBarrier2> buffers;
  void flush(VkCommandBuffer cmd) {
    if (images.empty() && buffers.empty()) return;
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.imageMemoryBarrierCount = static_cast<std::uint32_t>(images.size());
    di.pImageMemoryBarriers = images.data();
    di.bufferMemoryBarrierCount = static_cast<std::uint32_t>(buffers.size());
    di.pBufferMemoryBarriers = buffers.data();
    vkCmdPipelineBarrier2(cmd, &di);
    images.clear();
    buffers.clear();
  }
};

}  // namespace

void GpuGraph::record(VkCommandBuffer cmd, std::uint64_t frame_index) {
  if (!ok_) throw Error("GpuGraph::record on a graph that failed to build");
  auto& im = *impl_;
  const int parity = static_cast<int>(frame_index & 1);
  const FrameInfo frame{frame_index, parity, static_cast<double>(frame_index) / 60.0};
  const auto& phys = plan_.lifetimes.phys;
  BarrierBatch batch;
  auto add = [&](const Barrier& b) {
    const auto i = static_cast<std::size_t>(b.resource);
    const auto& r = plan_.graph.resources[static_cast<std::size_t>(phys[i].logical)];
    if (r.kind == ResourceKind::texture) {
      const int idx = im.phys_image[i][static_cast<std::size_t>(parity)];
      if (idx < 0) return;
      const auto& img = im.images[static_cast<std::size_t>(idx)]->bound;
      VkImageMemoryBarrier2 ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
      ib.srcStageMask = to_vk_stages(b.src_stages);
      ib.srcAccessMask = to_vk_access(b.src_access);
      ib.dstStageMask = to_vk_stages(b.dst_stages);
      ib.dstAccessMask = to_vk_access(b.dst_access);
      ib.oldLayout = to_vk(b.old_layout);
      ib.newLayout = to_vk(b.new_layout);
      ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      ib.image = img.image;
      ib.subresourceRange = {aspect_of(r.format), 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
      batch.images.push_back(ib);
    } else {
      const int idx = im.phys_buffer[i][static_cast<std::size_t>(parity)];
      if (idx < 0) return;
      VkBufferMemoryBarrier2 bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
      bb.srcStageMask = to_vk_stages(b.src_stages);
      bb.srcAccessMask = to_vk_access(b.src_access);
      bb.dstStageMask = to_vk_stages(b.dst_stages);
      bb.dstAccessMask = to_vk_access(b.dst_access);
      bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      bb.buffer = im.buffers[static_cast<std::size_t>(idx)]->bound.buffer;
      bb.offset = 0;
      bb.size = VK_WHOLE_SIZE;
      batch.buffers.push_back(bb);
    }
  };

  // First frame: previous copies have never been written. Put them in the layout the plan
  // expects at frame start, cleared when the resource asks for it.
  if (frame_index == 0) {
    std::vector<std::size_t> clears;
    for (std::size_t i = 0; i < phys.size(); ++i) {
      if (phys[i].role != Role::history_prev) continue;
      const auto& r = plan_.graph.resources[static_cast<std::size_t>(phys[i].logical)];
      const bool clear = r.first_frame == FirstFrame::clear;
      Barrier b;
      b.resource = static_cast<int>(i);
      b.old_layout = Layout::undefined;
      b.new_layout = clear ? Layout::transfer_dst : plan_.barriers.initial_layout[i];
      b.dst_stages = clear ? kStageTransfer : kStageAllCommands;
      b.dst_access = clear ? kAccessTransferWrite : (kAccessMemoryRead | kAccessMemoryWrite);
      if (r.kind == ResourceKind::buffer) b.new_layout = b.old_layout = Layout::none;
      add(b);
      if (clear) clears.push_back(i);
    }
    batch.flush(cmd);
    for (std::size_t i : clears) {
      const auto& r = plan_.graph.resources[static_cast<std::size_t>(phys[i].logical)];
      if (r.kind == ResourceKind::texture) {
        const auto& img =
            im.images[static_cast<std::size_t>(im.phys_image[i][static_cast<std::size_t>(parity)])]->bound;
        const VkImageSubresourceRange range{aspect_of(r.format), 0, VK_REMAINING_MIP_LEVELS, 0,
                                            VK_REMAINING_ARRAY_LAYERS};
        if (is_depth(r.format)) {
          const VkClearDepthStencilValue zero{0.0f, 0};
          vkCmdClearDepthStencilImage(cmd, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
        } else {
          const VkClearColorValue zero{};
          vkCmdClearColorImage(cmd, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
        }
        Barrier b;
        b.resource = static_cast<int>(i);
        b.old_layout = Layout::transfer_dst;
        b.new_layout = plan_.barriers.initial_layout[i];
        b.src_stages = kStageTransfer;
        b.src_access = kAccessTransferWrite;
        b.dst_stages = kStageAllCommands;
        b.dst_access = kAccessMemoryRead | kAccessMemoryWrite;
        add(b);
      } else {
        const auto& buf =
            im.buffers[static_cast<std::size_t>(im.phys_buffer[i][static_cast<std::size_t>(parity)])]->bound;
        vkCmdFillBuffer(cmd, buf.buffer, 0, VK_WHOLE_SIZE, 0);
        Barrier b;
        b.resource = static_cast<int>(i);
        b.old_layout = b.new_layout = Layout::none;
        b.src_stages = kStageTransfer;
        b.src_access = kAccessTransferWrite;
        b.dst_stages = kStageAllCommands;
        b.dst_access = kAccessMemoryRead | kAccessMemoryWrite;
        add(b);
      }
    }
    batch.flush(cmd);
  }

  im.last_recorded = frame_index;
  VkQueryPool queries = im.timing ? im.queries[parity].get() : VK_NULL_HANDLE;
  if (im.timing) vkCmdResetQueryPool(cmd, queries, 0, static_cast<std::uint32_t>(2 * plan_.order.size()));
  for (std::size_t pos = 0; pos < plan_.order.size(); ++pos) {
    const int p = plan_.order[pos];
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    for (const auto& b : plan_.barriers.before_pass[pos]) add(b);
    batch.flush(cmd);
    if (im.begin_label) {
      VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
      label.pLabelName = rp.name.c_str();
      im.begin_label(cmd, &label);
    }
    if (im.timing)
      vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, queries, static_cast<std::uint32_t>(2 * pos));
    im.current_slots = &im.pass_slots[static_cast<std::size_t>(p)];
    RecordContext rc{ctx_, cmd, frame, im};
    im.impls[pos]->record(rc);
    im.current_slots = nullptr;
    if (im.timing && im.serialize) {
      VkMemoryBarrier2 all{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
      all.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      all.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
      all.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
      all.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
      VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
      di.memoryBarrierCount = 1;
      di.pMemoryBarriers = &all;
      vkCmdPipelineBarrier2(cmd, &di);
    }
    if (im.timing)
      vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, queries,
                           static_cast<std::uint32_t>(2 * pos + 1));
    if (im.end_label) im.end_label(cmd);
  }
  for (const auto& b : plan_.barriers.frame_end) add(b);
  batch.flush(cmd);
}

std::vector<double> GpuGraph::pass_milliseconds() {
  auto ms = try_pass_milliseconds(impl_->last_recorded, true);
  return ms ? *ms : std::vector<double>(plan_.order.size(), 0.0);
}

std::optional<std::vector<double>> GpuGraph::try_pass_milliseconds(std::uint64_t frame_index, bool wait) {
  auto& im = *impl_;
  std::vector<double> ms(plan_.order.size(), 0.0);
  if (!im.timing) return ms;
  std::vector<std::uint64_t> ticks(2 * plan_.order.size());
  const VkResult r = vkGetQueryPoolResults(ctx_.device(), im.queries[frame_index & 1].get(), 0,
                                           static_cast<std::uint32_t>(ticks.size()),
                                           ticks.size() * sizeof(std::uint64_t), ticks.data(), sizeof(std::uint64_t),
                                           VK_QUERY_RESULT_64_BIT | (wait ? VK_QUERY_RESULT_WAIT_BIT : 0));
  if (r == VK_NOT_READY) return std::nullopt;
  check(r, "vkGetQueryPoolResults");
  for (std::size_t i = 0; i < ms.size(); ++i)
    ms[i] = static_cast<double>(ticks[2 * i + 1] - ticks[2 * i]) * ctx_.timestamp_period_ns() * 1e-6;
  return ms;
}

const BoundImage* GpuGraph::image(const std::string& name, std::uint64_t frame_index) const {
  const int i = plan_.physical_index(name);
  if (i < 0) return nullptr;
  const int idx = impl_->phys_image[static_cast<std::size_t>(i)][frame_index & 1];
  return idx < 0 ? nullptr : &impl_->images[static_cast<std::size_t>(idx)]->bound;
}

std::optional<Readback> GpuGraph::read(const std::string& name, std::uint64_t frame_index) {
  const int i = plan_.physical_index(name);
  if (i < 0) return std::nullopt;
  const auto& r =
      plan_.graph.resources[static_cast<std::size_t>(plan_.lifetimes.phys[static_cast<std::size_t>(i)].logical)];
  const BoundImage* img = image(name, frame_index);
  if (!img || r.format == Format::d24s8 || r.format == Format::d32fs8) return std::nullopt;
  const VkDeviceSize bytes = VkDeviceSize{img->extent.width} * img->extent.height * texel_bytes(r.format);
  HostBuffer staging(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  const VkImageLayout layout = to_vk(plan_.barriers.final_layout[static_cast<std::size_t>(i)]);
  const VkImageAspectFlags aspect = is_depth(r.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, img->image, aspect_of(r.format), layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {aspect, 0, 0, 1};
    copy.imageExtent = {img->extent.width, img->extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.get(), 1, &copy);
    // Back to where the plan left it, so the next frame's barriers still hold.
    image_barrier(cmd, img->image, aspect_of(r.format), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  layout == VK_IMAGE_LAYOUT_UNDEFINED ? VK_IMAGE_LAYOUT_GENERAL : layout, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
  Readback out;
  out.extent = img->extent;
  out.format = r.format;
  out.bytes.resize(bytes);
  std::memcpy(out.bytes.data(), staging.data(), bytes);
  return out;
}

}  // namespace fg::vk
