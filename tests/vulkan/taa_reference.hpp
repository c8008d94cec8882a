#pragma once
// A CPU implementation of shaders/taa/taa.comp for one pixel, written from the same definitions,
// so the shader can be checked against it on random inputs.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace fg::test::taa {

using Vec3 = std::array<float, 3>;

struct Images {
  int w = 0, h = 0;
  std::vector<Vec3> color, history;
  std::vector<float> depth, depth_history;
  std::vector<std::array<float, 2>> motion;
  /// The third motion channel (the surface's reverse-Z depth last frame); empty for two-channel
  /// motion, when this frame's depth stands in for it.
  std::vector<float> motion_depth;
};

struct Settings {
  int history_filter = 1;  // 0 bilinear, 1 Catmull-Rom
  int rectification = 3;   // 0 none, 1 clamp, 2 clip, 3 variance clip
  float gamma = 1.25f, blend = 0.1f;
  float history_sharpness = 0.0f;  // the cubic's a = -0.5 - 0.5 sharpness
  int reconstruction = 0;          // 0 centre, 1 unjitter
  float motion_blend = 0.0f;
  std::array<float, 2> jitter{0, 0};  // this frame's, pixels
  bool luma = true, dilate = true, valid = true, has_depth = true, has_motion = true, has_depth_history = false;
  float disocclusion = 0.01f;
  bool fast = false;  // taa.fast instead of taa (resolve_fast)
  float feedback_min = 0.88f, feedback_max = 0.97f;
};

inline Vec3 add(Vec3 a, Vec3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(Vec3 a, Vec3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 mul(Vec3 a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline float lum(Vec3 c) { return 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2]; }
inline Vec3 ycocg(Vec3 c) {
  return {0.25f * c[0] + 0.5f * c[1] + 0.25f * c[2], 0.5f * c[0] - 0.5f * c[2],
          -0.25f * c[0] + 0.5f * c[1] - 0.25f * c[2]};
}
inline Vec3 rgb(Vec3 c) { return {c[0] + c[1] - c[2], c[0] + c[2], c[0] - c[1] - c[2]}; }
inline Vec3 perceptual(Vec3 c, bool on) { return on ? mul(c, 1.0f / (1.0f + lum(c))) : c; }
inline Vec3 linear(Vec3 c, bool on) { return on ? mul(c, 1.0f / std::max(1.0f - lum(c), 1e-4f)) : c; }
inline Vec3 vmin(Vec3 a, Vec3 b) { return {std::min(a[0], b[0]), std::min(a[1], b[1]), std::min(a[2], b[2])}; }
inline Vec3 vmax(Vec3 a, Vec3 b) { return {std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2])}; }
inline Vec3 vclamp(Vec3 v, Vec3 lo, Vec3 hi) { return vmin(vmax(v, lo), hi); }

inline Vec3 clip_to_box(Vec3 h, Vec3 centre, Vec3 lo, Vec3 hi) {
  Vec3 d = sub(h, centre);
  float m = 0;
  for (int i = 0; i < 3; ++i) m = std::max(m, std::abs(d[i] / std::max((hi[i] - lo[i]) * 0.5f, 1e-6f)));
  return m > 1.0f ? add(centre, mul(d, 1.0f / m)) : h;
}

// Whether the surface followed at texel (cx, cy) (the one the motion `mv` came from) was hidden
// last frame: its expected depth last frame lies outside the range of the 3x3 texels of last
// frame's depth around where it was, widened by the relative tolerance.
inline bool is_disoccluded(const Images& im, const Settings& s, int cx, int cy, std::array<float, 2> mv,
                           bool* out = nullptr) {
  const std::size_t at = static_cast<std::size_t>(cy * im.w + cx);
  const bool motion_depth = s.has_motion && !im.motion_depth.empty();
  const float expected = motion_depth ? im.motion_depth[at] : im.depth[at];
  const int bx = static_cast<int>(std::floor(static_cast<float>(cx) + 0.5f + mv[0]));
  const int by = static_cast<int>(std::floor(static_cast<float>(cy) + 0.5f + mv[1]));
  float lo = 1e30f, hi = -1e30f;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      const int qx = std::clamp(bx + x, 0, im.w - 1), qy = std::clamp(by + y, 0, im.h - 1);
      const float z = im.depth_history[static_cast<std::size_t>(qy * im.w + qx)];
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  const bool r = expected < lo * (1.0f - s.disocclusion) || expected > hi * (1.0f + s.disocclusion);
  if (out) *out = r;
  return r;
}

inline int clamp_index(int v, int n) { return std::clamp(v, 0, n - 1); }

// This frame's colour at (x, y), clamped to the edge, non-finite channels as 0.
inline Vec3 color_at(const Images& im, int x, int y) {
  Vec3 c = im.color[static_cast<std::size_t>(clamp_index(y, im.h) * im.w + clamp_index(x, im.w))];
  for (auto& v : c)
    if (!std::isfinite(v)) v = 0;
  return c;
}

// History at (x, y), clamped to the edge; a non-finite texel sets `bad` and reads as 0.
inline Vec3 history_at(const Images& im, int x, int y, bool& bad) {
  Vec3 v = im.history[static_cast<std::size_t>(clamp_index(y, im.h) * im.w + clamp_index(x, im.w))];
  for (float c : v)
    if (!std::isfinite(c)) {
      bad = true;
      return Vec3{};
    }
  return v;
}

// Bilinear history at pixel position (hx, hy) from four texels (centres at integer + 0.5).
inline Vec3 history_bilinear(const Images& im, float hx, float hy, bool& bad) {
  const float tx = hx - 0.5f, ty = hy - 0.5f;
  const int ix = static_cast<int>(std::floor(tx)), iy = static_cast<int>(std::floor(ty));
  const float fx = tx - static_cast<float>(ix), fy = ty - static_cast<float>(iy);
  auto lerp = [](Vec3 a, Vec3 b, float t) { return add(a, mul(sub(b, a), t)); };
  return lerp(lerp(history_at(im, ix, iy, bad), history_at(im, ix + 1, iy, bad), fx),
              lerp(history_at(im, ix, iy + 1, bad), history_at(im, ix + 1, iy + 1, bad), fx), fy);
}

// Keys' cubic convolution weights of the four taps around fraction f (a = -0.5: Catmull-Rom).
inline std::array<float, 4> cubic_weights(float f, float a) {
  auto k = [a](float x) {
    return x < 1.0f ? ((a + 2.0f) * x - (a + 3.0f)) * x * x + 1.0f
                    : ((a * x - 5.0f * a) * x + 8.0f * a) * x - 4.0f * a;
  };
  return {k(1.0f + f), k(f), k(1.0f - f), k(2.0f - f)};
}

// This frame's colour resampled at pixel (px, py)'s unjittered centre (texel position
// p + 0.5 + jitter) by the cubic over 4x4 texels without corners, in perceptual YCoCg.
inline Vec3 current_unjittered(const Images& im, const Settings& s, int px, int py, float a) {
  const float tx = static_cast<float>(px) + s.jitter[0], ty = static_cast<float>(py) + s.jitter[1];
  const int ix = static_cast<int>(std::floor(tx)), iy = static_cast<int>(std::floor(ty));
  const auto wx = cubic_weights(tx - static_cast<float>(ix), a), wy = cubic_weights(ty - static_cast<float>(iy), a);
  Vec3 sum{};
  float wsum = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      if ((x == 0 || x == 3) && (y == 0 || y == 3)) continue;
      const float wt = wx[static_cast<std::size_t>(x)] * wy[static_cast<std::size_t>(y)];
      sum = add(sum, mul(ycocg(perceptual(vmax(color_at(im, ix + x - 1, iy + y - 1), Vec3{}), s.luma)), wt));
      wsum += wt;
    }
  return mul(sum, 1.0f / (std::abs(wsum) > 1e-6f ? wsum : 1.0f));
}

inline bool on_screen(const Images& im, float hx, float hy) {
  return hx >= 0 && hy >= 0 && hx <= static_cast<float>(im.w) && hy <= static_cast<float>(im.h);
}

// The colour written from a resolved perceptual YCoCg value.
inline Vec3 output_of(Vec3 result, bool luma) {
  Vec3 out = linear(vmax(rgb(result), Vec3{}), luma);
  for (auto& v : out) v = std::isfinite(v) ? std::min(v, 65504.0f) : 0.0f;
  return out;
}

// Where pixel (px, py) follows motion from and where its history lies: with dilation and depth
// the closest (largest reverse-Z) texel at `offsets` (x, y) around it, the first of equals
// winning, else the pixel itself.
struct Reprojection {
  int cx = 0, cy = 0;  // the texel followed
  std::array<float, 2> mv{0, 0};
  float hx = 0, hy = 0;  // the history position, pixels
  bool visible = false;  // inside the image
};
template <std::size_t N>
inline Reprojection reproject(const Images& im, const Settings& s, int px, int py, const int (&offsets)[N][2]) {
  Reprojection r;
  r.cx = px;
  r.cy = py;
  float closest = -1;
  if (s.dilate && s.has_depth)
    for (const auto& o : offsets) {
      const int x = clamp_index(px + o[0], im.w), y = clamp_index(py + o[1], im.h);
      const float d = im.depth[static_cast<std::size_t>(y * im.w + x)];
      if (d > closest) {
        closest = d;
        r.cx = x;
        r.cy = y;
      }
    }
  if (s.has_motion) r.mv = im.motion[static_cast<std::size_t>(r.cy * im.w + r.cx)];
  r.hx = static_cast<float>(px) + 0.5f + r.mv[0];
  r.hy = static_cast<float>(py) + 0.5f + r.mv[1];
  r.visible = on_screen(im, r.hx, r.hy);
  return r;
}

/// The resolved colour of pixel (px, py); `disoccluded`, when given, says whether the depth test
/// rejected its history.
inline Vec3 resolve(const Images& im, const Settings& s, int px, int py, bool* disoccluded_out = nullptr) {
  if (disoccluded_out) *disoccluded_out = false;
  auto color = [&](int x, int y) { return color_at(im, x, y); };
  bool bad = false;
  auto hist = [&](int x, int y) { return history_at(im, x, y, bad); };
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f}, m1{}, m2{}, centre{}, filtered{};
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      Vec3 c = ycocg(perceptual(vmax(color(px + x, py + y), Vec3{}), s.luma));
      if (x == 0 && y == 0) centre = c;
      filtered = add(filtered, mul(c, static_cast<float>((2 - std::abs(x)) * (2 - std::abs(y)))));
      lo = vmin(lo, c);
      hi = vmax(hi, c);
      m1 = add(m1, c);
      m2 = add(m2, Vec3{c[0] * c[0], c[1] * c[1], c[2] * c[2]});
    }
  static constexpr int k3x3[9][2] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  const Reprojection rp = reproject(im, s, px, py, k3x3);
  const float hx = rp.hx, hy = rp.hy;
  const float tx = hx - 0.5f, ty = hy - 0.5f;
  const int ix = static_cast<int>(std::floor(tx)), iy = static_cast<int>(std::floor(ty));
  const float fx = tx - static_cast<float>(ix), fy = ty - static_cast<float>(iy);
  Vec3 h{};
  const float a = -0.5f - 0.5f * s.history_sharpness;
  if (s.history_filter == 0) {
    h = history_bilinear(im, hx, hy, bad);
  } else {
    const auto wx = cubic_weights(fx, a), wy = cubic_weights(fy, a);
    Vec3 sum{};
    float wsum = 0;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        if ((x == 0 || x == 3) && (y == 0 || y == 3)) continue;
        const float wt = wx[static_cast<std::size_t>(x)] * wy[static_cast<std::size_t>(y)];
        sum = add(sum, mul(hist(ix + x - 1, iy + y - 1), wt));
        wsum += wt;
      }
    h = mul(sum, 1.0f / (std::abs(wsum) > 1e-6f ? wsum : 1.0f));
    Vec3 blo = hist(ix, iy), bhi = blo;
    for (int k = 1; k < 4; ++k) {
      blo = vmin(blo, hist(ix + (k & 1), iy + (k >> 1)));
      bhi = vmax(bhi, hist(ix + (k & 1), iy + (k >> 1)));
    }
    h = vclamp(h, blo, bhi);
  }
  bool finite = true;
  for (float v : h) finite = finite && std::isfinite(v);
  // How far history's resampling blurs: 0 on texel centres, 1 at half-texel offsets on both axes.
  const float moving = std::clamp(4.0f * (fx * (1.0f - fx) + fy * (1.0f - fy)), 0.0f, 1.0f);
  const bool disoccluded = s.valid && s.has_depth && s.has_depth_history && rp.visible &&
                           is_disoccluded(im, s, rp.cx, rp.cy, rp.mv, disoccluded_out);
  const bool use_history = s.valid && rp.visible && finite && !bad && !disoccluded;
  if (s.reconstruction == 1 && use_history) {
    const Vec3 registered = vclamp(current_unjittered(im, s, px, py, -0.5f), lo, hi);
    centre = add(centre, mul(sub(registered, centre), moving));
  }
  Vec3 result = centre;
  if (disoccluded) result = mul(filtered, 1.0f / 16.0f);
  if (use_history) {
    Vec3 hc = ycocg(perceptual(vclamp(h, Vec3{}, Vec3{65504.0f, 65504.0f, 65504.0f}), s.luma));
    if (s.rectification == 1) hc = vclamp(hc, lo, hi);
    if (s.rectification == 2) hc = clip_to_box(hc, mul(add(lo, hi), 0.5f), lo, hi);
    if (s.rectification == 3) {
      const Vec3 mu = mul(m1, 1.0f / 9.0f);
      Vec3 sigma;
      for (int i = 0; i < 3; ++i) sigma[i] = std::sqrt(std::max(m2[i] / 9.0f - mu[i] * mu[i], 0.0f));
      hc = clip_to_box(hc, mu, sub(mu, mul(sigma, s.gamma)), add(mu, mul(sigma, s.gamma)));
    }
    const float alpha = s.blend + (std::max(s.blend, s.motion_blend) - s.blend) * moving;
    result = add(hc, mul(sub(centre, hc), std::clamp(alpha, 0.0f, 1.0f)));
  }
  return output_of(result, s.luma);
}

/// taa.fast (shaders/taa/taa_fast.comp) for pixel (px, py): the 5-texel cross, bilinear history
/// clamped to the cross's box, history weight from the luminance difference. Uses `s`'s luma,
/// dilate, valid, has_*, disocclusion and feedback fields.
inline Vec3 resolve_fast(const Images& im, const Settings& s, int px, int py, bool* disoccluded_out = nullptr) {
  if (disoccluded_out) *disoccluded_out = false;
  static constexpr int kCross[5][2] = {{0, 0}, {-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f}, centre{}, filtered{};
  for (int k = 0; k < 5; ++k) {
    const Vec3 c = ycocg(perceptual(vmax(color_at(im, px + kCross[k][0], py + kCross[k][1]), Vec3{}), s.luma));
    if (k == 0) centre = c;
    filtered = add(filtered, mul(c, k == 0 ? 4.0f : 2.0f));
    lo = vmin(lo, c);
    hi = vmax(hi, c);
  }
  const Reprojection rp = reproject(im, s, px, py, kCross);
  const float hx = rp.hx, hy = rp.hy;
  bool bad = false;
  const Vec3 h = history_bilinear(im, hx, hy, bad);
  bool finite = true;
  for (float v : h) finite = finite && std::isfinite(v);
  const bool disoccluded = s.valid && s.has_depth && s.has_depth_history && rp.visible &&
                           is_disoccluded(im, s, rp.cx, rp.cy, rp.mv, disoccluded_out);
  Vec3 result = disoccluded ? mul(filtered, 1.0f / 12.0f) : centre;
  if (s.valid && rp.visible && finite && !bad && !disoccluded) {
    const Vec3 hc = vclamp(ycocg(perceptual(vclamp(h, Vec3{}, Vec3{65504.0f, 65504.0f, 65504.0f}), s.luma)), lo, hi);
    const float diff = std::abs(centre[0] - hc[0]) / std::max(std::max(centre[0], hc[0]), 0.2f);
    const float agree = (1.0f - diff) * (1.0f - diff);
    const float feedback = std::clamp(s.feedback_min + (s.feedback_max - s.feedback_min) * agree, 0.0f, 1.0f);
    result = add(centre, mul(sub(hc, centre), feedback));
  }
  return output_of(result, s.luma);
}

}  // namespace fg::test::taa

namespace fg::test::taa {
/// The resolve of whichever type `s` selects.
inline Vec3 resolve_any(const Images& im, const Settings& s, int px, int py, bool* disoccluded_out = nullptr) {
  return s.fast ? resolve_fast(im, s, px, py, disoccluded_out) : resolve(im, s, px, py, disoccluded_out);
}
}  // namespace fg::test::taa
