#include "framegraph/scene/camera_path.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "framegraph/core/text.hpp"

namespace fg::scene {

namespace {

constexpr float kOrbitSpeed = 0.25f;      // rad/s: ~4 mm per frame at 1 m, a few pixels at 1080p
constexpr float kStrafeFraction = 0.25f;  // of the eye-target distance
constexpr float kStrafeFrequency = 0.5f;  // rad/s: a 12.6 s period

// The camera's right vector; falls back to world X when looking straight up or down, where
// cross(forward, up) vanishes.
glm::vec3 right_of(const CameraHome& home) {
  const glm::vec3 forward = home.target - home.eye;
  glm::vec3 r = glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f));
  const float len = glm::length(r);
  return len > 1e-6f * glm::length(forward) ? r / len : glm::vec3(1.0f, 0.0f, 0.0f);
}

// An up hint that is not parallel to the view direction, so lookAt stays well defined.
glm::vec3 up_for(glm::vec3 position, glm::vec3 target) {
  const glm::vec3 f = target - position;
  const float len = glm::length(f);
  if (len > 0.0f && std::abs(f.y) > 0.999f * len) return {0.0f, 0.0f, -1.0f};
  return {0.0f, 1.0f, 0.0f};
}

}  // namespace

CameraPose CameraPath::pose_at(double seconds) const {
  CameraPose pose;
  pose.position = home.eye;
  pose.target = home.target;
  switch (kind) {
    case Kind::fixed:
      break;
    case Kind::orbit: {
      const float angle = static_cast<float>(static_cast<double>(angular_speed) * seconds);
      const glm::mat4 r = glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0.0f, 1.0f, 0.0f));
      pose.position = home.target + glm::vec3(r * glm::vec4(home.eye - home.target, 0.0f));
      break;
    }
    case Kind::strafe: {
      const float s = static_cast<float>(std::sin(static_cast<double>(angular_frequency) * seconds));
      const glm::vec3 offset = right_of(home) * (amplitude * s);
      pose.position += offset;
      pose.target += offset;
      break;
    }
    case Kind::pan: {
      const float angle = static_cast<float>(static_cast<double>(angular_speed) * seconds);
      const glm::mat4 r = glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0.0f, 1.0f, 0.0f));
      pose.target = home.eye + glm::vec3(r * glm::vec4(home.target - home.eye, 0.0f));
      break;
    }
    case Kind::dolly:
    case Kind::combined: {
      if (kind == Kind::combined) {
        const float angle = static_cast<float>(static_cast<double>(angular_speed) * seconds);
        const glm::mat4 r = glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0.0f, 1.0f, 0.0f));
        pose.position = home.target + glm::vec3(r * glm::vec4(home.eye - home.target, 0.0f));
      }
      const float s = static_cast<float>(std::sin(static_cast<double>(angular_frequency) * seconds));
      const glm::vec3 forward = glm::normalize(pose.target - pose.position);
      const glm::vec3 offset = forward * (amplitude * s);
      pose.position += offset;
      pose.target += offset;
      break;
    }
  }
  pose.up = up_for(pose.position, pose.target);
  return pose;
}

std::vector<std::string> camera_path_names() {
  return {"static", "rotating", "translating", "panning", "dolly", "combined", "grazing"};
}

std::optional<CameraPath> camera_path(const std::string& name, const Scene& scene, Diagnostics& diags) {
  CameraPath path;
  path.name = name;
  path.home = scene.camera_home;
  if (name == "static") {
    path.kind = CameraPath::Kind::fixed;
  } else if (name == "rotating") {
    path.kind = CameraPath::Kind::orbit;
    path.angular_speed = kOrbitSpeed;
  } else if (name == "translating" || name == "dolly") {
    path.kind = name == "dolly" ? CameraPath::Kind::dolly : CameraPath::Kind::strafe;
    path.amplitude = kStrafeFraction * glm::length(path.home.target - path.home.eye);
    path.angular_frequency = kStrafeFrequency;
  } else if (name == "panning") {
    path.kind = CameraPath::Kind::pan;
    path.angular_speed = kOrbitSpeed;
  } else if (name == "combined") {
    path.kind = CameraPath::Kind::combined;
    path.angular_speed = kOrbitSpeed;
    path.amplitude = kStrafeFraction * glm::length(path.home.target - path.home.eye);
    path.angular_frequency = kStrafeFrequency;
  } else if (name == "grazing") {
    path.kind = CameraPath::Kind::fixed;
    const Aabb& b = scene.bounds;
    const float floor = b.empty() ? path.home.eye.y - 1.0f : b.min.y;
    const float height = std::max(0.02f * (b.empty() ? 0.0f : b.size().y), 0.05f);
    path.home.eye.y = floor + height;
    path.home.target.y = path.home.eye.y;
  } else if (const auto view = std::find_if(scene.views.begin(), scene.views.end(),
                                             [&](const auto& v) { return v.first == name; });
             view != scene.views.end()) {
    path.kind = CameraPath::Kind::fixed;
    path.home = view->second;
  } else {
    std::vector<std::string> names = camera_path_names();
    for (const auto& v : scene.views) names.push_back(v.first);
    std::string views;
    for (const auto& v : scene.views) views += (views.empty() ? "" : ", ") + v.first;
    diags.error({}, "unknown camera path " + quote(name) +
                        (views.empty() ? "" : " (scene '" + scene.name + "' also has the views " + views + ")"),
                suggest(name, names, "camera paths"));
    return std::nullopt;
  }
  const glm::vec3 d = path.home.target - path.home.eye;
  if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || glm::length(d) < 1e-6f) {
    diags.error({scene.source, 0, 0},
                "scene '" + scene.name + "' has a camera home whose eye and target coincide or are not finite",
                "place the camera home's eye away from its target");
    return std::nullopt;
  }
  return path;
}

}  // namespace fg::scene
