#include "framegraph/vk/runner.hpp"

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/translate.hpp"

namespace fg::vk {

Runner::Runner(Context& ctx) : ctx_(ctx) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence f = VK_NULL_HANDLE;
  check(vkCreateFence(ctx.device(), &fi, nullptr, &f), "vkCreateFence");
  fence_ = Unique<VkFence>(f, [d = ctx.device()](VkFence x) { vkDestroyFence(d, x, nullptr); });
}

Runner::~Runner() {
  vkDeviceWaitIdle(ctx_.device());
  vkFreeCommandBuffers(ctx_.device(), ctx_.command_pool(), 1, &cmd_);
  for (int q = 0; q < 2; ++q)
    if (!batch_cmds_[q].empty())
      vkFreeCommandBuffers(ctx_.device(), q ? ctx_.compute_command_pool() : ctx_.command_pool(),
                           static_cast<std::uint32_t>(batch_cmds_[q].size()), batch_cmds_[q].data());
}

VkCommandBuffer Runner::command_buffer(std::size_t i, bool compute) {
  auto& list = batch_cmds_[compute ? 1 : 0];
  while (list.size() <= i) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = compute ? ctx_.compute_command_pool() : ctx_.command_pool();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer c = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(ctx_.device(), &ai, &c), "vkAllocateCommandBuffers (batch)");
    list.push_back(c);
  }
  return list[i];
}

// Each batch in plan order: recorded into its own command buffer, submitted on its queue after
// waiting for the other queue's timeline at the batch it names, and signalling its own queue's
// timeline. The last batch (the join, on the main queue) carries the fence.
void Runner::run_batches(GpuGraph& graph, std::uint64_t frame_index) {
  const auto& bs = graph.plan().queues.batches;
  const bool two_queues = ctx_.has_compute_family();
  split_ = two_queues || force_split_;
  for (auto& t : timeline_)
    if (!t) {
      VkSemaphoreTypeCreateInfo ti{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
      ti.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
      VkSemaphoreCreateInfo ci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
      ci.pNext = &ti;
      VkSemaphore sem = VK_NULL_HANDLE;
      check(vkCreateSemaphore(ctx_.device(), &ci, nullptr, &sem), "vkCreateSemaphore (timeline)");
      t = Unique<VkSemaphore>(sem, [d = ctx_.device()](VkSemaphore x) { vkDestroySemaphore(d, x, nullptr); });
    }
  std::vector<std::uint64_t> value_of(bs.size(), 0);  // each batch's timeline value on its queue
  std::size_t used[2] = {0, 0};
  VkFence f = fence_.get();
  check(vkResetFences(ctx_.device(), 1, &f), "vkResetFences");
  for (std::size_t b = 0; b < bs.size(); ++b) {
    const int q = bs[b].queue == SubmitQueue::compute && two_queues ? 1 : 0;
    VkCommandBuffer cmd = command_buffer(used[q]++, q == 1);
    check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cmd, &bi), "vkBeginCommandBuffer");
    graph.record_batch(cmd, frame_index, static_cast<int>(b), split_);
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    // The timeline of the batch's plan queue (compute batches signal the compute timeline even
    // when they run on the main queue).
    const int t = bs[b].queue == SubmitQueue::compute ? 1 : 0;
    value_of[b] = ++value_[t];
    std::vector<VkSemaphoreSubmitInfo> waits;
    for (const auto& w : bs[b].waits) {
      const auto wb = static_cast<std::size_t>(w.batch);
      VkSemaphoreSubmitInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
      si.semaphore = timeline_[bs[wb].queue == SubmitQueue::compute ? 1 : 0].get();
      si.value = value_of[wb];
      si.stageMask = to_vk_stages(w.stages);
      waits.push_back(si);
    }
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = timeline_[t].get();
    signal.value = value_of[b];
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cbi.commandBuffer = cmd;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.waitSemaphoreInfoCount = static_cast<std::uint32_t>(waits.size());
    si.pWaitSemaphoreInfos = waits.data();
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cbi;
    si.signalSemaphoreInfoCount = 1;
    si.pSignalSemaphoreInfos = &signal;
    const bool last = b + 1 == bs.size();
    check(vkQueueSubmit2(q ? ctx_.compute_queue() : ctx_.queue(), 1, &si, last ? f : VK_NULL_HANDLE),
          "vkQueueSubmit2 (batch)");
  }
  check(vkWaitForFences(ctx_.device(), 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void Runner::run_frame(GpuGraph& graph, std::uint64_t frame_index) {
  batched_ = graph.plan().queues.any() && ctx_.timeline_semaphores() && !ctx_.observer();
  split_ = false;
  if (batched_) {
    run_batches(graph, frame_index);
    return;
  }
  check(vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(cmd_, &bi), "vkBeginCommandBuffer");
  graph.record(cmd_, frame_index);
  check(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
  VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cbi.commandBuffer = cmd_;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cbi;
  VkFence f = fence_.get();
  check(vkResetFences(ctx_.device(), 1, &f), "vkResetFences");
  check(vkQueueSubmit2(ctx_.queue(), 1, &si, f), "vkQueueSubmit2");
  check(vkWaitForFences(ctx_.device(), 1, &f, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

}  // namespace fg::vk
