#pragma once
// A CPU implementation of the depth-of-field shaders (shaders/dof/*), written from the same
// definitions and the same uniform block, stage by stage, so each dispatch can be checked
// against it given the GPU's output of the stage before (the CoC is stored as half floats, and a
// one-ulp difference there would move a gather radius and with it whole samples).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>

#include "shaders/dof/dof_interface.h"

namespace fg::test::dof {

using gpu::DofUniforms;

inline float to_half(float x) { return glm::unpackHalf1x16(glm::packHalf1x16(x)); }

inline float view_depth(const DofUniforms& u, float d) {
  return d > 0.0f ? u.depth.x / (d * u.depth.y + u.depth.z) : 1e30f;
}
inline float coc_of(const DofUniforms& u, float z) {
  return std::clamp(u.lens.x * (1.0f - u.lens.y / z), -u.lens.z, u.lens.z);
}
inline float sample_alpha(float coc) {
  const float single = 0.70710678f;
  const float pi = 3.14159265f;
  return std::min(1.0f / (pi * coc * coc + 1e-12f), 1.0f / (pi * single * single));
}
inline float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}
inline float finite_or_zero(float x) { return std::isfinite(x) ? x : 0.0f; }
inline glm::vec3 finite_or_zero(glm::vec3 c) { return {finite_or_zero(c.x), finite_or_zero(c.y), finite_or_zero(c.z)}; }

struct Frame {
  int w = 0, h = 0;
  std::vector<glm::vec4> color;  ///< the colour input, as the pass reads it
  std::vector<float> depth;      ///< reverse-Z
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y * w + x); }
  glm::vec3 color_at(int x, int y) const { return glm::min(finite_or_zero(glm::vec3(color[at(x, y)])), glm::vec3(65504.0f)); }
};

/// Step 1: the signed CoC of every pixel, rounded to half as the r16f image stores it.
inline std::vector<float> coc(const DofUniforms& u, const Frame& f) {
  std::vector<float> out(f.depth.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = to_half(coc_of(u, view_depth(u, f.depth[i])));
  return out;
}

struct Tiles {
  int tx = 0, ty = 0;
  std::vector<glm::vec2> base, dilated;  ///< (max |CoC|, closest view depth) per tile
  const std::vector<glm::vec2>& layer(int l) const { return l == 0 ? base : dilated; }
  glm::vec2 texel(int x, int y, int l) const {
    return layer(l)[static_cast<std::size_t>(std::clamp(y, 0, ty - 1) * tx + std::clamp(x, 0, tx - 1))];
  }
};

/// Steps 2 and 3: the tile map from `coc` (the GPU's) and its 3x3 dilation.
inline Tiles tiles(const DofUniforms& u, const Frame& f, const std::vector<float>& coc) {
  Tiles t;
  const int ts = u.tiles.x;
  t.tx = u.tiles.y;
  t.ty = u.tiles.z;
  t.base.resize(static_cast<std::size_t>(t.tx * t.ty));
  for (int ty = 0; ty < t.ty; ++ty)
    for (int tx = 0; tx < t.tx; ++tx) {
      const int x1 = tx == t.tx - 1 ? f.w : tx * ts + ts, y1 = ty == t.ty - 1 ? f.h : ty * ts + ts;
      float m = 0.0f, closest = 1e30f;
      for (int y = ty * ts; y < y1; ++y)
        for (int x = tx * ts; x < x1; ++x) {
          m = std::max(m, std::abs(coc[f.at(x, y)]));
          closest = std::min(closest, view_depth(u, f.depth[f.at(x, y)]));
        }
      t.base[static_cast<std::size_t>(ty * t.tx + tx)] = {m, closest};
    }
  t.dilated = t.base;
  for (int ty = 0; ty < t.ty; ++ty)
    for (int tx = 0; tx < t.tx; ++tx) {
      float m = 0.0f, closest = 1e30f;
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const glm::vec2 v = t.texel(tx + x, ty + y, 0);
          m = std::max(m, v.x);
          closest = std::min(closest, v.y);
        }
      t.dilated[static_cast<std::size_t>(ty * t.tx + tx)] = {m, closest};
    }
  return t;
}

/// dof_tiles_read.glsl, operation for operation.
inline glm::vec2 tile_at(const DofUniforms& u, const Tiles& t, glm::vec2 pos, int layer, int sampling) {
  const glm::vec2 p = pos * u.depth.w;
  if (sampling == gpu::kDofTilePoint)
    return t.texel(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)), layer);
  const glm::vec2 s = p - 0.5f;
  const glm::ivec2 i(static_cast<int>(std::floor(s.x)), static_cast<int>(std::floor(s.y)));
  const glm::vec2 fr = s - glm::vec2(i);
  const glm::vec2 a = t.texel(i.x, i.y, layer), b = t.texel(i.x + 1, i.y, layer);
  const glm::vec2 c = t.texel(i.x, i.y + 1, layer), d = t.texel(i.x + 1, i.y + 1, layer);
  const glm::vec2 top = a + (b - a) * fr.x;
  const glm::vec2 bottom = c + (d - c) * fr.x;
  return top + (bottom - top) * fr.y;
}

/// The gathered layers: near (rgb, alpha) and far, at full or half resolution.
struct Layers {
  int w = 0, h = 0;
  std::vector<glm::vec4> near, far;
  std::uint32_t background_guards = 0, foreground_guards = 0;
};

/// Step 4 of dof.gather, from the GPU's coc and tiles.
inline Layers gather(const DofUniforms& u, const Frame& f, const std::vector<float>& coc, const Tiles& t) {
  const bool half_res = (u.modes.z & gpu::kDofHalfRes) != 0;
  Layers out;
  out.w = half_res ? std::max(f.w / 2, 1) : f.w;
  out.h = half_res ? std::max(f.h / 2, 1) : f.h;
  out.near.resize(static_cast<std::size_t>(out.w * out.h));
  out.far.resize(out.near.size());
  const int samples = static_cast<int>(u.params.w);
  for (int py = 0; py < out.h; ++py)
    for (int px = 0; px < out.w; ++px) {
      const std::size_t o = static_cast<std::size_t>(py * out.w + px);
      const glm::vec2 centre = half_res ? glm::vec2(px, py) * 2.0f + 1.0f : glm::vec2(px, py) + 0.5f;
      const int cx = std::clamp(static_cast<int>(centre.x), 0, f.w - 1), cy = std::clamp(static_cast<int>(centre.y), 0, f.h - 1);
      const glm::vec2 tile = tile_at(u, t, centre, 1, u.modes.y);
      const float radius = tile.x;
      if (radius < 0.5f) {
        out.near[o] = glm::vec4(0.0f);
        out.far[o] = glm::vec4(f.color_at(cx, cy), 1.0f);
        continue;
      }
      glm::vec4 gn(0.0f), gf(0.0f);
      float count = 0.0f;
      const float fill =
          (u.modes.z & gpu::kDofBackgroundFill) != 0 ? std::clamp(-coc[f.at(cx, cy)], 0.0f, 1.0f) : 0.0f;
      for (int i = 0; i < samples; ++i) {
        const glm::vec4 k = u.kernel[i];
        const glm::vec2 pos = centre + radius * glm::vec2(k);
        const float dist = radius * k.z;
        const int qx = std::clamp(static_cast<int>(std::floor(pos.x)), 0, f.w - 1);
        const int qy = std::clamp(static_cast<int>(std::floor(pos.y)), 0, f.h - 1);
        const float c = coc[f.at(qx, qy)];
        const float a = std::abs(c);
        const float spread = (u.modes.z & gpu::kDofSpread) != 0 ? std::clamp(a - dist + 1.0f, 0.0f, 1.0f) : 1.0f;
        const float sa = sample_alpha(a);
        float near;
        if (u.modes.x == gpu::kDofSignedCoc) {
          near = std::clamp(-c, 0.0f, 1.0f);
        } else {
          const float d = std::clamp((view_depth(u, f.depth[f.at(qx, qy)]) - tile.y) / u.params.x, 0.0f, 1.0f);
          near = 1.0f - smoothstep(0.0f, 1.0f, d);
        }
        const glm::vec4 col(f.color_at(qx, qy), 1.0f);
        gn += sa * spread * near * col;
        gf += sa * (spread + (1.0f - spread) * fill) * (1.0f - near) * col;
        count += 1.0f;
      }
      const float alpha = std::clamp(u.params.y / count / sample_alpha(radius) * gn.a, 0.0f, 1.0f);
      out.near[o] = gn.a > 0.0f ? glm::vec4(glm::vec3(gn) / gn.a, alpha) : glm::vec4(0.0f);
      out.far[o] = gf.a > 0.0f ? glm::vec4(glm::vec3(gf) / gf.a, 1.0f) : glm::vec4(f.color_at(cx, cy), 1.0f);
      out.background_guards += !(gf.a > 0.0f);
      out.foreground_guards += !(gn.a > 0.0f);
    }
  return out;
}

/// Step 5: the 3x3 median of each layer, channel by channel (any correct median: it is a
/// selection, so it matches the shader's network exactly).
inline Layers median(const Layers& in) {
  Layers out = in;
  for (int layer = 0; layer < 2; ++layer) {
    const auto& src = layer == 0 ? in.near : in.far;
    auto& dst = layer == 0 ? out.near : out.far;
    for (int y = 0; y < in.h; ++y)
      for (int x = 0; x < in.w; ++x)
        for (int c = 0; c < 4; ++c) {
          std::array<float, 9> v{};
          for (int k = 0; k < 9; ++k) {
            const int qx = std::clamp(x + k % 3 - 1, 0, in.w - 1), qy = std::clamp(y + k / 3 - 1, 0, in.h - 1);
            v[static_cast<std::size_t>(k)] = src[static_cast<std::size_t>(qy * in.w + qx)][c];
          }
          std::nth_element(v.begin(), v.begin() + 4, v.end());
          dst[static_cast<std::size_t>(y * in.w + x)][c] = v[4];
        }
  }
  return out;
}

/// Step 6: the layers over the sharp frame.
inline std::vector<glm::vec3> composite(const DofUniforms& u, const Frame& f, const std::vector<float>& coc,
                                        const Layers& l) {
  const bool half_res = (u.modes.z & gpu::kDofHalfRes) != 0;
  auto layer_at = [&](int x, int y, int layer) {
    const auto& src = layer == 0 ? l.near : l.far;
    if (!half_res) return src[static_cast<std::size_t>(y * l.w + x)];
    const glm::vec2 t = (glm::vec2(x, y) + 0.5f) * 0.5f - 0.5f;
    const glm::ivec2 i(static_cast<int>(std::floor(t.x)), static_cast<int>(std::floor(t.y)));
    const glm::vec2 fr = t - glm::vec2(i);
    glm::vec4 c[4];
    for (int k = 0; k < 4; ++k) {
      const int qx = std::clamp(i.x + (k & 1), 0, l.w - 1), qy = std::clamp(i.y + (k >> 1), 0, l.h - 1);
      c[k] = src[static_cast<std::size_t>(qy * l.w + qx)];
    }
    return glm::mix(glm::mix(c[0], c[1], fr.x), glm::mix(c[2], c[3], fr.x), fr.y);
  };
  std::vector<glm::vec3> out(static_cast<std::size_t>(f.w * f.h));
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) {
      const glm::vec3 sharp = f.color_at(x, y);
      const float own = std::abs(coc[f.at(x, y)]);
      const glm::vec4 near = layer_at(x, y, 0), far = layer_at(x, y, 1);
      const glm::vec3 base = glm::mix(sharp, glm::vec3(far), smoothstep(0.5f, 1.5f, own));
      out[f.at(x, y)] = finite_or_zero(glm::mix(base, glm::vec3(near), std::clamp(near.a, 0.0f, 1.0f)));
    }
  return out;
}

/// dof.naive, from the GPU's coc and tiles. Counts the guarded divisions.
struct NaiveResult {
  std::vector<glm::vec3> color;
  std::vector<float> alpha;
  std::uint32_t background_guards = 0, foreground_guards = 0;
};

inline NaiveResult naive(const DofUniforms& u, const Frame& f, const std::vector<float>& coc, const Tiles& t) {
  auto bilinear = [&](glm::vec2 pos, auto&& fetch) {
    const glm::vec2 s = pos - 0.5f;
    const glm::ivec2 i(static_cast<int>(std::floor(s.x)), static_cast<int>(std::floor(s.y)));
    const glm::vec2 fr = s - glm::vec2(i);
    using T = decltype(fetch(0, 0));
    T c[4];
    for (int k = 0; k < 4; ++k)
      c[k] = fetch(std::clamp(i.x + (k & 1), 0, f.w - 1), std::clamp(i.y + (k >> 1), 0, f.h - 1));
    return glm::mix(glm::mix(c[0], c[1], fr.x), glm::mix(c[2], c[3], fr.x), fr.y);
  };
  NaiveResult out;
  out.color.resize(static_cast<std::size_t>(f.w * f.h));
  out.alpha.resize(out.color.size());
  const float coc_size = u.lens.w;
  const int n = std::max(u.tiles.w, 1);
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) {
      const glm::vec2 centre = glm::vec2(x, y) + 0.5f;
      const glm::vec2 tile = tile_at(u, t, centre, (u.modes.z & gpu::kDofDilate) != 0 ? 1 : 0, u.modes.y);
      const float tmc = std::min(tile.x, coc_size);
      glm::vec4 background(0.0f), foreground(0.0f);
      float count = 0.0f;
      for (int sx = -n; sx <= n; ++sx)
        for (int sy = -n; sy <= n; ++sy) {
          const glm::vec2 offset = glm::vec2(sx, sy) * (tmc * u.params.z);
          const glm::vec2 pos = centre + offset;
          const glm::vec4 col(bilinear(pos, [&](int qx, int qy) { return f.color_at(qx, qy); }), 1.0f);
          const float raw = bilinear(pos, [&](int qx, int qy) { return coc[f.at(qx, qy)]; });
          const bool abs_coc = u.modes.x == gpu::kDofAbsCoc;
          const float c = abs_coc ? std::min(std::abs(raw), coc_size) : std::clamp(raw, -coc_size, coc_size);
          float back;
          if (abs_coc) {
            const float z = view_depth(u, bilinear(pos, [&](int qx, int qy) { return f.depth[f.at(qx, qy)]; }));
            back = smoothstep(0.0f, 1.0f, std::clamp((z - tile.y) / u.params.x, 0.0f, 1.0f));
          } else {
            back = 1.0f - std::clamp(-c, 0.0f, 1.0f);
          }
          const float spread =
              (u.modes.z & gpu::kDofSpread) != 0 ? std::clamp(std::abs(c) - glm::length(offset) + 1.0f, 0.0f, 1.0f) : 1.0f;
          const float w = sample_alpha(std::abs(c)) * spread;
          background += w * back * col;
          foreground += w * (1.0f - back) * col;
          count += 1.0f;
        }
      const float alpha = std::clamp(u.params.y * (1.0f / count) * (1.0f / sample_alpha(tmc)) * foreground.a, 0.0f, 1.0f);
      glm::vec3 bg, fg;
      if (u.modes.w == gpu::kDofBySampleCount) {
        bg = glm::vec3(background) / count;
        fg = glm::vec3(foreground) / count;
      } else {
        bg = background.a > 0.0f ? glm::vec3(background) / background.a : glm::vec3(0.0f);
        fg = foreground.a > 0.0f ? glm::vec3(foreground) / foreground.a : glm::vec3(0.0f);
        out.background_guards += !(background.a > 0.0f);
        out.foreground_guards += !(foreground.a > 0.0f);
      }
      out.color[f.at(x, y)] = finite_or_zero(glm::mix(bg, fg, alpha));
      out.alpha[f.at(x, y)] = alpha;
    }
  return out;
}

}  // namespace fg::test::dof
