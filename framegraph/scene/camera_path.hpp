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
    fixed,     ///< "static": the home pose at all times
    orbit,     ///< "rotating": the eye circles the target about world +Y, counter-clockwise seen from above
    strafe,    ///< "translating": eye and target slide together along the camera's right vector
    pan,       ///< "panning": the eye stays; the view turns about world +Y (camera rotation alone)
    dolly,     ///< "dolly": eye and target slide together along the view direction
    combined,  ///< "combined": the orbit and the dolly at once
  };
  std::string name;
  Kind kind = Kind::fixed;
  CameraHome home;
  float angular_speed = 0.0f;      ///< orbit, pan: radians per second
  float amplitude = 0.0f;          ///< strafe, dolly: peak offset, metres (positive = right, or forward)
  float angular_frequency = 0.0f;  ///< strafe, dolly: offset = amplitude * sin(angular_frequency * t)

  /// The pose at `seconds` (any value, negative included; frame f is at f / 60 s).
  CameraPose pose_at(double seconds) const;
  /// The same path `factor` times as fast: its rates (angular speed, angular frequency) scaled,
  /// the amplitudes kept.
  CameraPath at_speed(float factor) const {
    CameraPath p = *this;
    p.angular_speed *= factor;
    p.angular_frequency *= factor;
    return p;
  }
};

/// The path names camera_path() accepts: "static", "rotating", "translating", "panning", "dolly",
/// "combined", "grazing".
std::vector<std::string> camera_path_names();

/// The path `name` fitted to `scene`'s camera home: orbit and pan at 0.25 rad/s; strafe and dolly
/// with an amplitude of a quarter of the eye-target distance at 0.5 rad/s; combined is the orbit
/// and the dolly at once; "grazing" is static, with the eye lowered to just above the scene's
/// lowest point (2 % of its height, at least 5 cm) and looking level, so that reflection rays
/// off the floor graze it. A name of one of the scene's views (Scene::views) is that viewpoint,
/// static. Unknown names and a home whose eye and target coincide are errors in `diags`.
std::optional<CameraPath> camera_path(const std::string& name, const Scene& scene, Diagnostics& diags);

}  // namespace fg::scene
