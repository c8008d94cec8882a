#pragma once
// What a SPIR-V module says about itself, read from its words without a driver: the stage, the
// workgroup size, the specialization constants and their defaults, the descriptors it declares
// with whether it reads and writes them, and the size of its push-constant block. The compute
// helpers take the workgroup size from here and check a program's layout against it
// (compute.hpp); the cost model takes its loop marks (shaders/common/cost.glsl) and the bytes a
// dispatch moves.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace fg::vk {

/// One descriptor binding the module declares.
struct SpirvBinding {
  enum class Kind { sampled_image, storage_image, uniform_buffer, storage_buffer, sampler, other };
  std::uint32_t set = 0;
  std::uint32_t binding = 0;
  Kind kind = Kind::other;
  std::uint32_t count = 1;  ///< descriptors: an array's length, 0 for a runtime-sized array
  bool arrayed = false;     ///< images: a layered type (sampler2DArray, image2DArray)
  bool cube = false;        ///< images: a cube map (samplerCube)
  bool reads = true;   ///< false when declared writeonly (NonReadable)
  bool writes = true;  ///< false when declared readonly (NonWritable), and for sampled images and uniforms
  std::string name;    ///< the variable's (or its block's) name, when the module keeps names
};

/// One specialization constant with the bits of its default (bools as 0 or 1).
struct SpirvSpecConstant {
  std::uint32_t id = 0;
  std::uint32_t default_bits = 0;
};

/// A loop marked for the cost model: `id` 0..7 in its shader, inside counted loop `parent` (-1:
/// none), turned off by the boolean specialization constant `spec_id`.
struct SpirvLoopMark {
  int id = 0;
  int parent = -1;
  std::uint32_t spec_id = 0;
};

struct SpirvInfo {
  enum class Stage { compute, vertex, fragment, other } stage = Stage::other;
  std::uint32_t local_size[3] = {1, 1, 1};        ///< the LocalSize execution mode (compute without one: 8x8x1)
  bool has_local_size = false;                    ///< the module declares LocalSize
  std::vector<SpirvSpecConstant> spec_constants;  ///< by increasing id
  std::vector<SpirvBinding> bindings;             ///< by set, then binding
  /// The push-constant block's size in bytes, up to the end of its last member (0: none).
  std::uint32_t push_constant_bytes = 0;
  std::vector<SpirvLoopMark> loops;               ///< by id
};

/// The specialization constant ids the cost model's marks use (shaders/common/cost.glsl).
inline constexpr std::uint32_t kSpecLocalSize = 197;  ///< uint: invocations per workgroup (counting variant)
inline constexpr std::uint32_t kSpecCount = 198;      ///< bool: count loop trips (counting variant)
inline constexpr std::uint32_t kSpecProbe = 199;      ///< int: the loop whose body runs the probe; -1 none
inline constexpr std::uint32_t kSpecLoopFirst = 200;  ///< 200 + 8 * (parent + 1) + loop
inline constexpr std::uint32_t kSpecLoopEnd = 272;    ///< parents -1..7, loops 0..7
inline constexpr int kMaxLoopMarks = 8;

/// Reads `words`; nullopt when they are not a SPIR-V module (no magic, cut short, a zero-length
/// instruction). Unknown instructions are skipped.
std::optional<SpirvInfo> reflect_spirv(std::span<const std::uint32_t> words);

}  // namespace fg::vk
