#pragma once
// The cost model's view of a frame as it really ran: a capture observes a Context (observer.hpp)
// while graphs are built on it and frames recorded, and keeps, for the last frame, each pass's
// dispatches (program, workgroups, the bytes their bindings show, read or written as the shader
// declares), the programs they ran with everything needed to compile them again for another
// GPU, each pass's shader invocations (pipeline statistics queries) and, when it counts loops,
// the trips each marked loop made per wave (shaders/common/cost.glsl): programs made while it
// counts come from their counting variants, which take a buffer of the capture's as set 1.
//
// Frames must complete before the next is recorded (vk::Runner does this), and read_frame must
// be called after the frame to keep, before the next one is recorded.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/vk/context.hpp"
#include "framegraph/vk/observer.hpp"
#include "framegraph/vk/spirv.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::vk {

/// One program a captured frame ran.
struct CapturedProgram {
  bool graphics = false;
  std::string shader;     ///< the built shader's path under shaders/ ("ssr/ssr_hiz.comp"), "+"-joined for graphics
  ComputeRecipe compute;  ///< compute programs
  GraphicsRecipe draw;    ///< graphics programs
  SpirvInfo info;         ///< compute: the normal variant's reflection
};

/// One dispatch of a captured frame.
struct CapturedDispatch {
  int program = -1;  ///< into CapturedFrame::programs
  std::uint32_t groups[3] = {0, 0, 0};
  std::uint64_t bytes_read = 0;
  std::uint64_t bytes_written = 0;
  /// Per marked loop of the program, in id order: the mean over the dispatch's waves of 64 (and
  /// of 32) invocations of the most trips an invocation of the wave made. Empty when not counted.
  std::vector<double> trips64, trips32;
};

/// What a pass declared and what it ran in a captured frame.
struct CapturedPass {
  std::string name, type;
  std::vector<CapturedDispatch> dispatches;
  std::vector<int> graphics_programs;  ///< graphics programs bound in the pass
  std::uint64_t bytes_read = 0;        ///< the plan's: every resource the pass reads, whole
  std::uint64_t bytes_written = 0;     ///< and writes
  std::uint32_t color_targets = 0;     ///< colour attachments it writes
  bool statistics = false;             ///< the invocation counts below were measured
  std::uint64_t vertex_invocations = 0, fragment_invocations = 0, compute_invocations = 0;
};

struct CapturedFrame {
  std::uint64_t frame = 0;
  std::vector<CapturedProgram> programs;
  std::vector<CapturedPass> passes;
  bool counted = false;  ///< loop trips were counted
};

class CostCapture : public Observer {
 public:
  /// Observes `ctx` until destroyed (then puts back the observer it had). With `count_loops`,
  /// programs made meanwhile come from their counting variants and every frame counts trips.
  CostCapture(Context& ctx, bool count_loops);
  ~CostCapture() override;
  CostCapture(const CostCapture&) = delete;
  CostCapture& operator=(const CostCapture&) = delete;

  /// The last frame recorded, its counts read back (waits for the device). False when the frame
  /// counted more than the capture had room for: the room has grown, record another frame.
  bool read_frame(CapturedFrame& out);

  bool counting() const override { return count_; }
  void compute_program(VkPipeline pipeline, VkPipelineLayout layout, const ComputeRecipe& recipe) override;
  void graphics_program(VkPipeline pipeline, const GraphicsRecipe& recipe) override;
  void descriptor_set(VkDescriptorSet set, std::vector<BoundBytes> bindings) override;
  void frame_begin(VkCommandBuffer cmd, std::uint64_t frame) override;
  void pass_begin(VkCommandBuffer cmd, const PassInfo& pass) override;
  void pass_end(VkCommandBuffer cmd) override;
  void frame_end(VkCommandBuffer cmd) override;
  void bound(VkCommandBuffer cmd, VkPipeline pipeline, VkDescriptorSet set) override;
  void bound_graphics(VkCommandBuffer cmd, VkPipeline pipeline) override;
  void dispatch(VkCommandBuffer cmd, std::uint32_t x, std::uint32_t y, std::uint32_t z) override;

 private:
  struct Region {
    std::size_t pass = 0, dispatch = 0;
    VkDeviceSize offset = 0;
    std::uint32_t loops = 0, groups = 0, w64 = 0, w32 = 0;  // loops: the highest loop id + 1
  };
  int add_program(CapturedProgram p, const std::string& key);
  void grow_counts(VkDeviceSize bytes);
  /// A set 1 showing `bytes` of the counting buffer at `offset`, from this frame's pool.
  VkDescriptorSet count_set(VkDeviceSize offset, VkDeviceSize bytes);

  Context& ctx_;
  Observer* previous_;
  bool count_;
  std::vector<CapturedProgram> programs_;
  std::map<std::string, int> program_keys_;  // what a program is made from -> programs_
  std::map<VkPipeline, int> by_pipeline_;
  std::map<VkPipeline, VkPipelineLayout> layouts_;
  std::map<VkDescriptorSet, std::vector<BoundBytes>> sets_;
  // The frame being recorded.
  CapturedFrame frame_;
  bool in_pass_ = false;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  std::vector<Region> regions_;
  VkDeviceSize used_ = 0, high_water_ = 0, needed_ = 0;
  bool overflow_ = false;
  // The counting buffer and the sets that show each dispatch its part of it.
  HostBuffer counts_;
  Unique<VkDescriptorSetLayout> count_layout_;
  Unique<VkDescriptorPool> count_pool_;
  std::uint32_t count_sets_ = 0, count_sets_cap_ = 0;
  VkDescriptorSet fallback_set_ = VK_NULL_HANDLE;
  // One pipeline statistics query per pass.
  Unique<VkQueryPool> queries_;
  std::uint32_t query_cap_ = 0;
};

}  // namespace fg::vk
