#pragma once
// A CPU implementation of reflect.reproject (shaders/reproject/reproject.comp and
// reproject_methods.glsl), line for line, for comparing the pass with on random inputs.

#include <glm/glm.hpp>

#include <cmath>
#include <vector>

#include "shaders/reproject/reproject_interface.h"

namespace fg::test::reproject {

/// Every input of the pass, texel by texel (row-major; hits layer after layer).
struct Images {
  int w = 0, h = 0, rays = 1;
  std::vector<glm::vec4> hit;      ///< w * h * rays: uv, confidence, length
  std::vector<glm::vec4> color;    ///< w * h
  std::vector<float> depth;        ///< w * h, reverse-Z
  std::vector<glm::vec4> normal;   ///< w * h, view space + roughness
  std::vector<glm::vec2> motion;   ///< w * h, pixels
  std::vector<glm::vec4> history;  ///< w * h, premultiplied
  std::vector<float> depth_history;
};

struct Result {
  std::vector<glm::vec4> reflection;
  std::vector<glm::vec4> vector;  ///< rg: vector, b: 1 when the method held
};

class Reference {
 public:
  Reference(const Images& im, const gpu::ReprojectUniforms& u) : im_(im), u_(u) {}

  Result run() const {
    Result r;
    for (int y = 0; y < im_.h; ++y)
      for (int x = 0; x < im_.w; ++x) {
        glm::vec4 v;
        r.reflection.push_back(pixel({x, y}, v));
        r.vector.push_back(v);
      }
    return r;
  }

 private:
  glm::ivec2 size() const { return {im_.w, im_.h}; }
  std::size_t at(glm::ivec2 p) const { return static_cast<std::size_t>(p.y) * im_.w + p.x; }
  glm::ivec2 clamp_px(glm::ivec2 p) const { return glm::clamp(p, glm::ivec2(0), size() - 1); }
  static bool finite(glm::vec4 v) {
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(v[i])) return false;
    return true;
  }

  glm::vec3 world_at(const glm::mat4& inv_vp, glm::vec2 pixel, float depth) const {
    const glm::vec2 ndc = pixel * glm::vec2(u_.size.z, u_.size.w) * 2.0f - 1.0f;
    const glm::vec4 h = inv_vp * glm::vec4(ndc, depth, 1.0f);
    return glm::vec3(h) / h.w;
  }
  bool prev_pixel(glm::vec4 x, glm::vec2& px) const {
    const glm::vec4 c = u_.prev_view_proj * x;
    px = glm::vec2(0.0f);
    if (c.w <= 1e-6f) return false;
    px = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(u_.size);
    return true;
  }
  glm::vec2 unjittered(glm::ivec2 p) const { return glm::vec2(p) + 0.5f - glm::vec2(u_.jitter); }
  bool inside(glm::vec2 px) const { return px.x >= 0 && px.y >= 0 && px.x < u_.size.x && px.y < u_.size.y; }
  glm::vec2 motion_at(glm::ivec2 t) const { return im_.motion[at(clamp_px(t))]; }
  glm::vec4 hit(glm::ivec2 p, int r) const { return im_.hit[static_cast<std::size_t>(r) * im_.w * im_.h + at(p)]; }
  glm::ivec2 hit_pixel(glm::vec4 h) const {
    return clamp_px(glm::ivec2(glm::floor(glm::vec2(h) * glm::vec2(u_.size))));
  }

  glm::vec4 resolve(glm::ivec2 q) const {
    glm::vec4 sum(0.0f);
    for (int r = 0; r < im_.rays; ++r) {
      const glm::vec4 h = hit(q, r);
      if (!(h.z > 0.0f)) continue;
      glm::vec3 c = glm::vec3(im_.color[at(hit_pixel(h))]);
      if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) c = glm::vec3(0.0f);
      const float w = std::min(h.z, 1.0f);
      sum += glm::vec4(c * w, w);
    }
    return sum / static_cast<float>(std::max(im_.rays, 1));
  }

  float depth_history_at(glm::vec2 pixel) const {
    const glm::vec2 t = pixel - 0.5f;
    const glm::ivec2 i(glm::floor(t));
    const glm::vec2 f = t - glm::vec2(i);
    const float d00 = im_.depth_history[at(clamp_px(i))], d10 = im_.depth_history[at(clamp_px(i + glm::ivec2(1, 0)))];
    const float d01 = im_.depth_history[at(clamp_px(i + glm::ivec2(0, 1)))];
    const float d11 = im_.depth_history[at(clamp_px(i + glm::ivec2(1, 1)))];
    const float lo = std::min(std::min(d00, d10), std::min(d01, d11)), hi = std::max(std::max(d00, d10), std::max(d01, d11));
    if (!(lo > 0.0f)) return 0.0f;
    if (hi > lo * 1.05f) return im_.depth_history[at(clamp_px(glm::ivec2(glm::floor(pixel))))];
    return glm::mix(glm::mix(d00, d10, f.x), glm::mix(d01, d11, f.x), f.y);
  }

  bool depth_history_vector(glm::ivec2 p, glm::vec2 hit, glm::ivec2 hp, glm::vec3 v0, glm::vec3 n1,
                            glm::vec2& v) const {
    v = glm::vec2(0.0f);
    if ((u_.modes.w & gpu::kReprojectDepthHistoryValid) == 0) return false;
    const glm::vec2 here = unjittered(p);
    const glm::vec2 inc_prev = here + motion_at(p);
    const glm::vec2 hit_prev = hit - glm::vec2(u_.jitter) + motion_at(hp);
    if (!inside(inc_prev) || !inside(hit_prev)) return false;
    const glm::vec2 prev_jitter(u_.jitter.z, u_.jitter.w);
    const float di = depth_history_at(inc_prev + prev_jitter), dh = depth_history_at(hit_prev + prev_jitter);
    if (!(di > 0.0f) || !(dh > 0.0f)) return false;
    const glm::vec3 v1 = world_at(u_.prev_inv_view_proj, inc_prev, di);
    const glm::vec3 p1 = world_at(u_.prev_inv_view_proj, hit_prev, dh);
    const glm::vec3 p0 = world_at(u_.inv_view_proj, glm::vec2(hp) + 0.5f, im_.depth[at(hp)]);
    const glm::vec3 eye(u_.eye);
    if (glm::distance(p1, p0) > 0.05f * glm::distance(p0, eye) || glm::distance(v1, v0) > 0.05f * glm::distance(v0, eye))
      return false;
    const glm::vec3 e(u_.prev_eye);
    const float d0 = glm::dot(e - v1, n1), d1 = glm::dot(p1 - v1, n1);
    if (d0 < 0.0f || d1 < 0.0f || d0 + d1 < 1e-4f) return false;
    const glm::vec3 e_on = e - d0 * n1, p_on = p1 - d1 * n1;
    const glm::vec3 r = p_on + (e_on - p_on) * (d1 / (d0 + d1));
    glm::vec2 px;
    if (!prev_pixel(glm::vec4(r, 1.0f), px)) return false;
    v = px - here;
    return true;
  }

  bool candidates_vector(glm::ivec2 p, glm::ivec2 hp, glm::vec3 v0, float len, glm::vec2& v) const {
    const glm::vec2 here = unjittered(p);
    const glm::vec3 to = v0 - glm::vec3(u_.eye);
    const float dist = glm::length(to);
    v = motion_at(p);
    if (!(dist > 0.0f)) return false;
    const glm::vec2 object = motion_at(hp);
    if (glm::dot(object, object) < glm::dot(v, v)) v = object;
    glm::vec2 px;
    if (prev_pixel(glm::vec4(glm::vec3(u_.eye) + to / dist * (dist + len), 1.0f), px) &&
        glm::dot(px - here, px - here) < glm::dot(v, v))
      v = px - here;
    return true;
  }

  bool parallax_candidates_vector(glm::ivec2 p, glm::ivec2 hp, float len, glm::vec2& v) const {
    const glm::vec2 ms = motion_at(p), mr = motion_at(hp);
    const float f = glm::clamp(1.0f - len * u_.params.z, 0.0f, 1.0f);
    v = ms;
    if (glm::dot(mr, mr) < glm::dot(v, v)) v = mr;
    if (glm::dot(ms * f, ms * f) < glm::dot(v, v)) v = ms * f;
    if (glm::dot(mr * f, mr * f) < glm::dot(v, v)) v = mr * f;
    return true;
  }

  glm::vec2 reprojection_vector(glm::ivec2 p, bool& held) const {
    const glm::vec2 surface = motion_at(p);
    held = false;
    if (u_.modes.x == gpu::kReprojectSurface) {
      held = true;
      return surface;
    }
    const float depth = im_.depth[at(p)];
    if (!(depth > 0.0f)) return surface;
    const glm::vec3 v0 = world_at(u_.inv_view_proj, glm::vec2(p) + 0.5f, depth);
    const glm::vec3 nv(im_.normal[at(p)]);
    const glm::vec3 n_world =
        glm::dot(nv, nv) > 0.0f ? glm::normalize(glm::transpose(glm::mat3(u_.view)) * nv) : glm::vec3(0, 1, 0);
    glm::vec2 sum(0.0f);
    int count = 0;
    for (int r = 0; r < im_.rays; ++r) {
      const glm::vec4 h = hit(p, r);
      if (!(h.z > 0.0f)) continue;
      const glm::ivec2 hp = hit_pixel(h);
      glm::vec2 v;
      bool ok;
      if (u_.modes.x == gpu::kReprojectDepthHistory)
        ok = depth_history_vector(p, glm::vec2(h) * glm::vec2(u_.size), hp, v0, n_world, v);
      else if (u_.modes.x == gpu::kReprojectCandidates)
        ok = candidates_vector(p, hp, v0, h.w, v);
      else
        ok = parallax_candidates_vector(p, hp, h.w, v);
      if (!ok) v = surface;
      held = held || ok;
      sum += v;
      ++count;
      if (u_.modes.z == gpu::kRayVectorsFirst) break;
    }
    return count > 0 ? sum / static_cast<float>(count) : surface;
  }

  glm::vec4 history_at(glm::vec2 pos, bool& ok) const {
    const glm::vec2 t = pos - 0.5f;
    const glm::ivec2 i(glm::floor(t));
    const glm::vec2 f = t - glm::vec2(i);
    glm::vec4 c[4];
    ok = true;
    for (int k = 0; k < 4; ++k) {
      c[k] = im_.history[at(clamp_px(i + glm::ivec2(k & 1, k >> 1)))];
      ok = ok && finite(c[k]);
    }
    return glm::mix(glm::mix(c[0], c[1], f.x), glm::mix(c[2], c[3], f.x), f.y);
  }

  glm::vec4 pixel(glm::ivec2 p, glm::vec4& vec_out) const {
    const glm::vec4 current = resolve(p);
    bool held;
    const glm::vec2 v = reprojection_vector(p, held);
    const glm::vec2 pos = glm::vec2(p) + 0.5f + v;
    const bool on_screen = pos.x >= 0 && pos.y >= 0 && pos.x <= u_.size.x && pos.y <= u_.size.y;
    bool fin;
    glm::vec4 h = history_at(pos, fin);
    const bool valid = (u_.modes.w & gpu::kReprojectHistoryValid) != 0 && on_screen && fin;
    glm::vec4 result = current;
    if (valid) {
      if (u_.modes.y != gpu::kClampNone) {
        glm::vec4 lo = current, hi = current, m1(0.0f), m2(0.0f);
        for (int y = -1; y <= 1; ++y)
          for (int x = -1; x <= 1; ++x) {
            const glm::vec4 c = (x == 0 && y == 0) ? current : resolve(clamp_px(p + glm::ivec2(x, y)));
            lo = glm::min(lo, c);
            hi = glm::max(hi, c);
            m1 += c;
            m2 += c * c;
          }
        if (u_.modes.y == gpu::kClampVariance) {
          const glm::vec4 mu = m1 / 9.0f;
          const glm::vec4 sigma = glm::sqrt(glm::max(m2 / 9.0f - mu * mu, glm::vec4(0.0f)));
          lo = mu - u_.params.y * sigma;
          hi = mu + u_.params.y * sigma;
        }
        h = glm::clamp(h, lo, hi);
      }
      result = glm::mix(current, h, glm::clamp(u_.params.x, 0.0f, 1.0f));
    }
    vec_out = glm::vec4(v, held ? 1.0f : 0.0f, 0.0f);
    return finite(result) ? glm::min(result, glm::vec4(65504.0f)) : current;
  }

  const Images& im_;
  const gpu::ReprojectUniforms& u_;
};

}  // namespace fg::test::reproject
