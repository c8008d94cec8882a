#include "framegraph/scene/projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

namespace fg::scene {

namespace {

constexpr float kMinNear = 1e-4f;

float nan_f() { return std::numeric_limits<float>::quiet_NaN(); }

// Clamps near/far to values that keep the projection finite and non-degenerate.
void sanitise_planes(float& near, float& far) {
  if (!(near > 0.0f) || !std::isfinite(near)) near = kMinNear;
  if (std::isinf(far) && far > 0.0f) return;
  if (!(far > near)) far = near * 2.0f;
}

}  // namespace

glm::mat4 reverse_z_perspective(float fov_y_radians, float aspect, float near, float far) {
  sanitise_planes(near, far);
  const float fov = std::clamp(std::isfinite(fov_y_radians) ? fov_y_radians : 1.0f, 1e-4f, 3.14f);
  if (!(aspect > 0.0f) || !std::isfinite(aspect)) aspect = 1.0f;
  const float f = 1.0f / std::tan(0.5f * fov);
  // clip.z = a * z_view + b, clip.w = -z_view, so NDC depth = -a + b / d with d = -z_view;
  // depth 1 at d = near and 0 at d = far gives a = near / (far - near), b = near * far / (far - near),
  // and the limit far -> infinity gives a = 0, b = near.
  float a = 0.0f;
  float b = near;
  if (std::isfinite(far)) {
    a = near / (far - near);
    b = near * far / (far - near);
  }
  glm::mat4 m(0.0f);  // glm is column-major: m[column][row]
  m[0][0] = f / aspect;
  m[1][1] = -f;  // Vulkan NDC y points down
  m[2][2] = a;
  m[2][3] = -1.0f;
  m[3][2] = b;
  return m;
}

float halton(int index, int base) {
  if (index < 1 || base < 2) return 0.0f;
  double f = 1.0;
  double r = 0.0;
  int i = index;
  while (i > 0) {
    f /= base;
    r += f * (i % base);
    i /= base;
  }
  return static_cast<float>(r);
}

glm::vec2 halton_jitter(int frame, int phases) {
  const int p = std::max(phases, 1);
  const int i = ((frame % p) + p) % p + 1;
  return {halton(i, 2) - 0.5f, halton(i, 3) - 0.5f};
}

glm::mat4 jitter_projection(const glm::mat4& proj, glm::vec2 jitter_px, Extent2D size) {
  // pixel = (ndc + 1) / 2 * size, so a pixel offset is an NDC offset of 2 * px / size; applying it
  // after the projection (scaled by w, which translate() does) moves every point by exactly jitter_px.
  const float w = static_cast<float>(std::max<std::uint32_t>(size.width, 1));
  const float h = static_cast<float>(std::max<std::uint32_t>(size.height, 1));
  const glm::vec3 ndc_offset(2.0f * jitter_px.x / w, 2.0f * jitter_px.y / h, 0.0f);
  return glm::translate(glm::mat4(1.0f), ndc_offset) * proj;
}

FrameCamera frame_camera(const CameraPath& path, int frame, Extent2D size, float fov_y_radians, float near, float far,
                         bool jitter, int jitter_phases, float aspect_override) {
  sanitise_planes(near, far);
  FrameCamera cam;
  cam.frame = frame;
  cam.seconds = frame_time(frame);
  cam.size = size;
  cam.near = near;
  cam.far = far;
  const CameraPose pose = path.pose_at(cam.seconds);
  cam.position = pose.position;
  cam.view = glm::lookAtRH(pose.position, pose.target, pose.up);
  const float aspect = aspect_override > 0 ? aspect_override
                       : size.height > 0  ? static_cast<float>(size.width) / static_cast<float>(size.height)
                                          : 1.0f;
  cam.proj = reverse_z_perspective(fov_y_radians, aspect, near, far);
  cam.view_proj = cam.proj * cam.view;
  cam.jitter_px = jitter ? halton_jitter(frame, jitter_phases) : glm::vec2(0.0f);
  cam.proj_jittered = jitter ? jitter_projection(cam.proj, cam.jitter_px, size) : cam.proj;
  cam.view_proj_jittered = cam.proj_jittered * cam.view;
  return cam;
}

void apply_lens_offset(FrameCamera& cam, glm::vec2 offset, float focus) {
  const glm::mat4 view = glm::translate(glm::mat4(1.0f), glm::vec3(-offset, 0.0f)) * cam.view;
  // A point of the focal plane must land where the unmoved camera puts it: the difference is a
  // constant screen shift over that plane (it is parallel to the lens), applied after proj.
  const glm::vec3 focal_point = glm::vec3(glm::inverse(cam.view) * glm::vec4(0.0f, 0.0f, -focus, 1.0f));
  const glm::vec3 before = project_to_pixel(cam.proj * cam.view, focal_point, cam.size);
  const glm::vec3 after = project_to_pixel(cam.proj * view, focal_point, cam.size);
  cam.proj = jitter_projection(cam.proj, glm::vec2(before) - glm::vec2(after), cam.size);
  cam.proj_jittered = jitter_projection(cam.proj, cam.jitter_px, cam.size);
  cam.view = view;
  cam.position = glm::vec3(glm::inverse(view)[3]);
}

glm::vec3 project_to_pixel(const glm::mat4& view_proj, glm::vec3 world, Extent2D size) {
  const glm::vec4 clip = view_proj * glm::vec4(world, 1.0f);
  if (!(clip.w > 0.0f)) return glm::vec3(nan_f());
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return {(ndc.x + 1.0f) * 0.5f * static_cast<float>(size.width),
          (ndc.y + 1.0f) * 0.5f * static_cast<float>(size.height), ndc.z};
}

glm::mat4 reflection_matrix(glm::vec4 plane) {
  const glm::vec3 n = glm::normalize(glm::vec3(plane));
  const float d = plane.w / glm::length(glm::vec3(plane));
  glm::mat4 r(1.0f);
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) r[c][row] -= 2.0f * n[row] * n[c];
  for (int row = 0; row < 3; ++row) r[3][row] = -2.0f * d * n[row];
  return r;
}

float linearize_depth(float reverse_z, float near, float far) {
  sanitise_planes(near, far);
  if (std::isinf(far)) {
    return reverse_z > 0.0f ? near / reverse_z : std::numeric_limits<float>::infinity();
  }
  // Inverse of depth = near * (far - d) / (d * (far - near)); the denominator is >= near for depths
  // in [0, 1] and only the clamp keeps out-of-range inputs from dividing by zero.
  const float denom = reverse_z * (far - near) + near;
  return near * far / std::max(denom, near * 1e-7f);
}

glm::vec2 motion_px(const glm::mat4& prev_view_proj, const glm::mat4& prev_model, const glm::mat4& cur_view_proj,
                    const glm::mat4& cur_model, glm::vec3 object_pos, Extent2D size) {
  const glm::vec3 prev_world = glm::vec3(prev_model * glm::vec4(object_pos, 1.0f));
  const glm::vec3 cur_world = glm::vec3(cur_model * glm::vec4(object_pos, 1.0f));
  const glm::vec3 prev = project_to_pixel(prev_view_proj, prev_world, size);
  const glm::vec3 cur = project_to_pixel(cur_view_proj, cur_world, size);
  return glm::vec2(prev) - glm::vec2(cur);
}

glm::vec2 motion_px(const FrameCamera& prev, const FrameCamera& cur, const Object& object, glm::vec3 object_pos,
                    bool object_motion) {
  const glm::mat4 cur_model = object.model_at(cur.seconds);
  const glm::mat4 prev_model = object_motion ? object.model_at(prev.seconds) : cur_model;
  return motion_px(prev.view_proj, prev_model, cur.view_proj, cur_model, object_pos, cur.size);
}

glm::vec3 view_space_normal(const glm::mat4& view, const glm::mat4& model, glm::vec3 n) {
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(view * model)));
  const glm::vec3 v = normal_matrix * n;
  const float len = glm::length(v);
  return len > 0.0f ? v / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace fg::scene
