#pragma once
// CPU ground truth for screen-space reflections: exact ray casts against a scene's triangles,
// and the mask of pixels a planar mirror reference is ground truth for.

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "framegraph/scene/projection.hpp"
#include "framegraph/scene/scene_data.hpp"

namespace fg::scene {

/// A scene's triangles in world space at one time, with per-object bounds to skip most of them.
class SceneGeometry {
 public:
  SceneGeometry(const Scene& scene, double seconds);

  /// The nearest hit of the ray origin + t * dir (dir unit) with t in (t_min, t_max).
  struct Hit {
    float t = 0;
    glm::vec3 point{0.0f};
    glm::vec3 normal{0.0f};  ///< the triangle's geometric normal, facing the ray
  };
  std::optional<Hit> raycast(glm::vec3 origin, glm::vec3 dir, float t_min, float t_max) const;

 private:
  struct Object {
    Aabb bounds;
    std::vector<glm::vec3> triangles;  // three per triangle
  };
  std::vector<Object> objects_;
};

/// The world point a texel of a reverse-Z depth buffer shows: its centre (`pixel` + 0.5) and depth
/// through the inverse of the view-projection it was drawn with.
glm::vec3 unproject(const glm::mat4& inv_view_proj, glm::ivec2 pixel, float depth, Extent2D size);

/// Every pixel a planar-mirror reference is ground truth for: those of the main view (depth
/// `main_depth`, drawn with `main`) that lie on the mirror `plane` (within 1 cm), whatever their
/// reflection shows: a point on screen or off it (behind the camera, above the view), or the sky.
/// The whole floor in view; mirror_mask is the part of it SSR can find.
std::vector<std::uint8_t> mirror_floor_mask(const std::vector<float>& main_depth, const FrameCamera& main,
                                            glm::vec4 plane, Extent2D size);

/// The present mask: the pixels of mirror_floor_mask whose reflected point (the mirrored render's
/// depth `mirror_depth`, drawn with `mirrored`) is not sky, is on screen in the main view, and is
/// visible there (not hidden behind something nearer): what SSR can find.
std::vector<std::uint8_t> mirror_mask(const std::vector<float>& main_depth, const FrameCamera& main,
                                      const std::vector<float>& mirror_depth, const FrameCamera& mirrored,
                                      glm::vec4 plane, Extent2D size);

}  // namespace fg::scene
