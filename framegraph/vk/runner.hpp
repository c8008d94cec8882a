#pragma once
// Owns submission for the command line and tests: one command buffer and fence, frames
// submitted in order and waited for, so timestamps and readbacks of a frame are ready after it.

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

 private:
  Context& ctx_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  Unique<VkFence> fence_;
};

}  // namespace fg::vk
