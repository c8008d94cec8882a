#include "framegraph/scene/raycast.hpp"

#include <cmath>
#include <limits>

namespace fg::scene {

SceneGeometry::SceneGeometry(const Scene& scene, double seconds) {
  for (const auto& o : scene.objects) {
    if (o.mesh < 0 || o.mesh >= static_cast<int>(scene.meshes.size())) continue;
    const auto& m = scene.meshes[static_cast<std::size_t>(o.mesh)];
    const glm::mat4 model = o.model_at(seconds);
    Object out;
    for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3)
      for (int k = 0; k < 3; ++k) {
        const glm::vec3 p = glm::vec3(model * glm::vec4(m.vertices[m.indices[i + static_cast<std::size_t>(k)]].position, 1.0f));
        out.triangles.push_back(p);
        out.bounds.extend(p);
      }
    objects_.push_back(std::move(out));
  }
}

namespace {

// The slab test of a ray against a box: whether it enters before t_max.
bool hits_box(const Aabb& b, glm::vec3 o, glm::vec3 inv_dir, float t_max) {
  float lo = 0.0f, hi = t_max;
  for (int a = 0; a < 3; ++a) {
    float t0 = (b.min[a] - 1e-4f - o[a]) * inv_dir[a], t1 = (b.max[a] + 1e-4f - o[a]) * inv_dir[a];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi;
}

}  // namespace

std::optional<SceneGeometry::Hit> SceneGeometry::raycast(glm::vec3 o, glm::vec3 d, float t_min, float t_max) const {
  std::optional<Hit> best;
  const glm::vec3 inv(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
  for (const auto& obj : objects_) {
    if (!hits_box(obj.bounds, o, inv, best ? best->t : t_max)) continue;
    for (std::size_t i = 0; i + 2 < obj.triangles.size(); i += 3) {
      // Moller-Trumbore, in double for a ray grazing a triangle edge.
      const glm::dvec3 a = obj.triangles[i], b = obj.triangles[i + 1], c = obj.triangles[i + 2];
      const glm::dvec3 dd = d, oo = o;
      const glm::dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(dd, e2);
      const double det = glm::dot(e1, pv);
      if (std::abs(det) < 1e-14) continue;
      const double inv_det = 1.0 / det;
      const glm::dvec3 tv = oo - a;
      const double u = glm::dot(tv, pv) * inv_det;
      if (u < 0.0 || u > 1.0) continue;
      const glm::dvec3 qv = glm::cross(tv, e1);
      const double v = glm::dot(dd, qv) * inv_det;
      if (v < 0.0 || u + v > 1.0) continue;
      const double t = glm::dot(e2, qv) * inv_det;
      if (t <= t_min || t >= (best ? best->t : t_max)) continue;
      glm::dvec3 n = glm::normalize(glm::cross(e1, e2));
      if (glm::dot(n, dd) > 0.0) n = -n;
      best = Hit{static_cast<float>(t), glm::vec3(oo + dd * t), glm::vec3(n)};
    }
  }
  return best;
}

glm::vec3 unproject(const glm::mat4& inv_view_proj, glm::ivec2 pixel, float depth, Extent2D size) {
  const glm::vec2 ndc =
      (glm::vec2(pixel) + 0.5f) / glm::vec2(static_cast<float>(size.width), static_cast<float>(size.height)) * 2.0f -
      1.0f;
  const glm::vec4 h = inv_view_proj * glm::vec4(ndc, depth, 1.0f);
  return glm::vec3(h) / h.w;
}

std::vector<std::uint8_t> mirror_floor_mask(const std::vector<float>& main_depth, const FrameCamera& main,
                                            glm::vec4 plane, Extent2D size) {
  const std::size_t n = std::size_t{size.width} * size.height;
  std::vector<std::uint8_t> mask(n, 0);
  if (main_depth.size() < n) return mask;
  const glm::vec3 pn = glm::normalize(glm::vec3(plane));
  const float pd = plane.w / glm::length(glm::vec3(plane));
  const glm::mat4 inv_main = glm::inverse(main.view_proj_jittered);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::size_t i = std::size_t{y} * size.width + x;
      const float d = main_depth[i];
      if (!(d > 0.0f)) continue;
      const glm::vec3 surface = unproject(inv_main, glm::ivec2(static_cast<int>(x), static_cast<int>(y)), d, size);
      // On the plane: within 1 cm (depth precision at 10 m is far finer).
      mask[i] = std::abs(glm::dot(pn, surface) + pd) <= 0.01f;
    }
  return mask;
}

std::vector<std::uint8_t> mirror_mask(const std::vector<float>& main_depth, const FrameCamera& main,
                                      const std::vector<float>& mirror_depth, const FrameCamera& mirrored,
                                      glm::vec4 plane, Extent2D size) {
  const std::size_t n = std::size_t{size.width} * size.height;
  std::vector<std::uint8_t> mask = mirror_floor_mask(main_depth, main, plane, size);
  if (main_depth.size() < n || mirror_depth.size() < n) return std::vector<std::uint8_t>(n, 0);
  const glm::mat4 inv_mirror = glm::inverse(mirrored.view_proj_jittered);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::size_t i = std::size_t{y} * size.width + x;
      if (!mask[i]) continue;
      mask[i] = 0;
      const float dm = mirror_depth[i];
      if (!(dm > 0.0f)) continue;
      // The mirrored render's inverse maps straight back to the reflected point in the world.
      const glm::ivec2 p(static_cast<int>(x), static_cast<int>(y));
      const glm::vec3 reflected = unproject(inv_mirror, p, dm, size);
      const glm::vec3 px = project_to_pixel(main.view_proj_jittered, reflected, size);
      if (!(px.x >= 0.0f && px.y >= 0.0f && px.x < static_cast<float>(size.width) &&
            px.y < static_cast<float>(size.height)))
        continue;
      const std::size_t j = std::size_t(px.y) * size.width + std::size_t(px.x);
      const float seen = linearize_depth(main_depth[j], main.near, main.far);
      const float want = linearize_depth(px.z, main.near, main.far);
      if (std::abs(seen - want) <= 0.02f * want + 0.02f) mask[i] = 1;
    }
  return mask;
}

}  // namespace fg::scene
