#pragma once
// The built-in pass types with their Vulkan implementations.

#include "framegraph/vk/pass.hpp"

namespace fg::passes {

/// Every built-in family's implementations (generated: one call per family that has any).
void register_builtin_implementations(vk::PassLibrary& lib);
/// The built-in schemas, and the implementations of those implemented. Throws
/// vk::RegistrationError when an implementation and its schema disagree (a bug in the build).
vk::PassLibrary builtin_pass_library();

}  // namespace fg::passes
