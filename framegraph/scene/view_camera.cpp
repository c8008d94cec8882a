// fg::View to and from the glm cameras (framegraph/scene/view_camera.hpp).
#include "framegraph/scene/view_camera.hpp"

#include <algorithm>

#include <glm/gtc/type_ptr.hpp>

namespace fg::scene {

glm::mat4 to_glm(const Mat4& m) { return glm::make_mat4(m.data()); }

Mat4 from_glm(const glm::mat4& m) {
  Mat4 out;
  const float* p = glm::value_ptr(m);
  std::copy(p, p + 16, out.begin());
  return out;
}

View make_view(const FrameCamera& cur, const FrameCamera& prev) {
  View v;
  v.view = from_glm(cur.view);
  v.proj = from_glm(cur.proj);
  v.prev_view = from_glm(prev.view);
  v.prev_proj = from_glm(prev.proj);
  v.jitter_px = {cur.jitter_px.x, cur.jitter_px.y};
  v.prev_jitter_px = {prev.jitter_px.x, prev.jitter_px.y};
  v.eye = {cur.position.x, cur.position.y, cur.position.z};
  v.prev_eye = {prev.position.x, prev.position.y, prev.position.z};
  v.near = cur.near;
  v.far = cur.far;
  v.size = cur.size;
  return v;  // depth and motion: the internal conventions, which our G-buffer writes
}

ViewCamera view_camera(const View& v, bool prev) {
  ViewCamera c;
  c.view = to_glm(prev ? v.prev_view : v.view);
  c.proj = to_glm(internal_projection(prev ? v.prev_proj : v.proj, v.depth));
  const auto& j = prev ? v.prev_jitter_px : v.jitter_px;
  c.jitter_px = glm::vec2(j[0], j[1]);
  // frame_camera leaves the projection untouched without jitter; translating by 0 is exact too.
  c.proj_jittered = jitter_projection(c.proj, c.jitter_px, v.size);
  c.view_proj = c.proj * c.view;
  c.view_proj_jittered = c.proj_jittered * c.view;
  const auto& e = prev ? v.prev_eye : v.eye;
  c.eye = glm::vec3(e[0], e[1], e[2]);
  return c;
}

}  // namespace fg::scene
