#include "framegraph/vk/null_device.hpp"

#include <cstdlib>
#include <cstring>
#include <optional>

#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/program_cache.hpp"

namespace fg::vk {
namespace {

// Sets an environment variable for the life of the object, then puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::uint64_t stat_u64(const VkPipelineExecutableStatisticKHR& s) {
  switch (s.format) {
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR:
      return s.value.b32;
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR:
      return s.value.i64 < 0 ? 0 : static_cast<std::uint64_t>(s.value.i64);
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR:
      return s.value.u64;
    case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_FLOAT64_KHR:
      return s.value.f64 < 0 ? 0 : static_cast<std::uint64_t>(s.value.f64);
    default:
      return 0;
  }
}

// Loops the compiled program still has: the loop headers in ACO's listing of its blocks.
int count_loop_headers(const std::string& ir) {
  int n = 0;
  for (std::size_t at = ir.find("loop-header"); at != std::string::npos; at = ir.find("loop-header", at + 1)) ++n;
  return n;
}

}  // namespace

NullDevice::NullDevice(const cost::GpuModel& gpu) {
  // RADV aborts the process on a family it does not know, so only the model table's reach it.
  if (!cost::find_gpu_model(gpu.id))
    throw Error("unknown GPU model '" + gpu.id + "' (known: " + cost::gpu_model_ids() + ")");
  {
    ScopedEnv family("RADV_FORCE_FAMILY", gpu.id);
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "framegraph cost model";
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    check(vkCreateInstance(&ci, nullptr, &instance_), "vkCreateInstance");
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance_, &n, nullptr);
    std::vector<VkPhysicalDevice> devs(n);
    vkEnumeratePhysicalDevices(instance_, &n, devs.data());
    for (auto d : devs) {
      VkPhysicalDeviceProperties p;
      vkGetPhysicalDeviceProperties(d, &p);
      VkPhysicalDeviceMemoryProperties mp;
      vkGetPhysicalDeviceMemoryProperties(d, &mp);
      if (std::strstr(p.deviceName, "RADV") && mp.memoryHeapCount == 0 && p.apiVersion >= VK_API_VERSION_1_3) {
        physical_ = d;
        name_ = p.deviceName;
        break;
      }
    }
  }
  if (!physical_) {
    vkDestroyInstance(instance_, nullptr);
    throw Error("Mesa's RADV driver made no compiler-only device for " + gpu.id +
                " (is mesa-vulkan-drivers installed, with its radeon_icd.*.json?)");
  }
  std::uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, exts.data());
  bool has = false;
  for (const auto& e : exts)
    has = has || std::strcmp(e.extensionName, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME) == 0;
  if (!has) {
    vkDestroyInstance(instance_, nullptr);
    throw Error(name_ + " does not report pipeline statistics (VK_KHR_pipeline_executable_properties)");
  }
  VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR pe{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
  pe.pipelineExecutableInfo = VK_TRUE;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  f13.synchronization2 = VK_TRUE;
  f13.pNext = &pe;
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  f2.pNext = &f13;
  f2.features.shaderStorageImageWriteWithoutFormat = VK_TRUE;
  f2.features.fragmentStoresAndAtomics = VK_TRUE;
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qi.queueCount = 1;
  qi.pQueuePriorities = &priority;
  const char* ext = VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME;
  VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  di.pNext = &f2;
  di.queueCreateInfoCount = 1;
  di.pQueueCreateInfos = &qi;
  di.enabledExtensionCount = 1;
  di.ppEnabledExtensionNames = &ext;
  if (const VkResult r = vkCreateDevice(physical_, &di, nullptr, &device_); r != VK_SUCCESS) {
    vkDestroyInstance(instance_, nullptr);
    throw Error("vkCreateDevice on " + name_ + " failed: " + result_name(r));
  }
  properties_ = reinterpret_cast<PFN_vkGetPipelineExecutablePropertiesKHR>(
      vkGetDeviceProcAddr(device_, "vkGetPipelineExecutablePropertiesKHR"));
  statistics_ = reinterpret_cast<PFN_vkGetPipelineExecutableStatisticsKHR>(
      vkGetDeviceProcAddr(device_, "vkGetPipelineExecutableStatisticsKHR"));
  representations_ = reinterpret_cast<PFN_vkGetPipelineExecutableInternalRepresentationsKHR>(
      vkGetDeviceProcAddr(device_, "vkGetPipelineExecutableInternalRepresentationsKHR"));
  if (!properties_ || !statistics_ || !representations_) {
    vkDestroyDevice(device_, nullptr);
    vkDestroyInstance(instance_, nullptr);
    throw Error(name_ + " lacks the pipeline executable entry points");
  }
}

NullDevice::~NullDevice() {
  if (device_) vkDestroyDevice(device_, nullptr);
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

std::vector<cost::ShaderStats> NullDevice::read_stats(VkPipeline pipeline) {
  VkPipelineInfoKHR pi{VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
  pi.pipeline = pipeline;
  std::uint32_t n = 0;
  check(properties_(device_, &pi, &n, nullptr), "vkGetPipelineExecutablePropertiesKHR");
  std::vector<VkPipelineExecutablePropertiesKHR> execs(n, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR});
  check(properties_(device_, &pi, &n, execs.data()), "vkGetPipelineExecutablePropertiesKHR");
  std::vector<cost::ShaderStats> out;
  for (std::uint32_t e = 0; e < n; ++e) {
    cost::ShaderStats s;
    const VkShaderStageFlags stages = execs[e].stages;
    s.stage = (stages & VK_SHADER_STAGE_COMPUTE_BIT)    ? "compute"
              : (stages & VK_SHADER_STAGE_FRAGMENT_BIT) ? "fragment"
              : (stages & VK_SHADER_STAGE_VERTEX_BIT)   ? "vertex"
                                                        : execs[e].name;
    s.wave_size = execs[e].subgroupSize;
    VkPipelineExecutableInfoKHR ei{VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
    ei.pipeline = pipeline;
    ei.executableIndex = e;
    std::uint32_t ns = 0;
    check(statistics_(device_, &ei, &ns, nullptr), "vkGetPipelineExecutableStatisticsKHR");
    std::vector<VkPipelineExecutableStatisticKHR> stats(ns, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR});
    check(statistics_(device_, &ei, &ns, stats.data()), "vkGetPipelineExecutableStatisticsKHR");
    for (const auto& st : stats) {
      const std::string name = st.name;
      const std::uint64_t v = stat_u64(st);
      if (name == "VGPRs")
        s.vgprs = v;
      else if (name == "SGPRs")
        s.sgprs = v;
      else if (name == "Spilled VGPRs")
        s.spilled_vgprs = v;
      else if (name == "Spilled SGPRs")
        s.spilled_sgprs = v;
      else if (name == "LDS size")
        s.lds_bytes = v;
      else if (name == "Scratch size")
        s.scratch_bytes = v;
      else if (name == "Code size")
        s.code_bytes = v;
      else if (name == "Instructions")
        s.instructions = v;
      else if (name == "Subgroups per SIMD")
        s.waves_per_simd = v;
      else if (name == "Latency")
        s.latency = static_cast<double>(v);
      else if (name == "Inverse Throughput")
        s.inv_throughput = static_cast<double>(v);
    }
    std::uint32_t nr = 0;
    if (representations_(device_, &ei, &nr, nullptr) == VK_SUCCESS && nr > 0) {
      std::vector<VkPipelineExecutableInternalRepresentationKHR> reps(
          nr, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INTERNAL_REPRESENTATION_KHR});
      representations_(device_, &ei, &nr, reps.data());
      std::vector<std::string> texts(nr);
      for (std::uint32_t r = 0; r < nr; ++r) {
        texts[r].assign(reps[r].dataSize, '\0');
        reps[r].pData = texts[r].data();
      }
      representations_(device_, &ei, &nr, reps.data());
      for (std::uint32_t r = 0; r < nr; ++r)
        if (std::string(reps[r].name) == "ACO IR") s.loops_left = count_loop_headers(texts[r]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

cost::ShaderStats NullDevice::compute(std::span<const std::uint32_t> spirv, const std::vector<int>& kinds,
                                      bool counting_set, std::uint32_t push_bytes, const Spec& spec) {
  std::vector<ComputeBinding::Kind> k;
  for (int x : kinds) k.push_back(static_cast<ComputeBinding::Kind>(x));
  const ProgramObjects o = make_compute_layouts(device_, k, counting_set, push_bytes);
  const auto pipeline = make_compute_pipeline(
      device_, spirv, o.layout.get(), spec,
      VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR | VK_PIPELINE_CREATE_CAPTURE_INTERNAL_REPRESENTATIONS_BIT_KHR);
  auto stats = read_stats(pipeline.get());
  if (stats.empty()) throw Error(name_ + " reported no statistics for a compute pipeline");
  return stats.front();
}

std::vector<cost::ShaderStats> NullDevice::graphics(const GraphicsRecipe& recipe) {
  if (!recipe.make) return {};
  ProgramObjects o = recipe.make(device_, VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR |
                                              VK_PIPELINE_CREATE_CAPTURE_INTERNAL_REPRESENTATIONS_BIT_KHR);
  return read_stats(o.pipeline.get());
}

}  // namespace fg::vk
