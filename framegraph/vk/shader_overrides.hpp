#pragma once
// The SPIR-V a pass gets for a shader: the words compiled into the program, unless a newer
// compile of the same source was put in place (hot reload of shaders, reload::ShaderWatcher).
// Every shader built with fg_add_shaders registers its source path and include folders here.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace fg::vk {

/// One shader the program was built with.
struct ShaderSource {
  std::string path;                   ///< the GLSL source, absolute, as it was at build time
  std::vector<std::string> includes;  ///< -I folders it was compiled with
};

/// Called by the generated accessors at start-up; returns true.
bool register_shader(const char* path, const char* includes_semicolon_separated);
/// Every registered shader.
std::vector<ShaderSource> registered_shaders();
/// The override for `path` when one was set, else `built_in`.
std::span<const std::uint32_t> shader_words(const char* path, std::span<const std::uint32_t> built_in);
/// Replaces the words a shader's accessor returns from now on (graphs built later use them).
void set_shader_override(const std::string& path, std::vector<std::uint32_t> words);
/// The source path whose override `words` are (the span shader_words returned); empty when they
/// are no override's.
std::string override_path(std::span<const std::uint32_t> words);
/// Drops every override: the built-in words again.
void clear_shader_overrides();

}  // namespace fg::vk
