#pragma once
// The CPU-side scene the G-buffer pass draws: plain data with no Vulkan in it, so built-in scenes,
// glTF files and tests all produce and inspect the same structures.
//
// Conventions, shared by everything in fg::scene:
// - World space is right-handed with +Y up (glTF's convention); units are metres.
// - Triangles are counter-clockwise seen from their front (outside), as in glTF. With the
//   y-flipping projection of projection.hpp, a Vulkan pipeline culls back faces with
//   VK_FRONT_FACE_COUNTER_CLOCKWISE + VK_CULL_MODE_BACK_BIT.
// - Time is in seconds; frame f of a scripted run is at f / kFrameRate seconds.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace fg::scene {

/// Frames advance at a fixed rate so that scripted runs are reproducible: frame f is at f / 60 s.
inline constexpr double kFrameRate = 60.0;

/// Seconds at which frame `frame` is shown (negative frames are valid: frame -1 precedes frame 0).
inline double frame_time(int frame) { return static_cast<double>(frame) / kFrameRate; }

/// One vertex as the G-buffer pass uploads it: 32 bytes, tightly packed, object space.
struct Vertex {
  glm::vec3 position{0.0f};            ///< offset 0, metres
  glm::vec3 normal{0.0f, 1.0f, 0.0f};  ///< offset 12, unit length
  glm::vec2 uv{0.0f};                  ///< offset 24, glTF convention: (0,0) is the image's top-left texel
};
static_assert(sizeof(Vertex) == 32, "Vertex must stay tightly packed for the vertex buffer layout");
static_assert(offsetof(Vertex, normal) == 12 && offsetof(Vertex, uv) == 24, "Vertex layout changed");

/// Metallic-roughness material (glTF's core model). Texture indices point into Scene::textures;
/// the texture is multiplied by the factor, as glTF specifies.
struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};    ///< linear RGBA factor
  float roughness = 1.0f;        ///< perceptual roughness, 0 = mirror
  float metalness = 0.0f;        ///< 0 dielectric, 1 metal
  int base_color_texture = -1;   ///< sRGB-encoded RGBA8 (sample with an _SRGB format); -1 none
  int metal_rough_texture = -1;  ///< linear RGBA8: G = roughness, B = metalness (glTF layout); -1 none
};

/// One level of a texture's mip chain: RGBA8, rows top to bottom, width * height * 4 bytes.
struct MipLevel {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgba8;
};

/// A decoded texture: RGBA8, rows top to bottom, width * height * 4 bytes, with its mip chains.
struct Texture {
  std::string name;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> rgba8;
  /// Levels 1 to 1x1 of the full mip chain (level 0 is `rgba8`), sized by Vulkan's rule (each level
  /// half the one above, rounded down, at least 1) and box filtered (mip_chain.hpp). One chain per
  /// way a material samples the texture: `srgb_mips` filtered in linear light and re-encoded (base
  /// colour), `linear_mips` filtered as stored (metal-roughness). Empty when no material samples it
  /// that way or the scene was built by hand; the device upload makes a chain it finds missing.
  std::vector<MipLevel> srgb_mips;
  std::vector<MipLevel> linear_mips;
};

/// Triangle list geometry with one material.
struct Mesh {
  std::string name;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;  ///< three per triangle, each < vertices.size()
  int material = 0;                    ///< index into Scene::materials
};

/// How an object moves over time. Kinds that ignore a field leave it at its default.
struct Motion {
  enum class Kind { none, rotation, sine_translation };
  Kind kind = Kind::none;
  glm::vec3 axis{0.0f, 1.0f, 0.0f};  ///< rotation: object-space axis through the object's origin
  float angular_speed = 0.0f;        ///< rotation: radians per second, right-handed about `axis`
  glm::vec3 amplitude{0.0f};         ///< sine_translation: world-space peak offset, metres
  float angular_frequency = 0.0f;    ///< sine_translation: radians per second (2 pi / period)
  float phase = 0.0f;                ///< sine_translation: radians at t = 0

  /// True unless the kind is none or its rate or amplitude makes it stand still.
  bool moves() const;
};

/// One drawn instance of a mesh.
struct Object {
  std::string name;
  int mesh = 0;               ///< index into Scene::meshes
  glm::mat4 transform{1.0f};  ///< object-to-world at rest (t = 0 for the motions above)
  Motion motion;

  /// Object-to-world at `seconds`: rotation is transform * R(axis, speed * t) (spins in place);
  /// sine translation is T(amplitude * sin(frequency * t + phase)) * transform (world offset).
  glm::mat4 model_at(double seconds) const;
};

/// An axis-aligned box; empty when min > max.
struct Aabb {
  glm::vec3 min{1e30f};
  glm::vec3 max{-1e30f};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  glm::vec3 centre() const { return (min + max) * 0.5f; }
  glm::vec3 size() const { return empty() ? glm::vec3(0.0f) : max - min; }
  /// Grows the box to contain `p`.
  void extend(glm::vec3 p);
};

/// A viewpoint the camera paths start from: where the eye is and what it looks at.
struct CameraHome {
  glm::vec3 eye{0.0f, 1.0f, 5.0f};
  glm::vec3 target{0.0f};
};

/// A reflection probe: where a cube map of the lit scene is captured from, and the box its
/// reflections are parallax-corrected against (box projection). An empty box: no correction, the
/// cube map is treated as infinitely far away.
struct Probe {
  std::string name;
  glm::vec3 position{0.0f};  ///< world space, metres; inside `box` when the box is not empty
  Aabb box;                  ///< world space
};

/// Everything the G-buffer and lighting passes need to draw one scene.
struct Scene {
  std::string name;
  std::string source;  ///< the file it was loaded from; empty for a built-in scene
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Object> objects;
  glm::vec3 sun_direction{-0.4f, -1.0f, -0.3f};  ///< unit vector the light travels along, world space
  std::string default_camera_path = "static";    ///< one of camera_path_names()
  CameraHome camera_home;                        ///< where the scripted camera paths start
  /// Named static viewpoints a camera path may name instead of a motion (`--camera portrait`): the
  /// set-ups a measurement needs, such as the room's depth-of-field cases.
  std::vector<std::pair<std::string, CameraHome>> views;
  Aabb bounds;                                   ///< world bounds of all objects at rest (t = 0)
  /// The plane of the scene's flat reflective floor, if it has one: (n, d) with dot(n, x) + d = 0,
  /// n pointing into the scene. The mirror ground truth renders the scene reflected about it.
  std::optional<glm::vec4> mirror_plane;
  /// The scene's reflection probes. Empty: passes that need one use default_probe().
  std::vector<Probe> probes;
};

/// The scene's first probe; for a scene without probes, one at the centre of its bounds, boxed by them.
Probe default_probe(const Scene& scene);

/// World bounds of every object's vertices at its rest transform.
Aabb compute_bounds(const Scene& scene);

/// A viewpoint outside `bounds` that frames the whole box, for scenes that bring no camera.
CameraHome camera_home_for(const Aabb& bounds);

}  // namespace fg::scene
