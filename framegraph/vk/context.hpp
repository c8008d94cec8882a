#pragma once
// The Vulkan instance, device and queue, with the validation layer and a messenger that counts
// what it reports so a test can fail on any validation error.

#include <vulkan/vulkan.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "framegraph/vk/handle.hpp"

namespace fg::vk {

class Observer;
class ProgramCache;

struct ContextOptions {
  bool validation = false;  ///< Khronos validation layer, synchronization validation included
  std::string device;       ///< substring of the device name to pick; empty: FG_DEVICE, else the best
  bool enable_gpu_timing = true;
  /// Opens a second queue on a compute-only queue family when the device has one, for graphs
  /// with passes on the compute queue (async compute). Without one, those run on the main queue.
  bool async_compute = true;
};

/// A device the caller created and keeps (an engine's): the context records and submits on it and
/// destroys only what it made itself (its command pool). The caller creates it with Vulkan 1.3
/// and keeps it alive, and idle on the context's work, until the context is gone.
struct ExternalDevice {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;  ///< of `queue_family`, which must support graphics and compute
  std::uint32_t queue_family = 0;
  /// What the device was created with: the pNext chain of its VkDeviceCreateInfo (a
  /// VkPhysicalDeviceFeatures2, VkPhysicalDeviceVulkan13Features, VkPhysicalDeviceSynchronization2Features
  /// and VkPhysicalDeviceDynamicRenderingFeatures are read; other structures are skipped) and its
  /// pEnabledFeatures, either may be null. The passes need synchronization2, dynamicRendering and
  /// shaderStorageImageWriteWithoutFormat; a device without them is refused, naming what is missing.
  const void* enabled_features_chain = nullptr;
  const VkPhysicalDeviceFeatures* enabled_features = nullptr;
  bool enable_gpu_timing = true;
};

/// What the debug messenger saw.
struct ValidationCounts {
  int errors = 0;
  int warnings = 0;
  std::vector<std::string> messages;  ///< error and warning texts, first 64 kept
};

/// Instance, physical device, logical device, one queue and a command pool. Vulkan 1.3 with
/// synchronization2 and dynamic rendering.
class Context {
 public:
  /// Throws vk::Error with a message saying what is missing (no device, no validation layer...).
  explicit Context(const ContextOptions& opts = {});
  /// Uses the caller's device (see ExternalDevice). Throws vk::Error naming what is missing or
  /// wrong: a null handle, a device below Vulkan 1.3, a queue family without graphics and compute,
  /// a feature the passes need that was not enabled. Validation is the caller's (its layer and
  /// messenger): validation_counts() stays empty.
  explicit Context(const ExternalDevice& device);
  /// False for a context made from an ExternalDevice.
  bool owns_device() const { return owns_; }
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return pool_; }
  /// A queue of a compute-only family (ContextOptions::async_compute), its family and a command
  /// pool of it; without one, the main queue, its family and pool.
  bool has_compute_family() const { return compute_queue_ != VK_NULL_HANDLE; }
  VkQueue compute_queue() const { return has_compute_family() ? compute_queue_ : queue_; }
  std::uint32_t compute_queue_family() const { return has_compute_family() ? compute_family_ : queue_family_; }
  VkCommandPool compute_command_pool() const { return has_compute_family() ? compute_pool_ : pool_; }
  /// Timeline semaphores were enabled (the batches of an async compute plan signal them).
  bool timeline_semaphores() const { return timeline_; }
  const VkPhysicalDeviceProperties& properties() const { return props_; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return mem_props_; }
  std::string device_name() const { return props_.deviceName; }
  bool validation_enabled() const { return validation_; }
  /// Device memory allocations made on this device so far (allocate_memory counts each one):
  /// what a test reads to see that a frame allocates nothing.
  std::uint64_t memory_allocations() const { return memory_allocations_; }
  void count_memory_allocation() { ++memory_allocations_; }
  /// The largest single allocation the device allows (maxMemoryAllocationSize).
  VkDeviceSize max_allocation_bytes() const { return max_allocation_; }
  /// Nanoseconds per timestamp tick; 0 when the queue has no timestamps.
  double timestamp_period_ns() const { return timestamp_period_ns_; }

  /// Counts so far (thread-safe snapshot).
  ValidationCounts validation_counts() const;
  /// Forgets the counts (tests call it between phases).
  void reset_validation_counts();
  /// Destroys the device and the instance now (the context is unusable after) and returns what
  /// validation reported, including what its object tracking finds still alive when the device
  /// goes: every object a graph created must have been destroyed before.
  ValidationCounts close();

  /// A memory type index among `type_bits` with `props`, preferring exactly those flags; -1 if none.
  int find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags props) const;

  /// The pipelines made on this device, with their layouts, reused by every graph built on it
  /// after (program_cache.hpp).
  ProgramCache& programs() const { return *programs_; }

  /// Whether pipeline statistics queries (shader invocations per pass) can be used.
  bool pipeline_statistics() const { return pipeline_statistics_; }
  /// The observer told of every program, descriptor set and recorded dispatch (observer.hpp):
  /// the cost model's capture while it runs, else none. Not owned.
  Observer* observer() const { return observer_; }
  void set_observer(Observer* o) { observer_ = o; }

  /// Records commands into a one-time command buffer, submits it and waits.
  template <typename F>
  void submit_and_wait(F&& record);

  /// Every physical device's name, for errors and `--device` help.
  static std::vector<std::string> list_devices();

 private:
  void destroy();
  /// Properties, memory properties, the largest allocation and the timestamp period of physical_.
  void read_device_properties(bool enable_gpu_timing);
  VkCommandBuffer begin_one_time();
  void end_and_wait(VkCommandBuffer cmd);
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT type,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkQueue compute_queue_ = VK_NULL_HANDLE;
  std::uint32_t compute_family_ = 0;
  VkCommandPool compute_pool_ = VK_NULL_HANDLE;
  bool timeline_ = false;
  VkPhysicalDeviceProperties props_{};
  VkPhysicalDeviceMemoryProperties mem_props_{};
  bool validation_ = false;
  double timestamp_period_ns_ = 0;
  VkDeviceSize max_allocation_ = VkDeviceSize{1} << 30;
  std::uint64_t memory_allocations_ = 0;
  bool owns_ = true;
  bool pipeline_statistics_ = false;
  Observer* observer_ = nullptr;
  struct Counts;
  std::unique_ptr<Counts> counts_;
  std::unique_ptr<ProgramCache> programs_;
};

template <typename F>
void Context::submit_and_wait(F&& record) {
  VkCommandBuffer cmd = begin_one_time();
  record(cmd);
  end_and_wait(cmd);
}

}  // namespace fg::vk
