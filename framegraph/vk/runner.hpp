#pragma once
// Owns submission for the command line and tests: one command buffer and fence, frames
// submitted in order and waited for, so timestamps and readbacks of a frame are ready after it.
// A plan with passes on the compute queue is submitted batch by batch (QueuePlan), each batch
// signalling its queue's timeline semaphore and waiting on the other's as the plan says: on two
// queues where the device has a compute-only family, else in plan order on the one queue.

#include "framegraph/vk/gpu_graph.hpp"

namespace fg::vk {

class Runner {
 public:
  explicit Runner(Context& ctx);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// Records and submits frame `frame_index` of `graph`, then waits for it.
  void run_frame(GpuGraph& graph, std::uint64_t frame_index);
  /// Whether the last frame run was submitted batch by batch, and on two queues.
  bool last_frame_batched() const { return batched_; }
  bool last_frame_split() const { return split_; }
  /// Tests: records an async plan's barriers as for two queues (fg::for_queue) even where the
  /// device has one queue family, and submits them in plan order on the main queue, where the
  /// semaphores between batches carry what the barriers leave out.
  void split_barriers_for_testing(bool on) { force_split_ = on; }

 private:
  void run_batches(GpuGraph& graph, std::uint64_t frame_index);
  VkCommandBuffer command_buffer(std::size_t i, bool compute);

  Context& ctx_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  Unique<VkFence> fence_;
  // Async compute: a command buffer per batch (of the queue's pool), one timeline semaphore per
  // queue and its last value signalled.
  std::vector<VkCommandBuffer> batch_cmds_[2];
  Unique<VkSemaphore> timeline_[2];
  std::uint64_t value_[2] = {0, 0};
  bool batched_ = false;
  bool split_ = false;
  bool force_split_ = false;
};

}  // namespace fg::vk
