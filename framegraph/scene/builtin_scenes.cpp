#include "framegraph/scene/builtin_scenes.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "framegraph/scene/mip_chain.hpp"
#include "framegraph/scene/primitives.hpp"

namespace fg::scene {

namespace {

int add_material(Scene& s, std::string name, glm::vec3 color, float roughness, float metalness,
                 int base_color_texture = -1) {
  Material m;
  m.name = std::move(name);
  m.base_color = glm::vec4(color, 1.0f);
  m.roughness = roughness;
  m.metalness = metalness;
  m.base_color_texture = base_color_texture;
  s.materials.push_back(std::move(m));
  return static_cast<int>(s.materials.size()) - 1;
}

Object& add_object(Scene& s, std::string name, Mesh mesh, glm::mat4 transform) {
  mesh.name = name;
  s.meshes.push_back(std::move(mesh));
  Object o;
  o.name = std::move(name);
  o.mesh = static_cast<int>(s.meshes.size()) - 1;
  o.transform = transform;
  s.objects.push_back(std::move(o));
  return s.objects.back();
}

glm::mat4 at(glm::vec3 p, float yaw_radians = 0.0f) {
  return glm::rotate(glm::translate(glm::mat4(1.0f), p), yaw_radians, glm::vec3(0.0f, 1.0f, 0.0f));
}

void finish(Scene& s) {
  s.sun_direction = glm::normalize(s.sun_direction);
  s.bounds = compute_bounds(s);
  generate_mips(s);
}

Scene make_room() {
  Scene s;
  s.name = "room";
  const int floor_mat = add_material(s, "floor_mirror", {0.90f, 0.90f, 0.92f}, 0.02f, 1.0f);
  const int white = add_material(s, "wall_white", {0.80f, 0.80f, 0.78f}, 0.9f, 0.0f);
  const int red = add_material(s, "wall_red", {0.75f, 0.15f, 0.12f}, 0.9f, 0.0f);
  const int green = add_material(s, "wall_green", {0.15f, 0.60f, 0.20f}, 0.9f, 0.0f);
  s.textures.push_back(make_checker_texture(64, 8, {230, 230, 230, 255}, {40, 40, 40, 255}));
  const int glossy_blue = add_material(s, "glossy_blue", {0.10f, 0.25f, 0.80f}, 0.05f, 0.0f);
  const int checker = add_material(s, "checker", {1.0f, 1.0f, 1.0f}, 0.6f, 0.0f, 0);
  const int rough_tan = add_material(s, "rough_tan", {0.70f, 0.55f, 0.35f}, 0.9f, 0.0f);
  const int gold = add_material(s, "gold", {1.00f, 0.78f, 0.34f}, 0.3f, 1.0f);
  const int glossy_red = add_material(s, "glossy_red", {0.80f, 0.10f, 0.10f}, 0.05f, 0.0f);
  const int satin_white = add_material(s, "satin_white", {0.90f, 0.90f, 0.90f}, 0.6f, 0.0f);

  const glm::mat4 id(1.0f);
  constexpr float kHalf = 5.0f;   // the room spans [-5, 5] in x and z
  constexpr float kWallH = 1.5f;  // half height: walls span y in [0, 3]
  const glm::vec3 y(0.0f, kWallH, 0.0f);
  // Walls face inwards: cross(u, v) points into the room.
  add_object(s, "floor", make_quad({0, 0, 0}, {kHalf, 0, 0}, {0, 0, -kHalf}, glm::vec2(5.0f), floor_mat), id);
  add_object(s, "wall_back", make_quad({0, kWallH, -kHalf}, {kHalf, 0, 0}, y, glm::vec2(1.0f), white), id);
  add_object(s, "wall_front", make_quad({0, kWallH, kHalf}, {-kHalf, 0, 0}, y, glm::vec2(1.0f), white), id);
  add_object(s, "wall_left", make_quad({-kHalf, kWallH, 0}, {0, 0, -kHalf}, y, glm::vec2(1.0f), red), id);
  add_object(s, "wall_right", make_quad({kHalf, kWallH, 0}, {0, 0, kHalf}, y, glm::vec2(1.0f), green), id);

  add_object(s, "box_glossy", make_box({0.5f, 0.5f, 0.5f}, glossy_blue), at({-2.2f, 0.5f, -1.2f}, 0.44f));
  add_object(s, "box_checker", make_box({0.4f, 0.8f, 0.4f}, checker), at({2.3f, 0.8f, -1.6f}, -0.3f));
  add_object(s, "box_rough", make_box({0.7f, 0.35f, 0.5f}, rough_tan), at({0.2f, 0.35f, -3.0f}, 0.1f));
  add_object(s, "sphere_gold", make_uv_sphere(0.6f, 48, 24, gold), at({-1.6f, 0.6f, 1.2f}));
  add_object(s, "sphere_glossy", make_uv_sphere(0.45f, 48, 24, glossy_red), at({1.6f, 0.45f, 0.9f}));
  // The one moving object floats 0.15 m above the floor and sweeps x in [-1, 1] along a clear lane.
  Object& moving = add_object(s, "sphere_moving", make_uv_sphere(0.35f, 32, 16, satin_white), at({0.0f, 0.5f, -0.6f}));
  moving.motion.kind = Motion::Kind::sine_translation;
  moving.motion.amplitude = {1.0f, 0.0f, 0.0f};
  moving.motion.angular_frequency = 1.0f;

  s.camera_home = {{0.0f, 1.7f, 4.0f}, {0.0f, 0.8f, 0.0f}};
  // The depth-of-field cases. portrait: the gold sphere 3.4 m away (its silhouette; its front
  // 2.9 m) before the back wall 9-10 m away, for an in-focus object over a blurred background. foreground: the glossy
  // sphere 1.4 m away (its front) over the rough box 6 m away, for a blurred near object over an
  // in-focus background. The focus pull sweeps the focus over the camera home's view.
  s.views = {{"portrait", {{-1.0f, 0.9f, 4.6f}, {-1.6f, 0.6f, 1.2f}}},
             {"foreground", {{2.0f, 0.75f, 2.7f}, {0.2f, 0.5f, -3.0f}}}};
  s.default_camera_path = "static";
  s.mirror_plane = glm::vec4(0.0f, 1.0f, 0.0f, 0.0f);
  // One probe in the middle of the room, at eye height; its box is the room's inside (the walls
  // and the floor; the open top is the same plane at the walls' height).
  Probe probe;
  probe.name = "room";
  probe.position = {0.0f, 1.2f, 0.0f};
  probe.box.min = {-kHalf, 0.0f, -kHalf};
  probe.box.max = {kHalf, 2.0f * kWallH, kHalf};
  s.probes.push_back(probe);
  finish(s);
  return s;
}

Scene make_plane() {
  Scene s;
  s.name = "plane";
  const int grey = add_material(s, "grey", {0.5f, 0.5f, 0.5f}, 0.5f, 0.0f);
  add_object(s, "plane", make_quad({0, 0, 0}, {100, 0, 0}, {0, 0, -100}, glm::vec2(100.0f), grey), glm::mat4(1.0f));
  s.camera_home = {{0.0f, 2.0f, 5.0f}, {0.0f, 0.0f, 0.0f}};
  s.default_camera_path = "static";
  finish(s);
  return s;
}

}  // namespace

std::vector<std::string> builtin_scene_names() { return {"room", "plane"}; }

std::optional<Scene> make_builtin_scene(const std::string& name, Diagnostics& diags) {
  if (name == "room") return make_room();
  if (name == "plane") return make_plane();
  std::string list;
  for (const auto& n : builtin_scene_names()) list += (list.empty() ? "'" : ", '") + n + "'";
  // The message already lists every name, so the hint only carries a close match, if any.
  const bool close = !nearest_names(name, builtin_scene_names()).empty();
  diags.error({}, "unknown built-in scene '" + name + "'; valid scenes: " + list,
              close ? suggest(name, builtin_scene_names(), "scenes") : std::string());
  return std::nullopt;
}

std::vector<std::string> scene_option_names() {
  return {"floor_roughness", "min_roughness", "moving_objects", "mirror_floor", "scale"};
}

bool parse_scene_option(const std::string& text, SceneOptions& opts, Diagnostics& diags) {
  const auto eq = text.find('=');
  const std::string key = text.substr(0, eq), value = eq == std::string::npos ? "" : text.substr(eq + 1);
  if (eq == std::string::npos || key.empty() || value.empty()) {
    diags.error({}, "--scene-option takes KEY=VALUE, got '" + text + "'", "for example floor_roughness=0.3");
    return false;
  }
  if (key == "moving_objects" || key == "mirror_floor") {
    if (value != "true" && value != "false") {
      diags.error({}, "scene option " + key + " takes true or false, got '" + value + "'", "");
      return false;
    }
    (key == "moving_objects" ? opts.moving_objects : opts.mirror_floor) = value == "true";
    return true;
  }
  if (key == "floor_roughness" || key == "min_roughness") {
    char* end = nullptr;
    const float x = std::strtof(value.c_str(), &end);
    if (end != value.c_str() + value.size() || !(x >= 0.0f && x <= 1.0f)) {
      diags.error({}, "scene option " + key + " takes a number in [0, 1], got '" + value + "'", "");
      return false;
    }
    (key == "floor_roughness" ? opts.floor_roughness : opts.min_roughness) = x;
    return true;
  }
  if (key == "scale") {
    char* end = nullptr;
    const float x = std::strtof(value.c_str(), &end);
    if (end != value.c_str() + value.size() || !(x > 0.0f) || !std::isfinite(x)) {
      diags.error({}, "scene option scale takes a positive number, got '" + value + "'",
                  "0.001 for a model in millimetres");
      return false;
    }
    opts.scale = x;
    return true;
  }
  diags.error({}, "unknown scene option '" + key + "'", suggest(key, scene_option_names(), "options"));
  return false;
}

void scale_scene(Scene& scene, float factor) {
  const glm::mat4 m = glm::scale(glm::mat4(1.0f), glm::vec3(factor));
  for (auto& o : scene.objects) {
    o.transform = m * o.transform;
    o.motion.amplitude *= factor;  // world-space offsets; a rotation spins in place at any size
  }
  auto scale_box = [&](Aabb& b) {
    if (!b.empty()) b.min *= factor, b.max *= factor;
  };
  scale_box(scene.bounds);
  scene.camera_home.eye *= factor;
  scene.camera_home.target *= factor;
  for (auto& [name, home] : scene.views) home.eye *= factor, home.target *= factor;
  for (auto& p : scene.probes) {
    p.position *= factor;
    scale_box(p.box);
  }
  if (scene.mirror_plane) scene.mirror_plane->w *= factor;  // dot(n, s x) + s d = s (dot(n, x) + d)
}

bool add_mirror_floor(Scene& scene, Diagnostics& diags) {
  if (scene.mirror_plane) {
    diags.error({}, "scene '" + scene.name + "' has a mirror floor already; the option mirror_floor adds one",
                "leave mirror_floor out for this scene");
    return false;
  }
  if (scene.bounds.empty()) {
    diags.error({}, "scene '" + scene.name + "' has no bounds to put a mirror floor under", "");
    return false;
  }
  const Aabb model = scene.bounds;
  const glm::vec3 c = model.centre(), half = model.size() * 0.5f;
  const float reach = kMirrorFloorScale * std::max({half.x, half.z, 2.0f * half.y, 1e-3f});
  const int mat = add_material(scene, "floor_mirror", {0.90f, 0.90f, 0.92f}, 0.02f, 1.0f);
  const glm::vec3 centre(c.x, model.min.y, c.z);
  add_object(scene, "floor", make_quad(centre, {reach, 0, 0}, {0, 0, -reach}, glm::vec2(1.0f), mat), glm::mat4(1.0f));
  scene.mirror_plane = glm::vec4(0.0f, 1.0f, 0.0f, -model.min.y);
  scene.bounds = compute_bounds(scene);
  Probe probe;
  probe.name = "mirror_floor";
  // An open scene: what the floor reflects around the model is the sky. The box is the floor's,
  // open above as far as the floor reaches (a lid at the model's top would project the sky onto
  // the horizon), and the probe hangs above the model, half its height over its top, where every
  // upward direction sees the sky; what the floor reflects of the model itself is SSR's. (A probe
  // beside the model sees it behind every ray that passes over it: 19 dB over the 2CylinderEngine's
  // whole floor, against 29.7 dB from above.)
  probe.box = scene.bounds;
  probe.box.max.y = std::max(probe.box.max.y, model.min.y + reach);
  probe.position = glm::vec3(c.x, model.max.y + half.y, c.z);
  scene.probes = {probe};
  return true;
}

bool apply_scene_options(Scene& scene, const SceneOptions& opts, Diagnostics& diags) {
  if (opts.scale) scale_scene(scene, *opts.scale);
  if (opts.mirror_floor && !add_mirror_floor(scene, diags)) return false;
  if (opts.floor_roughness) {
    bool found = false;
    for (auto& m : scene.materials)
      if (m.name.rfind("floor", 0) == 0) {
        m.roughness = *opts.floor_roughness;
        found = true;
      }
    if (!found) {
      diags.error({}, "scene '" + scene.name + "' has no floor material for the option floor_roughness",
                  "the room has one; for other scenes use min_roughness");
      return false;
    }
  }
  if (opts.min_roughness)
    for (auto& m : scene.materials) m.roughness = std::max(m.roughness, *opts.min_roughness);
  if (!opts.moving_objects)
    for (auto& o : scene.objects) o.motion = Motion{};
  return true;
}

std::optional<double> smoothest_roughness(const Scene& scene) {
  std::optional<double> best;
  for (const auto& o : scene.objects) {
    if (o.mesh < 0 || o.mesh >= static_cast<int>(scene.meshes.size())) continue;
    const int mi = scene.meshes[static_cast<std::size_t>(o.mesh)].material;
    const Material m = mi >= 0 && mi < static_cast<int>(scene.materials.size())
                           ? scene.materials[static_cast<std::size_t>(mi)]
                           : Material{};
    double r = m.roughness;
    if (m.metal_rough_texture >= 0 && m.metal_rough_texture < static_cast<int>(scene.textures.size())) {
      const auto& t = scene.textures[static_cast<std::size_t>(m.metal_rough_texture)];
      std::uint8_t g = 255;
      for (std::size_t i = 1; i < t.rgba8.size(); i += 4) g = std::min(g, t.rgba8[i]);
      r *= g / 255.0;
    }
    if (!best || r < *best) best = r;
  }
  return best;
}

}  // namespace fg::scene
