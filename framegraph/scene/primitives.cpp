#include "framegraph/scene/primitives.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>

namespace fg::scene {

namespace {

// Appends the quad c +- u +- v with corners ordered so (0,1,2) and (0,2,3) wind counter-clockwise
// seen from the side cross(u, v) points to.
void append_quad(Mesh& m, glm::vec3 c, glm::vec3 u, glm::vec3 v, glm::vec3 n, glm::vec2 uv_repeat) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  const glm::vec2 st[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const auto& s : st) {
    Vertex vert;
    vert.position = c + s.x * u + s.y * v;
    vert.normal = n;
    // glTF uv has v pointing down the image, so the top edge (s.y = +1) gets v = 0.
    vert.uv = glm::vec2((s.x + 1.0f) * 0.5f, (1.0f - s.y) * 0.5f) * uv_repeat;
    m.vertices.push_back(vert);
  }
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}

}  // namespace

Mesh make_box(glm::vec3 half_extents, int material) {
  Mesh m;
  m.name = "box";
  m.material = material;
  // Each face: outward normal n and in-plane axis u; v = cross(n, u) makes cross(u, v) = n.
  const glm::vec3 faces[6][2] = {
      {{1, 0, 0}, {0, 0, -1}}, {{-1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {1, 0, 0}},
      {{0, -1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}},  {{0, 0, -1}, {-1, 0, 0}},
  };
  for (const auto& f : faces) {
    const glm::vec3 n = f[0];
    const glm::vec3 u = f[1];
    const glm::vec3 v = glm::cross(n, u);
    append_quad(m, n * half_extents, u * half_extents, v * half_extents, n, glm::vec2(1.0f));
  }
  return m;
}

Mesh make_uv_sphere(float radius, int slices, int stacks, int material) {
  slices = std::max(slices, 3);
  stacks = std::max(stacks, 2);
  Mesh m;
  m.name = "sphere";
  m.material = material;
  const float pi = glm::pi<float>();
  for (int i = 0; i <= stacks; ++i) {
    const float theta = pi * static_cast<float>(i) / static_cast<float>(stacks);
    for (int j = 0; j <= slices; ++j) {
      const float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(slices);
      // phi = 0 faces +Z and grows towards +X, which with v growing downwards keeps the winding
      // below counter-clockwise from outside.
      glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      if (i == 0 || i == stacks) n = glm::vec3(0.0f, i == 0 ? 1.0f : -1.0f, 0.0f);  // exact poles
      Vertex v;
      v.position = n * radius;
      v.normal = glm::normalize(n);
      v.uv = {static_cast<float>(j) / static_cast<float>(slices), static_cast<float>(i) / static_cast<float>(stacks)};
      m.vertices.push_back(v);
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = static_cast<std::uint32_t>(i) * row + static_cast<std::uint32_t>(j);
      const std::uint32_t b = a + row, c = a + row + 1, d = a + 1;
      // At the poles one of the two triangles collapses to a line; leave it out.
      if (i != stacks - 1) m.indices.insert(m.indices.end(), {a, b, c});
      if (i != 0) m.indices.insert(m.indices.end(), {a, c, d});
    }
  }
  return m;
}

Mesh make_quad(glm::vec3 centre, glm::vec3 u, glm::vec3 v, glm::vec2 uv_repeat, int material) {
  Mesh m;
  m.name = "quad";
  m.material = material;
  const glm::vec3 c = glm::cross(u, v);
  const float len = glm::length(c);
  append_quad(m, centre, u, v, len > 0.0f ? c / len : glm::vec3(0.0f, 1.0f, 0.0f), uv_repeat);
  return m;
}

Texture make_checker_texture(std::uint32_t size, std::uint32_t cells, glm::u8vec4 a, glm::u8vec4 b) {
  Texture t;
  t.name = "checker";
  size = std::max<std::uint32_t>(size, 1);
  cells = std::clamp<std::uint32_t>(cells, 1, size);
  t.width = t.height = size;
  t.rgba8.resize(static_cast<std::size_t>(size) * size * 4);
  for (std::uint32_t y = 0; y < size; ++y) {
    for (std::uint32_t x = 0; x < size; ++x) {
      const bool odd = ((x * cells / size) + (y * cells / size)) % 2 == 1;
      const glm::u8vec4 c = odd ? b : a;
      std::uint8_t* p = &t.rgba8[(static_cast<std::size_t>(y) * size + x) * 4];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
      p[3] = c.a;
    }
  }
  return t;
}

}  // namespace fg::scene
