#include "framegraph/scene/detail/gltf_accessor.hpp"

#include <algorithm>
#include <cstring>

#include "framegraph/scene/detail/checked_math.hpp"

namespace fg::scene::detail {

namespace {

std::size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // glTF data need not be aligned for T
  return v;
}

}  // namespace

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown type " + std::to_string(type);
  }
}

std::string component_type_name(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    default:
      return "unknown component type " + std::to_string(component_type);
  }
}

float AccessorView::read_float(std::size_t i, int c) const {
  if (data == nullptr) return 0.0f;
  const std::uint8_t* p = data + i * stride + static_cast<std::size_t>(c) * component_size(component_type);
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float v = load<std::uint8_t>(p);
      return normalized ? v / 255.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float v = load<std::uint16_t>(p);
      return normalized ? v / 65535.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = load<std::int8_t>(p);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float v = load<std::int16_t>(p);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return static_cast<float>(load<std::uint32_t>(p));
    case TINYGLTF_COMPONENT_TYPE_INT:
      return static_cast<float>(load<std::int32_t>(p));
    default:
      return 0.0f;
  }
}

std::uint32_t AccessorView::read_uint(std::size_t i) const {
  if (data == nullptr) return 0;
  const std::uint8_t* p = data + i * stride;
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return load<std::uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return load<std::uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load<std::uint32_t>(p);
    default:
      return 0;
  }
}

std::optional<AccessorView> view_accessor(const tinygltf::Model& model, int index, std::string& error) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
    error = "accessor " + std::to_string(index) + " does not exist (the file has " +
            std::to_string(model.accessors.size()) + ")";
    return std::nullopt;
  }
  const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(index)];
  const std::string what = "accessor " + std::to_string(index);
  AccessorView v;
  v.count = acc.count;
  v.component_type = acc.componentType;
  v.type = acc.type;
  v.components = component_count(acc.type);
  v.normalized = acc.normalized;
  const std::size_t csize = component_size(acc.componentType);
  if (csize == 0 || v.components == 0) {
    error = what + " has " + component_type_name(acc.componentType) + " components of " + type_name(acc.type);
    return std::nullopt;
  }
  if (acc.sparse.isSparse) {
    error = what + " is sparse, which this loader does not support";
    return std::nullopt;
  }
  if (acc.count == 0) {
    error = what + " has count 0 (glTF requires at least 1)";
    return std::nullopt;
  }
  if (acc.count > kMaxAccessorElements) {
    error = what + " has count " + std::to_string(acc.count) + ", over the loader's limit of " +
            std::to_string(kMaxAccessorElements);
    return std::nullopt;
  }
  const std::size_t elem = csize * static_cast<std::size_t>(v.components);
  if (acc.bufferView < 0) {
    if (acc.count > kMaxZeroFilledElements) {
      error = what + " has no bufferView and count " + std::to_string(acc.count) + ", over the loader's limit of " +
              std::to_string(kMaxZeroFilledElements) + " for zero-filled accessors";
      return std::nullopt;
    }
    v.stride = elem;
    return v;  // no bufferView: all zeros, as glTF specifies
  }
  if (static_cast<std::size_t>(acc.bufferView) >= model.bufferViews.size()) {
    error = what + " refers to bufferView " + std::to_string(acc.bufferView) + ", which does not exist";
    return std::nullopt;
  }
  const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
  const std::string bv_what = "bufferView " + std::to_string(acc.bufferView);
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model.buffers.size()) {
    error = bv_what + " refers to buffer " + std::to_string(bv.buffer) + ", which does not exist";
    return std::nullopt;
  }
  const std::vector<unsigned char>& buf = model.buffers[static_cast<std::size_t>(bv.buffer)].data;
  const auto bv_end = checked_add(bv.byteOffset, bv.byteLength);
  if (!bv_end || *bv_end > buf.size()) {
    error = bv_what + " (offset " + std::to_string(bv.byteOffset) + ", length " + std::to_string(bv.byteLength) +
            ") extends beyond the end of buffer " + std::to_string(bv.buffer) + " (" + std::to_string(buf.size()) +
            " bytes)";
    return std::nullopt;
  }
  v.stride = bv.byteStride == 0 ? elem : bv.byteStride;
  if (v.stride < elem) {
    error = bv_what + " has byteStride " + std::to_string(v.stride) + ", smaller than the " + std::to_string(elem) +
            "-byte elements of " + what;
    return std::nullopt;
  }
  // The last element ends at byteOffset + stride * (count - 1) + elem, which must stay in the view.
  const auto last = checked_mul(v.stride, acc.count - 1);
  const auto end = last ? checked_add(*last, elem) : std::nullopt;
  const auto end_in_view = end ? checked_add(*end, acc.byteOffset) : std::nullopt;
  if (!end_in_view || *end_in_view > bv.byteLength) {
    error = what + " (offset " + std::to_string(acc.byteOffset) + ", " + std::to_string(acc.count) + " x " +
            type_name(acc.type) + " of " + component_type_name(acc.componentType) + ", stride " +
            std::to_string(v.stride) + ") extends beyond the end of " + bv_what + " (" + std::to_string(bv.byteLength) +
            " bytes)";
    return std::nullopt;
  }
  v.data = buf.data() + bv.byteOffset + acc.byteOffset;
  return v;
}

}  // namespace fg::scene::detail
