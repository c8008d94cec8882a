#pragma once
// What a GpuGraph holds beside its plan, shared by the file that builds it (gpu_graph.cpp) and
// the one that records it (gpu_graph_record.cpp).

#include <array>
#include <memory>
#include <vector>

#include "framegraph/vk/detail/cache_tracker.hpp"
#include "framegraph/vk/detail/graph_resources.hpp"
#include "framegraph/vk/gpu_graph.hpp"

namespace fg::vk {

struct GpuGraph::Impl {
  explicit Impl(Context& c, const GraphDesc& g) : ctx(c), res(c, g) {}

  Context& ctx;
  detail::GraphResources res;
  std::vector<PassSlots> pass_slots;             // per pass declaration index
  std::vector<std::unique_ptr<Params>> params;   // per schedule position
  std::vector<std::unique_ptr<PassImpl>> impls;  // per schedule position

  Unique<VkQueryPool> queries[2];  // per frame parity: a frame in flight keeps its own results
  std::uint64_t last_recorded = 0;
  bool recorded = false;  // a frame has been recorded: history copies hold frames from now on
  std::uint32_t history_frames = 0;  // frames recorded, up to kMaxHistoryDepth (FrameInfo::history_frames)
  float render_scale = 0;       // set_render_scale's; 0: the graph's
  float prev_render_scale = 0;  // the last recorded frame's
  std::uint32_t frames_at_scale = 0;  // frames recorded at prev_render_scale in a row
  // The render scale of each of the last frames recorded, by frame index modulo the size: what
  // part of a render-size image a frame wrote (read() copies that part).
  struct ScaleOfFrame {
    std::uint64_t frame = 0;
    float scale = 0;  // 0: no frame recorded in this entry
  };
  std::array<ScaleOfFrame, 8> frame_scales{};
  // The scale frame `f` was recorded at, or 0 when it is not one of the last frames recorded.
  float scale_of_frame(std::uint64_t f) const {
    const auto& e = frame_scales[f % frame_scales.size()];
    return e.scale > 0 && e.frame == f ? e.scale : 0.0f;
  }
  // Live passes on render-size images whose types cannot render below the largest scale
  // (PassType::dynamic_resolution): set_render_scale refuses while there is one.
  std::vector<std::string> fixed_scale_passes;
  bool timing = false;
  bool serialize = false;
  PFN_vkCmdBeginDebugUtilsLabelEXT begin_label = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT end_label = nullptr;

  // History carried over from another graph (carry_history_from), copied in by the first frame.
  struct Carry {
    int prev_phys = -1;  // this graph's `@prev` copy
    VkImage src = VK_NULL_HANDLE;
    VkImageLayout src_layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImageAspectFlags aspect = 0;
    Extent2D extent{};
    std::uint32_t mips = 1, layers = 1;
  };
  std::vector<Carry> carries;
  detail::CacheTracker cache;  // which cached resources are stale, and the frame's barrier plan
  std::vector<PassRun> runs;   // per schedule position, the frame last recorded
  std::vector<unsigned char> skipped[2];  // per frame parity: the positions that frame skipped

  // The frame being recorded, between begin_frame and finish_frame (one command buffer, or the
  // batches of an async compute plan one after another).
  struct Recording {
    FrameInfo frame{};
    int phase = 0;
    VkQueryPool queries = VK_NULL_HANDLE;
    const BarrierPlan* planned = nullptr;
    std::uint64_t frame_index = 0;
    int next_batch = 0;  // record_batch: the batch expected next
  };
  Recording rec;
};

}  // namespace fg::vk
