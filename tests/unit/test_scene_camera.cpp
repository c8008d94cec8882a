#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/projection.hpp"

namespace fg::scene {
namespace {
namespace scene_camera_test {

constexpr Extent2D kSize{640, 360};
constexpr float kFov = 1.0f;  // radians
constexpr float kNearPlane = 0.1f;
constexpr float kFar = 50.0f;

Scene build(const std::string& name) {
  Diagnostics d;
  auto s = make_builtin_scene(name, d);
  EXPECT_TRUE(s.has_value()) << d.format();
  return s ? *s : Scene{};
}

CameraPath path(const std::string& name, const Scene& s) {
  Diagnostics d;
  auto p = camera_path(name, s, d);
  EXPECT_TRUE(p.has_value()) << d.format();
  return p ? *p : CameraPath{};
}

// An independent pinhole model: the camera basis from the pose, then the perspective divide by
// hand, with no matrices. Returns (pixel x, pixel y, view depth).
glm::vec3 pinhole(const CameraPose& pose, glm::vec3 p, Extent2D size, float fov) {
  const glm::vec3 fwd = glm::normalize(pose.target - pose.position);
  const glm::vec3 right = glm::normalize(glm::cross(fwd, pose.up));
  const glm::vec3 up = glm::cross(right, fwd);
  const glm::vec3 d = p - pose.position;
  const float depth = glm::dot(d, fwd);
  const float focal_px = 0.5f * static_cast<float>(size.height) / std::tan(0.5f * fov);  // pixels per unit slope
  return {0.5f * static_cast<float>(size.width) + focal_px * glm::dot(d, right) / depth,
          0.5f * static_cast<float>(size.height) - focal_px * glm::dot(d, up) / depth, depth};
}

TEST(SceneCamera, HaltonMatchesHandComputedValues) {
  // base 2: 1/2, 1/4, 3/4, 1/8, 5/8; base 3: 1/3, 2/3, 1/9, 4/9, 7/9
  const float b2[] = {0.5f, 0.25f, 0.75f, 0.125f, 0.625f};
  const float b3[] = {1.0f / 3, 2.0f / 3, 1.0f / 9, 4.0f / 9, 7.0f / 9};
  for (int i = 0; i < 5; ++i) {
    EXPECT_FLOAT_EQ(halton(i + 1, 2), b2[i]) << i + 1;
    EXPECT_FLOAT_EQ(halton(i + 1, 3), b3[i]) << i + 1;
  }
  EXPECT_EQ(halton(0, 2), 0.0f);
}

TEST(SceneCamera, JitterIsHaltonMinusHalfIndexedFromOneAndRepeats) {
  // frame 0 -> index 1: (1/2 - 1/2, 1/3 - 1/2); frame 1 -> index 2: (1/4 - 1/2, 2/3 - 1/2)
  EXPECT_FLOAT_EQ(halton_jitter(0, 8).x, 0.0f);
  EXPECT_FLOAT_EQ(halton_jitter(0, 8).y, -1.0f / 6);
  EXPECT_FLOAT_EQ(halton_jitter(1, 8).x, -0.25f);
  EXPECT_FLOAT_EQ(halton_jitter(1, 8).y, 1.0f / 6);
  EXPECT_FLOAT_EQ(halton_jitter(2, 8).x, 0.25f);
  EXPECT_FLOAT_EQ(halton_jitter(2, 8).y, 1.0f / 9 - 0.5f);
  EXPECT_EQ(halton_jitter(8, 8), halton_jitter(0, 8));
  EXPECT_EQ(halton_jitter(11, 4), halton_jitter(3, 4));
  EXPECT_EQ(halton_jitter(-1, 4), halton_jitter(3, 4));
  for (int f = 0; f < 64; ++f) {
    const glm::vec2 j = halton_jitter(f, 16);
    EXPECT_GE(j.x, -0.5f);
    EXPECT_LT(j.x, 0.5f);
    EXPECT_GE(j.y, -0.5f);
    EXPECT_LT(j.y, 0.5f);
  }
}

TEST(SceneCamera, ReverseZMapsNearToOneAndFarToZero) {
  const glm::mat4 p = reverse_z_perspective(kFov, 16.0f / 9.0f, kNearPlane, kFar);
  auto depth = [&](float d) {
    const glm::vec4 c = p * glm::vec4(0.3f, -0.2f, -d, 1.0f);
    return c.z / c.w;
  };
  EXPECT_NEAR(depth(kNearPlane), 1.0f, 1e-6f);
  EXPECT_NEAR(depth(kFar), 0.0f, 1e-6f);
  EXPECT_GT(depth(1.0f), depth(2.0f));  // nearer is larger
  const glm::mat4 inf = reverse_z_perspective(kFov, 1.0f, kNearPlane, std::numeric_limits<float>::infinity());
  const glm::vec4 c = inf * glm::vec4(0, 0, -kNearPlane, 1);
  EXPECT_NEAR(c.z / c.w, 1.0f, 1e-6f);
  const glm::vec4 far = inf * glm::vec4(0, 0, -1e6f, 1);
  EXPECT_NEAR(far.z / far.w, 0.0f, 1e-6f);
}

TEST(SceneCamera, VulkanClipConventions) {
  const glm::mat4 p = reverse_z_perspective(kFov, 1.0f, kNearPlane, kFar);
  // View-space up lands in the upper half of the image: NDC y negative.
  const glm::vec4 up = p * glm::vec4(0, 1, -5, 1);
  EXPECT_LT(up.y / up.w, 0.0f);
  const glm::vec4 right = p * glm::vec4(1, 0, -5, 1);
  EXPECT_GT(right.x / right.w, 0.0f);
}

TEST(SceneCamera, TargetProjectsToTheImageCentre) {
  for (const char* scene_name : {"room", "plane"}) {
    const Scene s = build(scene_name);
    for (const auto& name : camera_path_names()) {
      const CameraPath cp = path(name, s);
      for (int frame : {0, 17, 240}) {
        const FrameCamera cam = frame_camera(cp, frame, kSize, kFov, kNearPlane, kFar, false, 8);
        const CameraPose pose = cp.pose_at(frame_time(frame));
        const glm::vec3 px = project_to_pixel(cam.view_proj, pose.target, kSize);
        EXPECT_NEAR(px.x, 320.0f, 1e-3f) << name << " frame " << frame;
        EXPECT_NEAR(px.y, 180.0f, 1e-3f) << name << " frame " << frame;
        EXPECT_EQ(cam.position, pose.position);
      }
    }
  }
}

TEST(SceneCamera, ProjectionAgreesWithAnIndependentPinholeModel) {
  const Scene s = build("room");
  const CameraPath cp = path("rotating", s);
  const FrameCamera cam = frame_camera(cp, 90, kSize, kFov, kNearPlane, kFar, false, 8);
  const CameraPose pose = cp.pose_at(90.0 / 60.0);
  for (glm::vec3 p : {glm::vec3(1, 0, -2), glm::vec3(-2, 1.5f, 0.5f), glm::vec3(0.3f, 0.1f, -4)}) {
    const glm::vec3 got = project_to_pixel(cam.view_proj, p, kSize);
    const glm::vec3 want = pinhole(pose, p, kSize, kFov);
    EXPECT_NEAR(got.x, want.x, 2e-3f);
    EXPECT_NEAR(got.y, want.y, 2e-3f);
    EXPECT_NEAR(linearize_depth(got.z, kNearPlane, kFar), want.z, 1e-3f * want.z);
  }
  // Behind the camera there is no pixel.
  const glm::vec3 behind = project_to_pixel(cam.view_proj, pose.position * 2.0f - pose.target, kSize);
  EXPECT_TRUE(std::isnan(behind.x) && std::isnan(behind.y) && std::isnan(behind.z));
}

TEST(SceneCamera, LinearizeDepthInvertsTheProjection) {
  for (float far : {kFar, std::numeric_limits<float>::infinity()}) {
    const glm::mat4 p = reverse_z_perspective(kFov, 1.5f, kNearPlane, far);
    for (float d : {kNearPlane, 0.5f, 1.0f, 7.25f, 30.0f, kFar}) {
      const glm::vec4 c = p * glm::vec4(0.1f, 0.2f, -d, 1.0f);
      EXPECT_NEAR(linearize_depth(c.z / c.w, kNearPlane, far), d, 1e-4f * d) << d;
    }
  }
  EXPECT_NEAR(linearize_depth(1.0f, kNearPlane, kFar), kNearPlane, 1e-6f);
  EXPECT_NEAR(linearize_depth(0.0f, kNearPlane, kFar), kFar, 1e-3f);
  EXPECT_TRUE(std::isinf(linearize_depth(0.0f, kNearPlane, std::numeric_limits<float>::infinity())));
}

TEST(SceneCamera, JitterMovesEveryPixelByJitterPx) {
  const Scene s = build("room");
  const CameraPath cp = path("static", s);
  for (int frame = 0; frame < 8; ++frame) {
    const FrameCamera cam = frame_camera(cp, frame, kSize, kFov, kNearPlane, kFar, true, 8);
    EXPECT_EQ(cam.jitter_px, halton_jitter(frame, 8));
    for (glm::vec3 p : {glm::vec3(0, 0.8f, 0), glm::vec3(2, 0, -3), glm::vec3(-1, 2, 1)}) {
      const glm::vec3 plain = project_to_pixel(cam.view_proj, p, kSize);
      const glm::vec3 jit = project_to_pixel(cam.view_proj_jittered, p, kSize);
      EXPECT_NEAR(jit.x - plain.x, cam.jitter_px.x, 1e-3f);
      EXPECT_NEAR(jit.y - plain.y, cam.jitter_px.y, 1e-3f);
      EXPECT_NEAR(jit.z, plain.z, 1e-7f);  // jitter never changes depth
    }
  }
  const FrameCamera off = frame_camera(cp, 3, kSize, kFov, kNearPlane, kFar, false, 8);
  EXPECT_EQ(off.jitter_px, glm::vec2(0.0f));
  EXPECT_EQ(off.proj_jittered, off.proj);
}

TEST(SceneCamera, StaticPointMotionUnderCameraStrafeMatchesHandComputation) {
  const Scene s = build("plane");
  const CameraPath cp = path("translating", s);
  ASSERT_GT(cp.amplitude, 0.0f);
  Object still;  // identity transform, no motion: object space is world space
  for (int frame : {1, 30, 200}) {
    // jitter on, to show motion ignores it
    const FrameCamera prev = frame_camera(cp, frame - 1, kSize, kFov, kNearPlane, kFar, true, 8);
    const FrameCamera cur = frame_camera(cp, frame, kSize, kFov, kNearPlane, kFar, true, 8);
    // The strafe slides the eye along its right vector with a fixed orientation, so a point at view
    // depth d moves on screen by focal_px * (offset_cur - offset_prev) / d, against the camera.
    const double w = cp.angular_frequency;
    const float delta = cp.amplitude * static_cast<float>(std::sin(w * cur.seconds) - std::sin(w * prev.seconds));
    const float focal_px = 0.5f * static_cast<float>(kSize.height) / std::tan(0.5f * kFov);
    for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(3, 0, -4), glm::vec3(-2, 0, 1.5f)}) {
      const float d = pinhole(cp.pose_at(cur.seconds), p, kSize, kFov).z;
      const glm::vec2 m = motion_px(prev, cur, still, p);
      EXPECT_NEAR(m.x, focal_px * delta / d, 1e-3f) << "frame " << frame;
      EXPECT_NEAR(m.y, 0.0f, 1e-3f);
      // The same through the matrix overload.
      const glm::vec2 m2 = motion_px(prev.view_proj, glm::mat4(1.0f), cur.view_proj, glm::mat4(1.0f), p, kSize);
      EXPECT_NEAR(m2.x, m.x, 1e-5f);
    }
  }
  // Camera moving right at frame 1 (sin rising): static points slide left, so prev - cur > 0.
  const FrameCamera f0 = frame_camera(cp, 0, kSize, kFov, kNearPlane, kFar, false, 8);
  const FrameCamera f1 = frame_camera(cp, 1, kSize, kFov, kNearPlane, kFar, false, 8);
  EXPECT_GT(motion_px(f0, f1, still, glm::vec3(0)).x, 0.0f);
}

TEST(SceneCamera, MovingObjectMotionUnderAStaticCamera) {
  const Scene s = build("room");
  const CameraPath cp = path("static", s);
  const Object* sphere = nullptr;
  for (const auto& o : s.objects) {
    if (o.motion.moves()) sphere = &o;
  }
  ASSERT_NE(sphere, nullptr);
  const CameraPose pose = cp.pose_at(0.0);
  for (int frame : {1, 50, 100}) {
    const FrameCamera prev = frame_camera(cp, frame - 1, kSize, kFov, kNearPlane, kFar, true, 8);
    const FrameCamera cur = frame_camera(cp, frame, kSize, kFov, kNearPlane, kFar, true, 8);
    // The sphere's centre is at rest position + amplitude * sin(w t); project both by hand.
    const glm::vec3 rest = glm::vec3(sphere->transform[3]);
    auto centre = [&](double t) {
      return rest + sphere->motion.amplitude * static_cast<float>(std::sin(sphere->motion.angular_frequency * t));
    };
    const glm::vec3 want =
        pinhole(pose, centre(prev.seconds), kSize, kFov) - pinhole(pose, centre(cur.seconds), kSize, kFov);
    const glm::vec2 got = motion_px(prev, cur, *sphere, glm::vec3(0.0f));
    EXPECT_NEAR(got.x, want.x, 1e-3f) << "frame " << frame;
    EXPECT_NEAR(got.y, want.y, 1e-3f) << "frame " << frame;
    EXPECT_GT(std::abs(got.x), 0.1f);  // it does move on screen
    // Camera-only motion of the same point under a static camera is zero.
    EXPECT_EQ(motion_px(prev, cur, *sphere, glm::vec3(0.0f), false), glm::vec2(0.0f));
  }
}

TEST(SceneCamera, PathsBehaveAsNamed) {
  const Scene s = build("room");
  const CameraPath fixed = path("static", s);
  const CameraPath orbit = path("rotating", s);
  const CameraPath strafe = path("translating", s);
  EXPECT_EQ(fixed.pose_at(0).position, fixed.pose_at(7.5).position);
  const glm::vec3 c = s.camera_home.target;
  const float r0 = glm::length(orbit.pose_at(0).position - c);
  for (double t : {1.0, 5.0, 20.0}) {
    EXPECT_NEAR(glm::length(orbit.pose_at(t).position - c), r0, 1e-4f);
    EXPECT_EQ(orbit.pose_at(t).target, c);
    EXPECT_NEAR(orbit.pose_at(t).position.y, s.camera_home.eye.y, 1e-5f);
    const CameraPose p = strafe.pose_at(t);
    EXPECT_NEAR(glm::length((p.target - p.position) - (s.camera_home.target - s.camera_home.eye)), 0.0f, 1e-5f);
  }
  EXPECT_NE(orbit.pose_at(1.0).position, orbit.pose_at(0.0).position);
  EXPECT_NE(strafe.pose_at(1.0).position, strafe.pose_at(0.0).position);
  // The room's paths stay inside the room.
  for (double t = 0; t < 30; t += 0.25) {
    for (const CameraPath* cp : {&orbit, &strafe}) {
      const glm::vec3 e = cp->pose_at(t).position;
      EXPECT_TRUE(glm::all(glm::lessThan(s.bounds.min, e)) && glm::all(glm::lessThan(e, s.bounds.max))) << cp->name;
    }
  }
}

TEST(SceneCamera, UnknownPathIsOneError) {
  const Scene s = build("room");
  Diagnostics d;
  EXPECT_FALSE(camera_path("rotate", s, d).has_value());
  ASSERT_EQ(d.error_count(), 1);
  EXPECT_NE(d.items()[0].message.find("unknown camera path 'rotate'"), std::string::npos);
  EXPECT_NE(d.items()[0].hint.find("rotating"), std::string::npos) << d.items()[0].hint;
  Scene bad = s;
  bad.camera_home.eye = bad.camera_home.target;
  Diagnostics d2;
  EXPECT_FALSE(camera_path("static", bad, d2).has_value());
  EXPECT_EQ(d2.error_count(), 1);
}

TEST(SceneCamera, FrontFacesAreCounterClockwiseInVulkansFramebufferArea) {
  // Vulkan: a = -1/2 * sum(x_i * y_(i+1) - x_(i+1) * y_i) in framebuffer coordinates; a > 0 is
  // front-facing with VK_FRONT_FACE_COUNTER_CLOCKWISE. The plane seen from above must be front-facing.
  const Scene s = build("plane");
  const FrameCamera cam = frame_camera(path("static", s), 0, kSize, kFov, kNearPlane, kFar, false, 1);
  const Mesh& m = s.meshes[0];
  // The plane's corners are far outside the view; take a small triangle in the plane with the
  // mesh's own winding (first triangle's edge directions) near the target.
  const glm::vec3 a = m.vertices[m.indices[0]].position, b = m.vertices[m.indices[1]].position,
                  c = m.vertices[m.indices[2]].position;
  const glm::vec3 o(0, 0, 0);
  const glm::vec3 p[3] = {o, o + 0.01f * (b - a), o + 0.01f * (c - a)};
  glm::vec2 f[3];
  for (int i = 0; i < 3; ++i) f[i] = glm::vec2(project_to_pixel(cam.view_proj, p[i], kSize));
  float sum = 0.0f;
  for (int i = 0; i < 3; ++i) sum += f[i].x * f[(i + 1) % 3].y - f[(i + 1) % 3].x * f[i].y;
  EXPECT_GT(-0.5f * sum, 0.0f);
}

TEST(SceneCamera, ViewSpaceNormalOfTheFloorPointsUpInView) {
  const Scene s = build("plane");
  const FrameCamera cam = frame_camera(path("static", s), 0, kSize, kFov, kNearPlane, kFar, false, 1);
  const glm::vec3 n = view_space_normal(cam.view, glm::mat4(1.0f), glm::vec3(0, 1, 0));
  EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
  EXPECT_GT(n.y, 0.0f);  // up in view space
  EXPECT_GT(n.z, 0.0f);  // tilted towards the camera, which looks down at it
  // Non-uniform scale: the normal of a plane stretched in x stays perpendicular to it.
  const glm::mat4 stretch =
      glm::mat4(glm::vec4(4, 0, 0, 0), glm::vec4(1, 1, 0, 0), glm::vec4(0, 0, 1, 0), glm::vec4(0, 0, 0, 1));
  const glm::vec3 nw = view_space_normal(glm::mat4(1.0f), stretch, glm::normalize(glm::vec3(-1, 1, 0)));
  EXPECT_NEAR(glm::dot(nw, glm::vec3(stretch * glm::vec4(1, 1, 0, 0))), 0.0f, 1e-5f);
}

}  // namespace scene_camera_test
}  // namespace
}  // namespace fg::scene
