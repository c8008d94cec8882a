#include "framegraph/scene/scene_data.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace fg::scene {

bool Motion::moves() const {
  switch (kind) {
    case Kind::none:
      return false;
    case Kind::rotation:
      return angular_speed != 0.0f && glm::length(axis) > 0.0f;
    case Kind::sine_translation:
      return angular_frequency != 0.0f && glm::length(amplitude) > 0.0f;
  }
  return false;
}

glm::mat4 Object::model_at(double seconds) const {
  switch (motion.kind) {
    case Motion::Kind::none:
      break;
    case Motion::Kind::rotation: {
      const float len = glm::length(motion.axis);
      // A zero axis cannot be normalised; such an object simply does not turn.
      if (!(len > 0.0f)) break;
      const double angle = static_cast<double>(motion.angular_speed) * seconds;
      return transform * glm::rotate(glm::mat4(1.0f), static_cast<float>(angle), motion.axis / len);
    }
    case Motion::Kind::sine_translation: {
      // Evaluate the argument in double so long runs keep sub-millimetre precision.
      const double arg = static_cast<double>(motion.angular_frequency) * seconds + motion.phase;
      const glm::vec3 offset = motion.amplitude * static_cast<float>(std::sin(arg));
      return glm::translate(glm::mat4(1.0f), offset) * transform;
    }
  }
  return transform;
}

void Aabb::extend(glm::vec3 p) {
  min = glm::min(min, p);
  max = glm::max(max, p);
}

Aabb compute_bounds(const Scene& scene) {
  Aabb box;
  for (const auto& obj : scene.objects) {
    if (obj.mesh < 0 || static_cast<std::size_t>(obj.mesh) >= scene.meshes.size()) continue;
    for (const auto& v : scene.meshes[obj.mesh].vertices) {
      const glm::vec4 w = obj.transform * glm::vec4(v.position, 1.0f);
      box.extend(glm::vec3(w));
    }
  }
  return box;
}

Probe default_probe(const Scene& scene) {
  if (!scene.probes.empty()) return scene.probes.front();
  Probe p;
  p.name = "centre";
  p.box = scene.bounds;
  p.position = scene.bounds.empty() ? glm::vec3(0.0f) : scene.bounds.centre();
  return p;
}

CameraHome camera_home_for(const Aabb& bounds) {
  CameraHome home;
  if (bounds.empty()) return home;
  const glm::vec3 c = bounds.centre();
  const float radius = std::max(0.5f * glm::length(bounds.size()), 1e-3f);
  // 2.5 radii sees the whole bounding sphere through a 45 degree field of view with margin; the
  // eye sits a little above the centre so the view is not exactly edge-on to a ground plane.
  const glm::vec3 dir = glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
  home.eye = c + dir * (2.5f * radius);
  home.target = c;
  return home;
}

}  // namespace fg::scene
