#pragma once
// The Vulkan implementations of the built-in pass types. A type missing here runs as a bypass.

#include "framegraph/vk/pass.hpp"

namespace fg::passes {

/// Every implemented built-in pass type.
vk::PassLibrary builtin_pass_library();

}  // namespace fg::passes
