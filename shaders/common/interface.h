// Shared by C++ and GLSL: the structs and constants a pass family hands its shaders, written once
// in one header per family (`shaders/<family>/<family>_interface.h`) that both sides include.
// In C++ they live in namespace fg::gpu with glm's types; in GLSL they are plain declarations.
// Rules that keep the two layouts equal: scalars, vec2, vec4, ivec4 and mat4 only (no vec3, no
// bool), vec4 and mat4 members on 16-byte offsets, and a FG_CHECK_OFFSET on each member so the
// C++ build fails when a member moves. GLSL lays push constants and storage buffers out by
// std430 and uniform buffers by std140; for these types and offsets the two agree.
#ifndef FG_COMMON_INTERFACE_H
#define FG_COMMON_INTERFACE_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#define FG_GPU_BEGIN \
  namespace fg::gpu {   \
  using uint = std::uint32_t;  \
  using vec2 = glm::vec2;      \
  using vec4 = glm::vec4;      \
  using ivec4 = glm::ivec4;    \
  using mat4 = glm::mat4;
#define FG_GPU_END }
#define FG_CONST(type, name, value) inline constexpr type name = value;
#define FG_CHECK_SIZE(type, bytes) static_assert(sizeof(type) == (bytes), #type " changed size: update its shaders");
#define FG_CHECK_OFFSET(type, member, bytes) \
  static_assert(offsetof(type, member) == (bytes), #type "::" #member " moved: update its shaders");
#else
#define FG_GPU_BEGIN
#define FG_GPU_END
#define FG_CONST(type, name, value) const type name = value;
#define FG_CHECK_SIZE(type, bytes)
#define FG_CHECK_OFFSET(type, member, bytes)
#endif

#endif
