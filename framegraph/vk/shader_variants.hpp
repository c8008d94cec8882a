#pragma once
// The shaders the program was built with, by their words: their paths under shaders/, for
// reports, and the cost model's counting variants (shaders/common/cost.glsl). The build compiles
// every compute shader a second time with FG_COUNT_LOOPS, and the generated accessors register
// each shader here at start-up. A program made while the cost model counts loop trips
// (vk::Observer::counting) is made from its shader's variant.

#include <cstdint>
#include <span>
#include <string>

namespace fg::vk {

/// Called by the generated accessors at start-up; returns true. `counting` is empty for a shader
/// without one; a variant whose words are the shader's own (no marked loops) is not kept.
bool register_built_shader(const char* path, std::span<const std::uint32_t> words,
                           std::span<const std::uint32_t> counting);
/// The counting variant of the built shader whose words are `words` (compared whole); empty when
/// it has none: no marked loops, or words that are not a built shader's (a hot-reloaded edit).
std::span<const std::uint32_t> counting_variant(std::span<const std::uint32_t> words);
/// The path under shaders/ of the built shader whose words are `words`; empty when unknown.
std::string built_shader_name(std::span<const std::uint32_t> words);

}  // namespace fg::vk
