// Recording a GpuGraph's frame (planned barriers, first-frame history clears, labels, timestamps,
// the passes), reading its timestamps back, and reading resources back to the host.
#include <algorithm>
#include <cstring>
#include <utility>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/detail/gpu_graph_impl.hpp"
#include "framegraph/vk/observer.hpp"
#include "framegraph/vk/translate.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::vk {

namespace {

// The plan's barriers as Vulkan's, gathered and recorded as one vkCmdPipelineBarrier2 at each
// flush. A barrier on a resource with no image or buffer bound on this frame's phase is dropped.
class BarrierBatch {
 public:
  BarrierBatch(const CompiledGraph& plan, const detail::GraphResources& res, int phase)
      : plan_(plan), res_(res), phase_(phase) {}

  void add(const Barrier& b) {
    const auto i = static_cast<std::size_t>(b.resource);
    const auto& r = plan_.graph.resources[static_cast<std::size_t>(plan_.lifetimes.phys[i].logical)];
    if (r.kind == ResourceKind::texture) {
      const BoundImage* img = res_.image(static_cast<int>(i), phase_);
      if (!img) return;
      VkImageMemoryBarrier2 ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
      ib.srcStageMask = to_vk_stages(b.src_stages);
      ib.srcAccessMask = to_vk_access(b.src_access);
      ib.dstStageMask = to_vk_stages(b.dst_stages);
      ib.dstAccessMask = to_vk_access(b.dst_access);
      ib.oldLayout = to_vk(b.old_layout);
      ib.newLayout = to_vk(b.new_layout);
      ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      ib.image = img->image;
      ib.subresourceRange = {aspect_of(r.format), 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
      images_.push_back(ib);
    } else {
      const BoundBuffer* buf = res_.buffer(static_cast<int>(i), phase_);
      if (!buf) return;
      VkBufferMemoryBarrier2 bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
      bb.srcStageMask = to_vk_stages(b.src_stages);
      bb.srcAccessMask = to_vk_access(b.src_access);
      bb.dstStageMask = to_vk_stages(b.dst_stages);
      bb.dstAccessMask = to_vk_access(b.dst_access);
      bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      bb.buffer = buf->buffer;
      bb.offset = 0;
      bb.size = VK_WHOLE_SIZE;
      buffers_.push_back(bb);
    }
  }

  void flush(VkCommandBuffer cmd) {
    if (images_.empty() && buffers_.empty()) return;
    VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    di.imageMemoryBarrierCount = static_cast<std::uint32_t>(images_.size());
    di.pImageMemoryBarriers = images_.data();
    di.bufferMemoryBarrierCount = static_cast<std::uint32_t>(buffers_.size());
    di.pBufferMemoryBarriers = buffers_.data();
    vkCmdPipelineBarrier2(cmd, &di);
    images_.clear();
    buffers_.clear();
  }

 private:
  const CompiledGraph& plan_;
  const detail::GraphResources& res_;
  int phase_;
  std::vector<VkImageMemoryBarrier2> images_;
  std::vector<VkBufferMemoryBarrier2> buffers_;
};

// Each resource of `clears` (in TRANSFER_DST) filled with zeros, then moved to the layout the
// plan starts it in, the barriers into `batch`.
void clear_to_zero(VkCommandBuffer cmd, const CompiledGraph& plan, const detail::GraphResources& res, int phase,
                   const std::vector<std::size_t>& clears, BarrierBatch& batch) {
  const auto& phys = plan.lifetimes.phys;
  for (std::size_t i : clears) {
    const auto& r = plan.graph.resources[static_cast<std::size_t>(phys[i].logical)];
    if (r.kind == ResourceKind::texture) {
      const auto& img = *res.image(static_cast<int>(i), phase);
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
      b.new_layout = plan.barriers.initial_layout[i];
      b.src_stages = kStageTransfer;
      b.src_access = kAccessTransferWrite;
      b.dst_stages = kStageAllCommands;
      b.dst_access = kAccessMemoryRead | kAccessMemoryWrite;
      batch.add(b);
    } else {
      const auto& buf = *res.buffer(static_cast<int>(i), phase);
      vkCmdFillBuffer(cmd, buf.buffer, 0, VK_WHOLE_SIZE, 0);
      Barrier b;
      b.resource = static_cast<int>(i);
      b.old_layout = b.new_layout = Layout::none;
      b.src_stages = kStageTransfer;
      b.src_access = kAccessTransferWrite;
      b.dst_stages = kStageAllCommands;
      b.dst_access = kAccessMemoryRead | kAccessMemoryWrite;
      batch.add(b);
    }
  }
}

// Timing serialised: a full barrier after each pass and after each timestamp. The first keeps a
// pass's time from leaking into the next; the second makes the timestamp happen where it is
// written on drivers that defer it. Lavapipe bins a timestamp into the rasterizer's scene once a
// framebuffer has ever been bound, and writes it when that scene next runs: at the next flush,
// which a barrier is. Without it a compute pass's opening timestamp lands after the pass.
void full_barrier(VkCommandBuffer cmd) {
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

// What an observer is told of a pass: its bytes by the texel size model, and its colour targets.
PassInfo pass_info(const CompiledGraph& plan, const ResolvedPass& rp) {
  PassInfo info{rp.name.str(), rp.type.str()};
  for (const auto& a : rp.reads)
    info.bytes_read += texel_size_model(plan.graph.resources[static_cast<std::size_t>(a.resource)], 1).size;
  for (const auto& a : rp.writes) {
    info.bytes_written += texel_size_model(plan.graph.resources[static_cast<std::size_t>(a.resource)], 1).size;
    info.color_targets += a.access == Access::color;
  }
  return info;
}

}  // namespace

void GpuGraph::record(VkCommandBuffer cmd, std::uint64_t frame_index) {
  if (!ok_) throw Error("GpuGraph::record on a graph that failed to build");
  if (impl_->res.per_frame_count() > 0)
    throw Error("GpuGraph::record: the graph binds images per frame; pass them to record(cmd, frame, imports)");
  record_frame(cmd, frame_index);
}

namespace {

// vk::image_barrier_info with each side's stages, access and layout together, as the copies below
// read best.
VkImageMemoryBarrier2 make_image_barrier(VkImage image, VkImageAspectFlags aspect, VkPipelineStageFlags2 src_stages,
                                         VkAccessFlags2 src_access, VkImageLayout old_layout,
                                         VkPipelineStageFlags2 dst_stages, VkAccessFlags2 dst_access,
                                         VkImageLayout new_layout) {
  return image_barrier_info(image, aspect, old_layout, new_layout, src_stages, src_access, dst_stages, dst_access);
}

void barriers(VkCommandBuffer cmd, const std::vector<VkImageMemoryBarrier2>& bs) {
  if (bs.empty()) return;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.imageMemoryBarrierCount = static_cast<std::uint32_t>(bs.size());
  di.pImageMemoryBarriers = bs.data();
  vkCmdPipelineBarrier2(cmd, &di);
}

void copy_image(VkCommandBuffer cmd, VkImage src, VkImage dst, VkImageAspectFlags aspect, Extent2D e,
                std::uint32_t mips, std::uint32_t layers) {
  std::vector<VkImageCopy> regions;
  for (std::uint32_t m = 0; m < mips; ++m) {
    VkImageCopy rg{};
    rg.srcSubresource = {aspect, m, 0, layers};
    rg.dstSubresource = rg.srcSubresource;
    rg.extent = {std::max(1u, e.width >> m), std::max(1u, e.height >> m), 1};
    regions.push_back(rg);
  }
  vkCmdCopyImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 static_cast<std::uint32_t>(regions.size()), regions.data());
}

}  // namespace

void GpuGraph::record(VkCommandBuffer cmd, std::uint64_t frame_index,
                      const std::map<std::string, ImportedImage>& frame_imports) {
  if (!ok_) throw Error("GpuGraph::record on a graph that failed to build");
  auto& im = *impl_;
  // Each per-frame import is bound to the engine's image of this frame, one of its ring: the
  // passes' descriptors for it were written when they were made, and the plan's barriers take it
  // from its entry state to its exit state. Nothing is copied.
  const auto& phys = plan_.lifetimes.phys;
  std::vector<std::pair<int, std::uint32_t>> chosen;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    if (phys[i].role != Role::imported) continue;
    const auto& r = plan_.graph.resources[static_cast<std::size_t>(phys[i].logical)];
    if (!im.res.per_frame(r.name)) continue;
    const auto it = frame_imports.find(r.name);
    if (it == frame_imports.end() || !it->second.image)
      throw Error("GpuGraph::record: per-frame import '" + r.name + "' was not given an image for this frame");
    if (!(it->second.extent == r.extent))
      throw Error("GpuGraph::record: per-frame import '" + r.name + "' is " + std::to_string(it->second.extent.width) +
                  "x" + std::to_string(it->second.extent.height) + ", the graph's is " +
                  std::to_string(r.extent.width) + "x" + std::to_string(r.extent.height));
    const int k = im.res.find_in_ring(static_cast<int>(i), it->second.image);
    if (k < 0)
      throw Error("GpuGraph::record: the image given for per-frame import '" + r.name +
                  "' is not one of its ring (GpuGraphOptions::per_frame_imports); build the graph again with it");
    chosen.emplace_back(static_cast<int>(i), static_cast<std::uint32_t>(k));
  }
  for (const auto& [physical, k] : chosen) im.res.select(physical, k);
  record_frame(cmd, frame_index);
}

// First frame: previous copies have never been written. Put them in the layout the plan
// expects at frame start, cleared when the resource asks for it. With copies K frames old
// (`@prevK`), each is set up here, so frames 1 .. K - 1 find what the first frame left in the
// older ones: a copy no pass of this graph wrote yet keeps its clear (nothing aliases a copy that
// is not the oldest), or its contents stay invalid (FrameInfo::history_frames says which).
void GpuGraph::start_history(VkCommandBuffer cmd, int phase) {
  auto& im = *impl_;
  const auto& phys = plan_.lifetimes.phys;
  BarrierBatch batch(plan_, im.res, phase);
  std::vector<std::size_t> clears;
  std::vector<bool> carried(phys.size(), false);
  for (const auto& c : im.carries) carried[static_cast<std::size_t>(c.prev_phys)] = true;
  for (std::size_t i = 0; i < phys.size(); ++i) {
    if (phys[i].role != Role::history_prev || carried[i]) continue;
    const auto& r = plan_.graph.resources[static_cast<std::size_t>(phys[i].logical)];
    const bool clear = r.first_frame == FirstFrame::clear;
    Barrier b;
    b.resource = static_cast<int>(i);
    b.old_layout = Layout::undefined;
    b.new_layout = clear ? Layout::transfer_dst : plan_.barriers.initial_layout[i];
    b.dst_stages = clear ? kStageTransfer : kStageAllCommands;
    b.dst_access = clear ? kAccessTransferWrite : (kAccessMemoryRead | kAccessMemoryWrite);
    if (r.kind == ResourceKind::buffer) b.new_layout = b.old_layout = Layout::none;
    batch.add(b);
    if (clear) clears.push_back(i);
  }
  batch.flush(cmd);
  clear_to_zero(cmd, plan_, im.res, phase, clears, batch);
  batch.flush(cmd);
  // History carried over from the graph this one replaces: copied in, every mip and layer.
  for (const auto& c : im.carries) {
    const BoundImage* dst = im.res.image(c.prev_phys, phase);
    if (!dst) continue;
    constexpr VkAccessFlags2 kAny = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
    barriers(cmd, {make_image_barrier(c.src, c.aspect, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                                      c.src_layout, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL),
                   make_image_barrier(dst->image, c.aspect, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                                      VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                                      VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL)});
    copy_image(cmd, c.src, dst->image, c.aspect, c.extent, c.mips, c.layers);
    barriers(cmd, {make_image_barrier(c.src, c.aspect, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, kAny,
                                      c.src_layout),
                   make_image_barrier(dst->image, c.aspect, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, kAny,
                                      to_vk(plan_.barriers.initial_layout[static_cast<std::size_t>(c.prev_phys)]))});
  }
  im.carries.clear();
}

void GpuGraph::record_frame(VkCommandBuffer cmd, std::uint64_t frame_index) {
  Observer* observer = ctx_.observer();
  RecordingScope observing(observer);
  if (observer) observer->frame_begin(cmd, frame_index);
  begin_frame(cmd, frame_index);
  record_positions(cmd, 0, static_cast<int>(plan_.order.size()), std::nullopt);
  finish_frame(cmd, false);
  if (observer) observer->frame_end(cmd);
}

void GpuGraph::record_batch(VkCommandBuffer cmd, std::uint64_t frame_index, int batch, bool split) {
  if (!ok_) throw Error("GpuGraph::record_batch on a graph that failed to build");
  auto& im = *impl_;
  const auto& bs = plan_.queues.batches;
  if (!plan_.queues.any()) throw Error("GpuGraph::record_batch: the plan has one queue; use record()");
  if (im.res.per_frame_count() > 0) throw Error("GpuGraph::record_batch: the graph binds images per frame");
  if (batch < 0 || static_cast<std::size_t>(batch) >= bs.size())
    throw Error("GpuGraph::record_batch: no batch " + std::to_string(batch));
  if (batch != im.rec.next_batch || (batch > 0 && im.rec.frame_index != frame_index))
    throw Error("GpuGraph::record_batch: batch " + std::to_string(batch) + " of frame " + std::to_string(frame_index) +
                " out of order (batch " + std::to_string(im.rec.next_batch) + " of frame " +
                std::to_string(im.rec.frame_index) + " expected)");
  RecordingScope observing(nullptr);
  const auto& b = bs[static_cast<std::size_t>(batch)];
  if (batch == 0) begin_frame(cmd, frame_index);
  record_positions(cmd, b.first, b.end, split ? std::optional<SubmitQueue>(b.queue) : std::nullopt);
  if (static_cast<std::size_t>(batch) + 1 == bs.size()) finish_frame(cmd, split);
  im.rec.next_batch = static_cast<std::size_t>(batch) + 1 == bs.size() ? 0 : batch + 1;
}

void GpuGraph::begin_frame(VkCommandBuffer cmd, std::uint64_t frame_index) {
  auto& im = *impl_;
  const int parity = static_cast<int>(frame_index & 1);
  const int phase = im.res.phase_of(frame_index);
  const float scale = im.render_scale > 0 ? im.render_scale : plan_.graph.render_scale;
  const FrameInfo frame{frame_index,
                        parity,
                        static_cast<double>(frame_index) / 60.0,
                        !im.recorded,
                        phase,
                        im.recorded ? im.history_frames : 0u,
                        scale,
                        im.recorded && im.prev_render_scale > 0 ? im.prev_render_scale : scale,
                        plan_.graph.output_size,
                        im.recorded && im.prev_render_scale == scale ? im.frames_at_scale : 0u};
  im.frames_at_scale = frame.frames_at_scale + 1;
  im.prev_render_scale = scale;
  im.frame_scales[frame_index % im.frame_scales.size()] = {frame_index, scale};
  if (frame.first) start_history(cmd, phase);
  if (frame.first) start_cached(cmd, phase);
  frame_view_ = std::exchange(pending_view_, std::nullopt);

  im.last_recorded = frame_index;
  im.history_frames = im.recorded ? std::min(im.history_frames + 1, kMaxHistoryDepth) : 1u;
  im.recorded = true;
  VkQueryPool queries = im.timing ? im.queries[parity].get() : VK_NULL_HANDLE;
  if (im.timing) vkCmdResetQueryPool(cmd, queries, 0, static_cast<std::uint32_t>(2 * plan_.order.size()));
  // The barriers of the plan whose conditional passes this frame runs (all of them while a
  // cached resource is stale); a skipped pass records only its timestamps, back to back.
  const BarrierPlan& planned = im.cache.begin_frame(plan_, frame_index, im.runs);
  im.skipped[parity] = im.cache.skip();
  im.rec = {frame, phase, queries, &planned, frame_index, 0};
}

void GpuGraph::record_positions(VkCommandBuffer cmd, int first, int end, std::optional<SubmitQueue> split_queue) {
  auto& im = *impl_;
  const auto& rec = im.rec;
  const auto& skip = im.cache.skip();
  BarrierBatch batch(plan_, im.res, rec.phase);
  Observer* observer = ctx_.observer();
  for (auto pos = static_cast<std::size_t>(first); pos < static_cast<std::size_t>(end); ++pos) {
    const int p = plan_.order[pos];
    const auto& rp = plan_.graph.passes[static_cast<std::size_t>(p)];
    if (!skip.empty() && skip[pos]) {
      if (im.timing)
        for (std::uint32_t q = 0; q < 2; ++q)
          vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, rec.queries,
                               static_cast<std::uint32_t>(2 * pos) + q);
      continue;
    }
    for (const auto& b : rec.planned->before_pass[pos])
      batch.add(split_queue ? for_queue(b, *split_queue, plan_.queues.crosses(static_cast<int>(pos), b.resource)) : b);
    batch.flush(cmd);
    if (im.begin_label) {
      VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
      label.pLabelName = rp.name.c_str();
      im.begin_label(cmd, &label);
    }
    if (im.timing) {
      vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, rec.queries, static_cast<std::uint32_t>(2 * pos));
      if (im.serialize) full_barrier(cmd);
    }
    RecordContext rc{ctx_, cmd, rec.frame, im.res, &frame_view_};
    if (observer) observer->pass_begin(cmd, pass_info(plan_, rp));
    im.impls[pos]->record(rc);
    if (observer) observer->pass_end(cmd);
    if (im.timing && im.serialize) full_barrier(cmd);
    if (im.timing) {
      vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, rec.queries,
                           static_cast<std::uint32_t>(2 * pos + 1));
      if (im.serialize) full_barrier(cmd);
    }
    if (im.end_label) im.end_label(cmd);
  }
}

void GpuGraph::finish_frame(VkCommandBuffer cmd, bool split) {
  auto& im = *impl_;
  BarrierBatch batch(plan_, im.res, im.rec.phase);
  // After the join: on the main queue, each chained after the wait for the compute queue.
  for (const auto& b : im.rec.planned->frame_end) batch.add(split ? for_queue(b, SubmitQueue::main, true) : b);
  batch.flush(cmd);
  im.cache.end_frame(im.rec.frame_index);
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
  const auto& skipped = im.skipped[frame_index & 1];
  for (std::size_t i = 0; i < ms.size(); ++i)
    if (skipped.empty() || !skipped[i])
      ms[i] = static_cast<double>(ticks[2 * i + 1] - ticks[2 * i]) * ctx_.timestamp_period_ns() * 1e-6;
  return ms;
}

std::optional<Readback> GpuGraph::read(const std::string& name, std::uint64_t frame_index, std::uint32_t layer) {
  const int i = plan_.physical_index(name);
  if (i < 0) return std::nullopt;
  const auto& r =
      plan_.graph.resources[static_cast<std::size_t>(plan_.lifetimes.phys[static_cast<std::size_t>(i)].logical)];
  const BoundImage* img = image(name, frame_index);
  if (!img || r.format == Format::d24s8 || r.format == Format::d32fs8 || layer >= img->layers) return std::nullopt;
  // A render-size image below the largest scale: the part the frame that wrote this copy covered
  // (the copy `age` frames old was written `age` frames before), as a graph compiled for that
  // scale would give. A frame no longer among the last recorded: the whole image.
  Extent2D extent = img->extent;
  const std::uint32_t age = plan_.lifetimes.phys[static_cast<std::size_t>(i)].age;
  if (r.resolution == Resolution::render && frame_index >= age)
    if (const float scale = impl_->scale_of_frame(frame_index - age); scale > 0) {
      const Extent2D part = render_extent_at(plan_.graph, r, scale);
      extent = {std::min(part.width, extent.width), std::min(part.height, extent.height)};
    }
  const VkDeviceSize bytes = VkDeviceSize{extent.width} * extent.height * texel_bytes(r.format);
  HostBuffer staging(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  const VkImageLayout layout = to_vk(plan_.barriers.final_layout[static_cast<std::size_t>(i)]);
  const VkImageAspectFlags aspect = is_depth(r.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, img->image, aspect_of(r.format), layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {aspect, 0, layer, 1};
    copy.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, img->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.get(), 1, &copy);
    // Back to where the plan left it, so the next frame's barriers still hold.
    image_barrier(cmd, img->image, aspect_of(r.format), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                  layout == VK_IMAGE_LAYOUT_UNDEFINED ? VK_IMAGE_LAYOUT_GENERAL : layout, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
  });
  Readback out;
  out.extent = extent;
  out.format = r.format;
  out.bytes.resize(bytes);
  std::memcpy(out.bytes.data(), staging.data(), bytes);
  return out;
}

std::optional<std::vector<std::uint8_t>> GpuGraph::read_buffer(const std::string& name, std::uint64_t frame_index) {
  const int i = plan_.physical_index(name);
  if (i < 0) return std::nullopt;
  const BoundBuffer* buf = impl_->res.buffer(i, impl_->res.phase_of(frame_index));
  if (!buf || buf->size == 0) return std::nullopt;
  HostBuffer staging(ctx_, buf->size, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  ctx_.submit_and_wait([&](VkCommandBuffer cmd) {
    VkMemoryBarrier2 mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    mb.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    mb.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
    mb.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    mb.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &mb;
    vkCmdPipelineBarrier2(cmd, &dep);
    const VkBufferCopy copy{0, 0, buf->size};
    vkCmdCopyBuffer(cmd, buf->buffer, staging.get(), 1, &copy);
  });
  std::vector<std::uint8_t> out(buf->size);
  std::memcpy(out.data(), staging.data(), out.size());
  return out;
}

}  // namespace fg::vk
