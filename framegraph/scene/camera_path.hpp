#pragma once
// Scripted camera paths: named, deterministic functions of time, so that a TAA or SSR run renders
// the same frames on every machine and tests can recompute any frame's camera on the CPU.

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// Where the camera is at one instant. World space; `up` is only a hint (it need not be
/// orthogonal to the view direction, only not parallel to it).
struct CameraPose {
  glm::vec3 position{0.0f, 1.0f, 5.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
};

/// A named scripted path: the scene's camera home, moved by one of three motions.
struct CameraPath {
  enum class Kind {
    fixed,   ///< "static": the home pose at all times
    orbit,   ///< "rotating": the eye circles the target about world +Y, counter-clockwise seen from above
    strafe,  ///< "translating": eye and target slide together along the camera's right vector
  };
  std::string name;
  Kind kind = Kind::fixed;
  CameraHome home;
  float angular_speed = 0.0f;      ///< orbit: radians per second
  float amplitude = 0.0f;          ///< strafe: peak sideways offset, metres (positive = to the right)
  float angular_frequency = 0.0f;  ///< strafe: offset = amplitude * sin(angular_frequency * t)

  /// The pose at `seconds` (any value, negative included; frame f is at f / 60 s).
  CameraPose pose_at(double seconds) const;
};

/// The path names camera_path() accepts: "static", "rotating", "translating".
std::vector<std::string> camera_path_names();

/// The path `name` fitted to `scene`'s camera home: orbit at 0.25 rad/s; strafe with an amplitude
/// of a quarter of the eye-target distance at 0.5 rad/s. Unknown names and a home whose eye and
/// target coincide are errors in `diags`.
std::optional<CameraPath> camera_path(const std::string& name, const Scene& scene, Diagnostics& diags);

}  // namespace fg::scene
