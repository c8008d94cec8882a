#pragma once
// VkResult checking. Inside the backend a failed call throws fg::vk::Error naming the call; the
// backend's entry points catch it and turn it into a diagnostic.

#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace fg::vk {

/// A Vulkan call failed, or the backend met a state it cannot continue from.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// The name of a VkResult ("VK_ERROR_OUT_OF_DEVICE_MEMORY").
const char* result_name(VkResult r);

/// Throws Error("<call> failed: <result>") unless r is VK_SUCCESS.
inline void check(VkResult r, const char* call) {
  if (r != VK_SUCCESS) throw Error(std::string(call) + " failed: " + result_name(r));
}

}  // namespace fg::vk

/// Checks a Vulkan call, naming it in the error.
#define FG_VK(call) ::fg::vk::check((call), #call)
