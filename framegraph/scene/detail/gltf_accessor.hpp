#pragma once
// Validated, bounds-checked views of glTF accessors. Internal to the glTF loader: everything read
// from a file goes through here, so a bad offset, stride or count becomes an error message instead
// of an out-of-bounds read.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <tiny_gltf.h>

namespace fg::scene::detail {

/// Loader-wide cap on the elements of one accessor, so a file cannot ask for gigabytes of
/// zero-filled (bufferView-less) data.
inline constexpr std::size_t kMaxAccessorElements = std::size_t{1} << 26;
/// Tighter cap for accessors without a bufferView: their size is not bounded by any data in the
/// file, and without sparse support they only ever read as zeros.
inline constexpr std::size_t kMaxZeroFilledElements = std::size_t{1} << 20;

/// One accessor whose every element lies inside its buffer. data == nullptr means the accessor
/// has no bufferView and, as glTF specifies, reads as zeros.
struct AccessorView {
  const std::uint8_t* data = nullptr;
  std::size_t count = 0;
  std::size_t stride = 0;  ///< bytes between elements
  int component_type = 0;  ///< TINYGLTF_COMPONENT_TYPE_*
  int type = 0;            ///< TINYGLTF_TYPE_*
  int components = 0;      ///< 1 for SCALAR ... 16 for MAT4
  bool normalized = false;

  /// Component `c` of element `i` as a float; normalised integers map to [0, 1] or [-1, 1].
  float read_float(std::size_t i, int c) const;
  /// Element `i` of a SCALAR unsigned-integer accessor.
  std::uint32_t read_uint(std::size_t i) const;
};

/// "VEC3", "SCALAR", ... for messages.
std::string type_name(int type);
/// "FLOAT", "UNSIGNED_SHORT", ... for messages.
std::string component_type_name(int component_type);

/// Validates accessor `index` of `model` and returns a view of it, or sets `error` (one sentence,
/// no trailing period) and returns nullopt. Sparse accessors are rejected as unsupported.
std::optional<AccessorView> view_accessor(const tinygltf::Model& model, int index, std::string& error);

}  // namespace fg::scene::detail
