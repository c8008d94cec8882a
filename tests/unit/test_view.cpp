// fg::View's conventions: every depth and motion convention converted to the internal one
// (reverse-Z [0, 1]; pixels, current to previous), round trips, infinite far, and the scene's
// cameras carried through a View bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framegraph/core/view.hpp"
#include "framegraph/scene/projection.hpp"
#include "framegraph/scene/view_camera.hpp"

namespace fg {
namespace {
namespace view_test {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNear = 0.1f;

// A perspective projection in convention `c`, written out by hand from its definition (not from
// depth_to_internal): x, y and w as ours (Vulkan, y down), clip z so that NDC depth is the
// convention's value at the near plane (0, 1 or -1) and at the far plane (or infinity).
glm::mat4 projection_in(DepthConvention c, float fov, float aspect, float n, float f) {
  glm::mat4 m = scene::reverse_z_perspective(fov, aspect, n, f);
  // NDC depth = A + B / z_dist (z_dist = -z_view = w): clip z = A w + B = -A z_view + B.
  // Forward [0, 1]: 0 at n, 1 at f: A = f / (f - n), B = -n f / (f - n); infinite: A = 1, B = -n.
  // Forward [-1, 1]: A = (f + n) / (f - n), B = -2 n f / (f - n); infinite: A = 1, B = -2 n.
  // Reverse [0, 1]: A = -n / (f - n), B = n f / (f - n); infinite: A = 0, B = n.
  // Reverse [-1, 1]: A = -(f + n) / (f - n), B = 2 n f / (f - n); infinite: A = -1, B = 2 n.
  const bool inf = std::isinf(f);
  const double N = n, F = f;
  double A = 0, B = 0;
  const bool fwd = c.direction == DepthDirection::forward;
  if (c.range == DepthRange::zero_to_one) {
    A = inf ? (fwd ? 1.0 : 0.0) : (fwd ? F / (F - N) : -N / (F - N));
    B = inf ? (fwd ? -N : N) : (fwd ? -N * F / (F - N) : N * F / (F - N));
  } else {
    A = inf ? (fwd ? 1.0 : -1.0) : (fwd ? (F + N) / (F - N) : -(F + N) / (F - N));
    B = inf ? (fwd ? -2 * N : 2 * N) : (fwd ? -2 * N * F / (F - N) : 2 * N * F / (F - N));
  }
  m[2][2] = static_cast<float>(-A);
  m[3][2] = static_cast<float>(B);
  return m;
}

float ndc_depth(const glm::mat4& proj, float z_dist) {
  const glm::vec4 clip = proj * glm::vec4(0.3f, -0.2f, -z_dist, 1.0f);
  return clip.z / clip.w;
}

const DepthConvention kConventions[] = {{DepthDirection::reverse, DepthRange::zero_to_one},
                                        {DepthDirection::forward, DepthRange::zero_to_one},
                                        {DepthDirection::reverse, DepthRange::minus_one_to_one},
                                        {DepthDirection::forward, DepthRange::minus_one_to_one}};

std::string name(DepthConvention c) {
  return std::string(c.direction == DepthDirection::reverse ? "reverse" : "forward") +
         (c.range == DepthRange::zero_to_one ? " [0,1]" : " [-1,1]");
}

TEST(View, EveryDepthConventionMapsToReverseZ) {
  for (const float far : {50.0f, kInf})
    for (const DepthConvention c : kConventions) {
      const glm::mat4 ours = scene::reverse_z_perspective(1.0f, 16.0f / 9.0f, kNear, far);
      const glm::mat4 theirs = projection_in(c, 1.0f, 16.0f / 9.0f, kNear, far);
      const DepthMap to = depth_to_internal(c);
      for (const float z : {0.1f, 0.13f, 0.5f, 2.0f, 10.0f, 49.0f}) {
        const float want = ndc_depth(ours, z);
        EXPECT_NEAR(to(ndc_depth(theirs, z)), want, 2e-6f) << name(c) << " far " << far << " z " << z;
        // The projection turned internal gives our depth directly, x and y unchanged.
        const glm::mat4 converted = scene::to_glm(internal_projection(scene::from_glm(theirs), c));
        EXPECT_NEAR(ndc_depth(converted, z), want, 2e-6f) << name(c) << " far " << far << " z " << z;
        const glm::vec4 p(0.3f, -0.2f, -z, 1.0f);
        EXPECT_FLOAT_EQ((converted * p).x, (ours * p).x);
        EXPECT_FLOAT_EQ((converted * p).w, (ours * p).w);
        // ... and the distance back from it.
        EXPECT_NEAR(internal_depth_to_distance(want, kNear, far), z, 2e-5f * z) << name(c);
      }
    }
}

TEST(View, DepthMapsRoundTrip) {
  for (const DepthConvention c : kConventions) {
    const DepthMap to = depth_to_internal(c), from = depth_from_internal(c);
    for (const float d : {-1.0f, -0.25f, 0.0f, 0.3f, 0.999f, 1.0f}) {
      EXPECT_FLOAT_EQ(from(to(d)), d) << name(c);
      EXPECT_FLOAT_EQ(to(from(d)), d) << name(c);
    }
  }
  // The internal convention is the identity, and leaves a projection bit for bit.
  EXPECT_EQ(depth_to_internal({}).scale, 1.0f);
  EXPECT_EQ(depth_to_internal({}).offset, 0.0f);
  const Mat4 p = scene::from_glm(scene::reverse_z_perspective(1.0f, 1.5f, kNear, kInf));
  EXPECT_EQ(internal_projection(p, {}), p);
}

TEST(View, InfiniteFarDepthIsNearOverDistance) {
  const glm::mat4 fwd = projection_in({DepthDirection::forward, DepthRange::zero_to_one}, 1.0f, 1.0f, kNear, kInf);
  for (const float z : {0.1f, 1.0f, 1000.0f, 1e6f})
    EXPECT_NEAR(depth_to_internal({DepthDirection::forward, DepthRange::zero_to_one})(ndc_depth(fwd, z)), kNear / z,
                1e-6f);
  EXPECT_EQ(internal_depth_to_distance(0.0f, kNear, kInf), kInf);
  EXPECT_FLOAT_EQ(internal_depth_to_distance(1.0f, kNear, kInf), kNear);
  EXPECT_FLOAT_EQ(internal_depth_to_distance(0.0f, kNear, 50.0f), 50.0f);
  EXPECT_FLOAT_EQ(internal_depth_to_distance(0.01f, kNear, kInf), scene::linearize_depth(0.01f, kNear, kInf));
  EXPECT_FLOAT_EQ(internal_depth_to_distance(0.3f, kNear, 50.0f), scene::linearize_depth(0.3f, kNear, 50.0f));
}

TEST(View, EveryMotionConventionMapsToPixelsCurrentToPrevious) {
  const Extent2D size{320, 180};
  const float internal[2] = {3.5f, -1.25f};  // pixels, current to previous
  for (const MotionUnits units : {MotionUnits::pixels, MotionUnits::uv})
    for (const MotionDirection dir : {MotionDirection::current_to_previous, MotionDirection::previous_to_current})
      for (const std::array<float, 2> scale : {std::array<float, 2>{1, 1}, {1, -1}, {0.5f, 2.0f}}) {
        MotionConvention c{units, dir, scale};
        // What such an engine stores, made by hand from the definition.
        float stored[2];
        for (int k = 0; k < 2; ++k) {
          float v = internal[k];
          if (dir == MotionDirection::previous_to_current) v = -v;
          if (units == MotionUnits::uv) v /= static_cast<float>(k == 0 ? size.width : size.height);
          stored[k] = v / scale[static_cast<std::size_t>(k)];
        }
        const auto s = motion_to_internal(c, size);
        for (int k = 0; k < 2; ++k)
          EXPECT_NEAR(s[static_cast<std::size_t>(k)] * stored[k], internal[k], 1e-5f)
              << (units == MotionUnits::uv ? "uv " : "px ")
              << (dir == MotionDirection::current_to_previous ? "c2p" : "p2c") << " scale " << scale[0] << ","
              << scale[1] << " axis " << k;
      }
  EXPECT_EQ(motion_to_internal({}, size), (std::array<float, 2>{1.0f, 1.0f}));
}

TEST(View, SceneCamerasSurviveAViewBitForBit) {
  scene::CameraPath path;
  path.kind = scene::CameraPath::Kind::orbit;
  path.angular_speed = 0.25f;
  path.home.eye = {0.0f, 2.0f, 6.0f};
  for (const float far : {200.0f, kInf}) {
    const Extent2D size{160, 90};
    const auto cur = scene::frame_camera(path, 7, size, 1.0f, kNear, far, true, 8);
    const auto prev = scene::frame_camera(path, 6, size, 1.0f, kNear, far, true, 8);
    const View v = scene::make_view(cur, prev);
    EXPECT_TRUE(internal_conventions(v));
    EXPECT_EQ(view_problem(v), "");
    const scene::ViewCamera c = scene::view_camera(v), p = scene::view_camera(v, true);
    EXPECT_EQ(c.proj_jittered, cur.proj_jittered);
    EXPECT_EQ(c.view_proj_jittered, cur.view_proj_jittered);
    EXPECT_EQ(c.view_proj, cur.view_proj);
    EXPECT_EQ(p.view_proj, prev.view_proj);
    EXPECT_EQ(c.jitter_px, cur.jitter_px);
    EXPECT_EQ(p.jitter_px, prev.jitter_px);
    EXPECT_EQ(c.eye, cur.position);
    EXPECT_NE(c.jitter_px, glm::vec2(0.0f));
  }
}

TEST(View, ProblemsAreNamed) {
  View v;
  v.size = {4, 4};
  EXPECT_EQ(view_problem(v), "");
  View bad = v;
  bad.near = 0.0f;
  EXPECT_NE(view_problem(bad).find("near"), std::string::npos);
  bad = v;
  bad.far = 0.05f;
  EXPECT_NE(view_problem(bad).find("far"), std::string::npos);
  bad = v;
  bad.size = {};
  EXPECT_NE(view_problem(bad).find("size"), std::string::npos);
  bad = v;
  bad.proj[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(view_problem(bad).find("matrix"), std::string::npos);
  bad = v;
  bad.motion.scale[1] = 0.0f;
  EXPECT_NE(view_problem(bad).find("motion scale"), std::string::npos);
}

}  // namespace view_test
}  // namespace
}  // namespace fg
