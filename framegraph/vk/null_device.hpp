#pragma once
// A GPU's compiler without the GPU: Mesa's RADV driver, asked with RADV_FORCE_FAMILY, makes a
// device with no memory that runs nothing but compiles pipelines with the real compiler (ACO)
// for that family and reports their statistics (VK_KHR_pipeline_executable_properties). The
// cost model compiles every program a frame ran here, once per GPU model.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "framegraph/cost/gpu_model.hpp"
#include "framegraph/cost/model.hpp"
#include "framegraph/vk/observer.hpp"

namespace fg::vk {

class NullDevice {
 public:
  /// Specialization constants by id, as bit patterns.
  using Spec = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

  /// Throws vk::Error naming what is missing: RADV not installed, or no compiler-only device for
  /// the model's family. Sets RADV_FORCE_FAMILY only while the driver enumerates its devices
  /// (not thread-safe against other threads reading the environment then).
  explicit NullDevice(const cost::GpuModel& gpu);
  ~NullDevice();
  NullDevice(const NullDevice&) = delete;
  NullDevice& operator=(const NullDevice&) = delete;

  /// "Null hardware (RADV NAVI21)".
  const std::string& device_name() const { return name_; }

  /// A compute pipeline from `spirv`: set 0 of `kinds` (ComputeBinding::Kind values), a set 1 of
  /// one storage buffer when `counting_set`, `push_bytes` of push constants and `spec`. Throws
  /// vk::Error when it does not compile.
  cost::ShaderStats compute(std::span<const std::uint32_t> spirv, const std::vector<int>& kinds, bool counting_set,
                            std::uint32_t push_bytes, const Spec& spec);
  /// Each stage of a graphics program made by its recipe.
  std::vector<cost::ShaderStats> graphics(const GraphicsRecipe& recipe);

 private:
  std::vector<cost::ShaderStats> read_stats(VkPipeline pipeline);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  std::string name_;
  PFN_vkGetPipelineExecutablePropertiesKHR properties_ = nullptr;
  PFN_vkGetPipelineExecutableStatisticsKHR statistics_ = nullptr;
  PFN_vkGetPipelineExecutableInternalRepresentationsKHR representations_ = nullptr;
};

}  // namespace fg::vk
