#include "framegraph/scene/detail/gltf_mesh.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "framegraph/scene/detail/gltf_accessor.hpp"

namespace fg::scene::detail {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string vec_str(glm::vec3 v) {
  return '(' + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

std::string mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return "POINTS";
    case TINYGLTF_MODE_LINE:
      return "LINES";
    case TINYGLTF_MODE_LINE_LOOP:
      return "LINE_LOOP";
    case 3:
      return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return "TRIANGLE_FAN";
    default:
      return "unknown";
  }
}

// Finds attribute `name` and checks its layout; "" in `error` with nullopt means it is absent.
std::optional<AccessorView> attribute(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                                      const std::string& name, std::string& error) {
  const auto it = prim.attributes.find(name);
  if (it == prim.attributes.end()) return std::nullopt;
  std::string why;
  auto view = view_accessor(model, it->second, why);
  if (!view) error = name + ": " + why;
  return view;
}

std::string layout(const AccessorView& v) {
  return type_name(v.type) + " of " + (v.normalized ? "normalized " : "") + component_type_name(v.component_type);
}

glm::vec3 face_normal(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  const glm::vec3 n = glm::cross(b - a, c - a);
  const float len = glm::length(n);
  // A degenerate triangle covers no pixels; any unit normal keeps the G-buffer finite.
  return len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
}

// glTF: "When normals are not specified, client implementations MUST calculate flat normals", which
// needs one vertex per triangle corner.
void make_flat(Mesh& m) {
  std::vector<Vertex> out;
  out.reserve(m.indices.size());
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    Vertex v[3] = {m.vertices[m.indices[t]], m.vertices[m.indices[t + 1]], m.vertices[m.indices[t + 2]]};
    const glm::vec3 n = face_normal(v[0].position, v[1].position, v[2].position);
    for (auto& x : v) {
      x.normal = n;
      out.push_back(x);
    }
  }
  m.vertices = std::move(out);
  for (std::size_t i = 0; i < m.indices.size(); ++i) m.indices[i] = static_cast<std::uint32_t>(i);
}

// Replaces the normals flagged in `bad` by the area-weighted average of the adjacent faces.
void repair_normals(Mesh& m, const std::vector<bool>& bad) {
  std::vector<glm::vec3> acc(m.vertices.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    const glm::vec3 n = glm::cross(m.vertices[i[1]].position - m.vertices[i[0]].position,
                                   m.vertices[i[2]].position - m.vertices[i[0]].position);
    for (auto k : i) acc[k] += n;
  }
  for (std::size_t k = 0; k < m.vertices.size(); ++k) {
    if (!bad[k]) continue;
    const float len = glm::length(acc[k]);
    m.vertices[k].normal = len > 0.0f && std::isfinite(len) ? acc[k] / len : glm::vec3(0.0f, 1.0f, 0.0f);
  }
}

struct Attributes {
  AccessorView position;
  std::optional<AccessorView> normal;
  std::optional<AccessorView> uv;
};

// Looks up and type-checks the attributes; returns the first problem, "" when all are usable.
std::string check_attributes(const tinygltf::Model& model, const tinygltf::Primitive& prim, Attributes& out) {
  std::string error;
  auto pos = attribute(model, prim, "POSITION", error);
  if (!error.empty()) return error;
  if (!pos) return "has no POSITION attribute";
  if (pos->type != TINYGLTF_TYPE_VEC3 || pos->component_type != TINYGLTF_COMPONENT_TYPE_FLOAT) {
    return "POSITION must be VEC3 of FLOAT, but accessor is " + layout(*pos);
  }
  if (pos->count > std::numeric_limits<std::uint32_t>::max()) return "POSITION has too many vertices";
  out.position = *pos;
  out.normal = attribute(model, prim, "NORMAL", error);
  if (!error.empty()) return error;
  if (out.normal &&
      (out.normal->type != TINYGLTF_TYPE_VEC3 || out.normal->component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)) {
    return "NORMAL must be VEC3 of FLOAT, but accessor is " + layout(*out.normal);
  }
  out.uv = attribute(model, prim, "TEXCOORD_0", error);
  if (!error.empty()) return error;
  if (out.uv) {
    const int ct = out.uv->component_type;
    const bool ok = ct == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                    (out.uv->normalized &&
                     (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
    if (out.uv->type != TINYGLTF_TYPE_VEC2 || !ok) {
      return "TEXCOORD_0 must be VEC2 of FLOAT or normalized UNSIGNED_BYTE/UNSIGNED_SHORT, but accessor is " +
             layout(*out.uv);
    }
  }
  const std::size_t n = pos->count;
  if (out.normal && out.normal->count != n) {
    return "NORMAL has " + std::to_string(out.normal->count) + " elements but POSITION has " + std::to_string(n);
  }
  if (out.uv && out.uv->count != n) {
    return "TEXCOORD_0 has " + std::to_string(out.uv->count) + " elements but POSITION has " + std::to_string(n);
  }
  return {};
}

// Reads the indices (or generates 0..n-1); returns the first problem, "" on success.
std::string read_indices(const tinygltf::Model& model, const tinygltf::Primitive& prim, std::size_t vertex_count,
                         std::vector<std::uint32_t>& out) {
  if (prim.indices < 0) {
    if (vertex_count % 3 != 0) {
      return "has no indices and a vertex count (" + std::to_string(vertex_count) + ") that is not a multiple of 3";
    }
    out.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) out[i] = static_cast<std::uint32_t>(i);
    return {};
  }
  std::string why;
  const auto view = view_accessor(model, prim.indices, why);
  if (!view) return "indices: " + why;
  const int ct = view->component_type;
  if (view->type != TINYGLTF_TYPE_SCALAR ||
      (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    return "indices must be SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, but accessor is " + layout(*view);
  }
  if (view->count % 3 != 0) {
    return "has " + std::to_string(view->count) + " indices, which is not a multiple of 3";
  }
  out.resize(view->count);
  for (std::size_t i = 0; i < view->count; ++i) {
    const std::uint32_t idx = view->read_uint(i);
    if (idx >= vertex_count) {
      return "index " + std::to_string(i) + " has value " + std::to_string(idx) +
             ", out of range of the vertex count " + std::to_string(vertex_count);
    }
    out[i] = idx;
  }
  return {};
}

}  // namespace

PrimitiveResult convert_primitive(const tinygltf::Model& model, const tinygltf::Primitive& prim, int material) {
  PrimitiveResult r;
  if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
    r.error = "has unsupported mode " + std::to_string(prim.mode) + " (" + mode_name(prim.mode) +
              "); only TRIANGLES (4) is supported";
    return r;
  }
  Attributes attrs;
  r.error = check_attributes(model, prim, attrs);
  if (!r.error.empty()) return r;

  Mesh m;
  m.material = material;
  const std::size_t n = attrs.position.count;
  m.vertices.resize(n);
  std::vector<bool> bad_normal(n, false);
  std::size_t bad_normals = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Vertex& v = m.vertices[i];
    v.position = {attrs.position.read_float(i, 0), attrs.position.read_float(i, 1), attrs.position.read_float(i, 2)};
    if (!finite(v.position)) {
      r.error = "POSITION of vertex " + std::to_string(i) + " is not finite " + vec_str(v.position);
      return r;
    }
    if (attrs.normal) {
      const glm::vec3 nrm(attrs.normal->read_float(i, 0), attrs.normal->read_float(i, 1),
                          attrs.normal->read_float(i, 2));
      if (!finite(nrm)) {
        r.error = "NORMAL of vertex " + std::to_string(i) + " is not finite " + vec_str(nrm);
        return r;
      }
      const float len = glm::length(nrm);
      // Exporters do emit the odd zero normal; repair those rather than reject the file.
      if (len > 1e-8f) {
        v.normal = nrm / len;
      } else {
        bad_normal[i] = true;
        ++bad_normals;
      }
    }
    if (attrs.uv) {
      v.uv = {attrs.uv->read_float(i, 0), attrs.uv->read_float(i, 1)};
      if (!std::isfinite(v.uv.x) || !std::isfinite(v.uv.y)) {
        r.error = "TEXCOORD_0 of vertex " + std::to_string(i) + " is not finite";
        return r;
      }
    }
  }
  r.error = read_indices(model, prim, n, m.indices);
  if (!r.error.empty()) return r;

  if (!attrs.normal) {
    make_flat(m);
  } else if (bad_normals > 0) {
    repair_normals(m, bad_normal);
    r.warning = std::to_string(bad_normals) + " zero-length normal(s) replaced by the average of adjacent faces";
  }
  r.mesh = std::move(m);
  return r;
}

}  // namespace fg::scene::detail
