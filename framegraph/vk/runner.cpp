#include "framegraph/vk/runner.hpp"

#include "framegraph/vk/check.hpp"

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
}

void Runner::run_frame(GpuGraph& graph, std::uint64_t frame_index) {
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
