// dof.gather and dof.naive against the CPU reference (dof_reference.hpp), dispatch by dispatch,
// on random inputs; the thin lens's CoC; and the extremes: no blur, blur far beyond a tile,
// focus at the near and far planes, empty weights, NaN and huge colours, 1x1 and 3x3 targets.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "dof_reference.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/io/half.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/dof/dof_uniforms.hpp"
#include "passes/vk_builtin.hpp"
#include "vk_test_util.hpp"

namespace fg {
namespace {
namespace dof_test {

using Values = std::map<std::string, ParamValue>;
namespace ref = test::dof;

constexpr double kNear = 0.1, kFar = 200.0;

// Reverse-Z depth of view depth z under the test's planes.
float reverse_z(double z) { return static_cast<float>(kNear * (kFar - z) / (z * (kFar - kNear))); }

struct GpuDof {
  gpu::DofUniforms u{};
  std::vector<float> coc;
  ref::Tiles tiles;
  ref::Layers layers, filtered;  // dof.gather
  std::vector<glm::vec3> color;
  std::uint32_t guards[2] = {0, 0};
  bool ok = false;
};

std::vector<glm::vec4> layer_floats(const vk::Readback& r) {
  std::vector<glm::vec4> out(std::size_t{r.extent.width} * r.extent.height);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      std::uint16_t h;
      std::memcpy(&h, r.bytes.data() + (i * 4 + static_cast<std::size_t>(c)) * 2, 2);
      out[i][c] = io::half_to_float(h);
    }
  return out;
}

// Runs one pass of `type` over `in` with `given` params (near and far set: no scene), keeping
// every scratch image and the guard counters, and reads them all back.
GpuDof run_dof(const std::string& type, const ref::Frame& in, Values given) {
  auto& ctx = test::vk_context();
  const auto kW = static_cast<std::uint32_t>(in.w), kH = static_cast<std::uint32_t>(in.h);
  given["near"] = {kNear, {}};
  given["far"] = {kFar, {}};
  std::vector<std::uint8_t> color(in.color.size() * 16), depth(in.depth.size() * 4);
  std::memcpy(color.data(), in.color.data(), color.size());
  std::memcpy(depth.data(), in.depth.data(), depth.size());
  vk::Texture2D tc(ctx, kW, kH, VK_FORMAT_R32G32B32A32_SFLOAT, color);
  vk::Texture2D tz(ctx, kW, kH, VK_FORMAT_R32_SFLOAT, depth);
  const ExternalState ready{Layout::shader_read_only, kStageComputeShader, kAccessNone};
  GraphBuilder b({kW, kH});
  b.texture("color", Format::rgba32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("depth", Format::r32f).extent(kW, kH).imported(ready, ready, true);
  b.texture("out", Format::rgba32f);
  b.buffer("guards", 8);
  auto p = b.pass("dof", type);
  for (const auto& [k, v] : given) p.param(k, v);
  p.read("color", Access::sampled, "color")
      .read("depth", Access::sampled, "depth")
      .write("out", Access::storage_write, "color")
      .write("guards", Access::storage_write, "guards");
  const bool gather = type == "dof.gather";
  const auto lib = passes::builtin_pass_library();
  const PassType& schema = *lib.schemas().find(type);
  Diagnostics d;
  const Params params(schema, "dof", bind_params(schema, "dof", given, {}, d), &lib.find(type)->enums);
  const bool median = gather && params.as_bool("median");
  b.output("out");
  b.output("guards");
  for (const char* s : {"dof.coc", "dof.tiles"}) b.output(s);
  if (gather) b.output("dof.layers");
  if (median) b.output("dof.filtered");
  vk::GpuGraphOptions o;
  o.imports["color"] = {tc.image(), tc.view(), {kW, kH}, 1};
  o.imports["depth"] = {tz.image(), tz.view(), {kW, kH}, 1};
  GpuDof r;
  vk::GpuGraph g(ctx, std::move(b).build(), lib, o, d);
  EXPECT_TRUE(g.ok()) << d.format();
  if (!g.ok()) return r;
  vk::Runner run(ctx);
  run.run_frame(g, 0);
  r.u = passes::dof_uniforms(params, {kW, kH}, {kNear, kFar}, !gather, true);
  {
    const auto c = g.read("dof.coc", 0);
    r.coc.resize(std::size_t{kW} * kH);
    for (std::size_t i = 0; i < r.coc.size(); ++i) {
      std::uint16_t h;
      std::memcpy(&h, c->bytes.data() + i * 2, 2);
      r.coc[i] = io::half_to_float(h);
    }
  }
  {
    r.tiles.tx = r.u.tiles.y;
    r.tiles.ty = r.u.tiles.z;
    for (std::uint32_t layer = 0; layer < 2; ++layer) {
      const auto t = g.read("dof.tiles", 0, layer);
      auto& dst = layer == 0 ? r.tiles.base : r.tiles.dilated;
      dst.resize(static_cast<std::size_t>(r.tiles.tx * r.tiles.ty));
      for (int y = 0; y < r.tiles.ty; ++y)
        for (int x = 0; x < r.tiles.tx; ++x)
          std::memcpy(&dst[static_cast<std::size_t>(y * r.tiles.tx + x)],
                      t->bytes.data() + (static_cast<std::size_t>(y) * t->extent.width + static_cast<std::size_t>(x)) * 8, 8);
    }
  }
  auto read_layers = [&](const char* name, ref::Layers& l) {
    const bool half_res = (r.u.modes.z & gpu::kDofHalfRes) != 0;
    l.w = half_res ? std::max(in.w / 2, 1) : in.w;
    l.h = half_res ? std::max(in.h / 2, 1) : in.h;
    for (std::uint32_t layer = 0; layer < 2; ++layer) {
      const auto all = layer_floats(*g.read(name, 0, layer));
      const auto width = g.read(name, 0, layer)->extent.width;
      auto& dst = layer == 0 ? l.near : l.far;
      dst.resize(static_cast<std::size_t>(l.w * l.h));
      for (int y = 0; y < l.h; ++y)
        for (int x = 0; x < l.w; ++x)
          dst[static_cast<std::size_t>(y * l.w + x)] = all[static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)];
    }
  };
  if (gather) read_layers("dof.layers", r.layers);
  if (median) read_layers("dof.filtered", r.filtered);
  const auto out = g.read("out", 0);
  r.color.resize(std::size_t{kW} * kH);
  for (std::size_t i = 0; i < r.color.size(); ++i) std::memcpy(&r.color[i], out->bytes.data() + i * 16, 12);
  const auto gb = g.read_buffer("guards", 0);
  std::memcpy(r.guards, gb->data(), 8);
  EXPECT_EQ(ctx.validation_counts().errors, 0) << test::validation_text(ctx);
  r.ok = true;
  return r;
}

// Random colours and a depth of a few planes at random distances, some pixels on the sky.
ref::Frame random_frame(int w, int h, std::uint32_t seed, double focus) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ref::Frame f;
  f.w = w;
  f.h = h;
  for (int i = 0; i < w * h; ++i) {
    f.color.emplace_back(4 * u01(rng), 4 * u01(rng), 4 * u01(rng), 1.0);
    const double r = u01(rng);
    const double z = r < 0.05 ? 0.0 : focus * (0.3 + 3.0 * u01(rng));
    f.depth.push_back(z == 0.0 ? 0.0f : reverse_z(z));
  }
  // Blocks of one depth, so tiles hold edges and flat parts.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x / 5 + y / 7) % 3 == 0) f.depth[f.at(x, y)] = f.depth[f.at(x / 5 * 5, y / 7 * 7)];
  return f;
}

bool close(float got, float want, float tol = 1e-3f) {
  return std::abs(got - want) <= tol * std::max(1.0f, std::abs(want));
}

int count_mismatches(const std::vector<glm::vec4>& got, const std::vector<glm::vec4>& want, const char* what, float tol) {
  int wrong = 0;
  for (std::size_t i = 0; i < got.size(); ++i)
    for (int c = 0; c < 4; ++c)
      if (!close(got[i][c], want[i][c], tol) && wrong++ < 3)
        ADD_FAILURE() << what << " texel " << i << " channel " << c << ": GPU " << got[i][c] << ", CPU " << want[i][c];
  return wrong;
}

int count_mismatches(const std::vector<glm::vec3>& got, const std::vector<glm::vec3>& want, const char* what, float tol) {
  int wrong = 0;
  for (std::size_t i = 0; i < got.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!close(got[i][c], want[i][c], tol) && wrong++ < 3)
        ADD_FAILURE() << what << " pixel " << i << " channel " << c << ": GPU " << got[i][c] << ", CPU " << want[i][c];
  return wrong;
}

// Checks every dispatch of a dof.gather run against the CPU, each from the GPU's previous stage.
void check_gather(const GpuDof& g, const ref::Frame& in, const std::string& what) {
  SCOPED_TRACE(what);
  const auto coc = ref::coc(g.u, in);
  for (std::size_t i = 0; i < coc.size(); ++i)
    ASSERT_TRUE(close(g.coc[i], coc[i], 2e-3f)) << "CoC " << i << ": " << g.coc[i] << " vs " << coc[i];
  const auto tiles = ref::tiles(g.u, in, g.coc);
  EXPECT_EQ(g.tiles.base, tiles.base);
  EXPECT_EQ(g.tiles.dilated, tiles.dilated);
  const auto layers = ref::gather(g.u, in, g.coc, g.tiles);
  EXPECT_EQ(count_mismatches(g.layers.near, layers.near, "near layer", 1e-3f), 0);
  EXPECT_EQ(count_mismatches(g.layers.far, layers.far, "far layer", 1e-3f), 0);
  EXPECT_EQ(g.guards[0], layers.background_guards);
  EXPECT_EQ(g.guards[1], layers.foreground_guards);
  const bool median = (g.u.modes.z & gpu::kDofMedian) != 0;
  if (median) {
    const auto m = ref::median(g.layers);
    EXPECT_EQ(count_mismatches(g.filtered.near, m.near, "median near", 0.0f), 0);
    EXPECT_EQ(count_mismatches(g.filtered.far, m.far, "median far", 0.0f), 0);
  }
  const auto out = ref::composite(g.u, in, g.coc, median ? g.filtered : g.layers);
  EXPECT_EQ(count_mismatches(g.color, out, "composite", 1e-3f), 0);
}

TEST(VkDof, CocMatchesTheThinLensAndFlipsSignAtTheFocusDistance) {
  ref::Frame f;
  f.w = 64;
  f.h = 8;
  const double focus = 3.0;
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) {
      const double z = 0.5 * std::pow(2.0, 6.0 * x / (f.w - 1));  // 0.5 m to 32 m
      f.color.emplace_back(1.0f);
      f.depth.push_back(reverse_z(z));
    }
  const Values v{{"focus_distance", {focus, {}}}, {"f_number", {2.0, {}}}, {"focal_length", {85.0, {}}},
                 {"max_coc", {40.0, {}}}};
  const auto g = run_dof("dof.gather", f, v);
  ASSERT_TRUE(g.ok);
  passes::ThinLens lens;
  lens.focal_m = 0.085;
  lens.f_number = 2.0;
  lens.focus_m = focus;
  lens.max_coc_px = 40.0;
  for (int x = 0; x < f.w; ++x) {
    const double z = 0.5 * std::pow(2.0, 6.0 * x / (f.w - 1));
    const double want = lens.coc_px(z, 64);
    const float got = g.coc[f.at(x, 3)];
    // Half precision, and the depth's round trip through reverse-Z in float.
    EXPECT_NEAR(got, want, 2e-3 * std::max(1.0, std::abs(want)) + 1e-3) << "z " << z;
    if (z < focus * 0.99) {
      EXPECT_LT(got, 0.0f) << "in front of the focal plane the CoC is negative, z " << z;
    }
    if (z > focus * 1.01) {
      EXPECT_GT(got, 0.0f) << "behind it, positive, z " << z;
    }
  }
  // The thin lens by hand: 85 mm at f/2 focused at 3 m, 36 mm over 64 px:
  // K = 0.5 * 0.085^2 / (2 * 2.915) * 64 / 0.036 = 1.1016 px, the CoC at infinity.
  EXPECT_NEAR(lens.coc_px(1e30, 64), 1.1016, 1e-4);
  EXPECT_NEAR(lens.coc_px(1.5, 64), -1.1016, 1e-4) << "at half the focus distance, as far in front";
}

TEST(VkDof, TilesAndTheirDilationMatchACpuReduction) {
  for (int tile : {4, 7, 16}) {
    const auto in = random_frame(45, 29, 11u + static_cast<unsigned>(tile), 3.0);
    const auto g = run_dof("dof.gather", in,
                           {{"tile_size", {std::int64_t{tile}, {}}}, {"focus_distance", {3.0, {}}}, {"f_number", {1.4, {}}}});
    ASSERT_TRUE(g.ok);
    const auto t = ref::tiles(g.u, in, g.coc);
    EXPECT_EQ(g.tiles.tx, std::max(1, 45 / tile));
    EXPECT_EQ(g.tiles.base, t.base) << "tile " << tile;
    EXPECT_EQ(g.tiles.dilated, t.dilated) << "tile " << tile;
  }
}

TEST(VkDof, GatherMatchesTheCpuKernelOnRandomInputs) {
  struct Config {
    const char* name;
    Values v;
  };
  const std::vector<Config> configs = {
      {"defaults", {}},
      {"tile depth, linear tiles", {{"separation", {std::string("tile_depth"), {}}}, {"tile_sampling", {std::string("linear"), {}}}}},
      {"no spread, no median", {{"spread", {false, {}}}, {"median", {false, {}}}}},
      {"half resolution, 5 rings", {{"half_resolution", {true, {}}}, {"rings", {std::int64_t{5}, {}}}}},
      {"2 rings, tiles of 8", {{"rings", {std::int64_t{2}, {}}}, {"tile_size", {std::int64_t{8}, {}}}}},
  };
  std::uint32_t seed = 1;
  for (const auto& c : configs) {
    Values v = c.v;
    v["focus_distance"] = {2.5, {}};
    v["f_number"] = {1.2, {}};
    v["focal_length"] = {85.0, {}};
    const auto in = random_frame(61, 37, seed++, 2.5);
    const auto g = run_dof("dof.gather", in, v);
    ASSERT_TRUE(g.ok);
    check_gather(g, in, c.name);
  }
}

TEST(VkDof, NaiveMatchesTheDocumentsShaderOnTheCpu) {
  struct Config {
    const char* name;
    Values v;
  };
  const std::vector<Config> configs = {
      {"as written", {}},
      {"by sample count", {{"normalization", {std::string("sample_count"), {}}}}},
      {"signed CoC", {{"coc_sign", {std::string("signed"), {}}}}},
      {"spread", {{"spread", {true, {}}}}},
      {"dilated, point tiles", {{"dilate_tiles", {true, {}}}, {"tile_sampling", {std::string("point"), {}}}}},
      {"3 samples", {{"num_samples", {std::int64_t{3}, {}}}}},
  };
  std::uint32_t seed = 20;
  for (const auto& c : configs) {
    SCOPED_TRACE(c.name);
    Values v = c.v;
    v["focus_distance"] = {2.5, {}};
    v["f_number"] = {1.2, {}};
    v["focal_length"] = {85.0, {}};
    const auto in = random_frame(53, 41, seed++, 2.5);
    const auto g = run_dof("dof.naive", in, v);
    ASSERT_TRUE(g.ok);
    const auto coc = ref::coc(g.u, in);
    for (std::size_t i = 0; i < coc.size(); ++i) ASSERT_TRUE(close(g.coc[i], coc[i], 2e-3f)) << i;
    const auto t = ref::tiles(g.u, in, g.coc);
    EXPECT_EQ(g.tiles.dilated, t.dilated);
    const auto want = ref::naive(g.u, in, g.coc, g.tiles);
    EXPECT_EQ(count_mismatches(g.color, want.color, "naive", 1e-3f), 0);
    EXPECT_EQ(g.guards[0], want.background_guards);
    EXPECT_EQ(g.guards[1], want.foreground_guards);
  }
}

// The largest value of each channel over the image (finite values only).
glm::vec3 max_of(const std::vector<glm::vec4>& v) {
  glm::vec3 m(0.0f);
  for (const auto& c : v)
    for (int k = 0; k < 3; ++k)
      if (std::isfinite(c[k])) m[k] = std::max(m[k], c[k]);
  return m;
}

TEST(VkDof, WithNoBlurTheOutputIsTheInput) {
  for (const char* type : {"dof.gather", "dof.naive"}) {
    SCOPED_TRACE(type);
    // Every pixel at the focus distance: CoC 0 everywhere.
    ref::Frame flat = random_frame(40, 24, 5, 3.0);
    for (auto& d : flat.depth) d = reverse_z(3.0);
    const auto a = run_dof(type, flat, {{"focus_distance", {3.0, {}}}, {"f_number", {1.0, {}}}});
    ASSERT_TRUE(a.ok);
    for (std::size_t i = 0; i < a.color.size(); ++i)
      for (int k = 0; k < 3; ++k)
        ASSERT_TRUE(close(a.color[i][k], flat.color[i][k])) << "pixel " << i << ": " << a.color[i][k] << " vs " << flat.color[i][k];
    // Depths everywhere but max_coc 0.
    const ref::Frame any = random_frame(40, 24, 6, 3.0);
    const auto b = run_dof(type, any, {{"max_coc", {0.0, {}}}});
    ASSERT_TRUE(b.ok);
    for (std::size_t i = 0; i < b.color.size(); ++i)
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(close(b.color[i][k], any.color[i][k])) << "pixel " << i;
  }
}

TEST(VkDof, ACocFarBeyondTheTileIsClampedWithoutHolesOrSeams) {
  // A smooth colour ramp on a far plane tilted away: every CoC at max_coc (48 px, three tiles of
  // 16), reaching far past the dilated tiles.
  ref::Frame f;
  f.w = 96;
  f.h = 64;
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) {
      f.color.emplace_back(0.5f + 0.5f * std::sin(0.2f * static_cast<float>(x)),
                           0.5f + 0.5f * std::cos(0.15f * static_cast<float>(y)), 0.5f, 1.0f);
      f.depth.push_back(reverse_z(20.0 + 0.5 * x));
    }
  const auto g = run_dof("dof.gather", f,
                         {{"focus_distance", {0.3, {}}}, {"f_number", {0.5, {}}}, {"focal_length", {100.0, {}}},
                          {"max_coc", {48.0, {}}}});
  ASSERT_TRUE(g.ok);
  for (float c : g.coc) ASSERT_FLOAT_EQ(c, 48.0f) << "clamped to max_coc";
  check_gather(g, f, "huge CoC");
  // No holes: every pixel keeps a colour of the ramp's range (all of it is lit, above 0.2).
  float lowest = 1e9f;
  for (const auto& c : g.color) lowest = std::min({lowest, c.x, c.y, c.z});
  EXPECT_GT(lowest, 0.2f);
  // No seams: the step between neighbouring columns at tile edges is no larger than 2x the
  // largest step inside tiles (a uniform CoC reads the same radius in every tile).
  double edge = 0, inside = 0;
  for (int x = 1; x < f.w; ++x) {
    double step = 0;
    for (int y = 0; y < f.h; ++y) step = std::max(step, static_cast<double>(glm::length(g.color[f.at(x, y)] - g.color[f.at(x - 1, y)])));
    (x % 16 == 0 ? edge : inside) = std::max(x % 16 == 0 ? edge : inside, step);
  }
  EXPECT_LE(edge, 2.0 * inside + 1e-3) << "tile-edge step " << edge << ", inside " << inside;
}

TEST(VkDof, FocusAtTheNearAndTheFarPlane) {
  for (const char* type : {"dof.gather", "dof.naive"}) {
    for (double focus : {kNear, kFar}) {
      SCOPED_TRACE(std::string(type) + " focus " + std::to_string(focus));
      const auto in = random_frame(48, 32, 9, 3.0);
      const auto g = run_dof(type, in, {{"focus_distance", {focus, {}}}, {"f_number", {1.4, {}}}, {"focal_length", {35.0, {}}}});
      ASSERT_TRUE(g.ok);
      for (std::size_t i = 0; i < g.coc.size(); ++i) {
        ASSERT_TRUE(std::isfinite(g.coc[i]));
        if (focus == kNear) {
          EXPECT_GE(g.coc[i], 0.0f) << "all behind the focal plane";
        }
        if (focus == kFar && in.depth[i] > 0.0f) {
          EXPECT_LE(g.coc[i], 0.0f) << "all in front of it";
        }
      }
      const glm::vec3 hi = max_of(in.color);
      for (const auto& c : g.color)
        for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(c[k]) && c[k] >= 0.0f && c[k] <= hi[k] * 1.001f) << c[k];
    }
  }
}

TEST(VkDof, AnInFocusPixelWhoseNeighboursAllWeighZeroKeepsItsColour) {
  // The left half in focus, the right half far behind (a large tile CoC): with the spread term,
  // the in-focus pixels next to the blurred half gather nothing from their neighbours (no sample's
  // CoC reaches them) and the empty layer's division is guarded.
  ref::Frame f = random_frame(64, 32, 13, 3.0);
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) f.depth[f.at(x, y)] = reverse_z(x < 32 ? 3.0 : 60.0);
  // 200 mm at f/1.4 on 64 px: the far half's CoC is about 8.6 px. The tile map is read point by
  // point (dof.naive's linear reading, as the document wrote it, blurs in-focus pixels next to a
  // blurred tile: checked below).
  const Values lens{{"focus_distance", {3.0, {}}}, {"f_number", {1.4, {}}}, {"focal_length", {200.0, {}}},
                    {"spread", {true, {}}}, {"tile_sampling", {std::string("point"), {}}}};
  for (const char* type : {"dof.gather", "dof.naive"}) {
    SCOPED_TRACE(type);
    const auto g = run_dof(type, f, lens);
    ASSERT_TRUE(g.ok);
    EXPECT_GT(g.guards[0] + g.guards[1], 0u) << "some layer had no weight";
    for (int y = 0; y < f.h; ++y)
      for (int x = 0; x < 28; ++x)
        for (int k = 0; k < 3; ++k) {
          const float got = g.color[f.at(x, y)][k];
          ASSERT_TRUE(std::isfinite(got));
          ASSERT_TRUE(close(got, f.color[f.at(x, y)][k])) << "pixel " << x << "," << y << ": " << got;
        }
  }
  // Linear tile sampling spreads the blurred tile's CoC over half the in-focus tile beside it.
  Values linear = lens;
  linear["tile_sampling"] = {std::string("linear"), {}};
  const auto g = run_dof("dof.naive", f, linear);
  ASSERT_TRUE(g.ok);
  int blurred = 0;
  for (int y = 0; y < f.h; ++y)
    for (int x = 10; x < 28; ++x) blurred += !close(g.color[f.at(x, y)].x, f.color[f.at(x, y)].x, 1e-2f);
  EXPECT_GT(blurred, f.h * 18 / 2) << "the document's tile-edge artifact";
}

TEST(VkDof, NanAndHugeColoursGiveFiniteBoundedOutput) {
  ref::Frame f = random_frame(48, 32, 17, 3.0);
  for (std::size_t i = 0; i < f.color.size(); i += 7) f.color[i] = glm::vec4(std::nanf(""), 1e4f, INFINITY, 1.0f);
  for (std::size_t i = 3; i < f.color.size(); i += 11) f.color[i] = glm::vec4(1e4f, -INFINITY, std::nanf(""), 1.0f);
  for (const char* type : {"dof.gather", "dof.naive"}) {
    SCOPED_TRACE(type);
    const auto g = run_dof(type, f, {{"focus_distance", {3.0, {}}}, {"f_number", {1.4, {}}}, {"focal_length", {85.0, {}}}});
    ASSERT_TRUE(g.ok);
    for (const auto& c : g.color)
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(c[k]) && c[k] >= 0.0f && c[k] <= 1e4f * 1.001f) << c[k];
    if (std::string(type) == "dof.gather") check_gather(g, f, "NaN and 1e4");
  }
}

TEST(VkDof, OneByOneAndThreeByThreeTargets) {
  for (int size : {1, 3}) {
    for (const char* type : {"dof.gather", "dof.naive"}) {
      SCOPED_TRACE(std::string(type) + " " + std::to_string(size));
      const auto in = random_frame(size, size, 23, 2.0);
      for (bool half : {false, true}) {
        if (half && std::string(type) != "dof.gather") continue;
        Values v{{"focus_distance", {2.0, {}}}, {"f_number", {1.0, {}}}, {"focal_length", {85.0, {}}}};
        if (half) v["half_resolution"] = {true, {}};
        const auto g = run_dof(type, in, v);
        ASSERT_TRUE(g.ok);
        for (const auto& c : g.color)
          for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(c[k]));
        if (std::string(type) == "dof.gather") {
          check_gather(g, in, half ? "half" : "full");
        } else {
          const auto want = ref::naive(g.u, in, g.coc, g.tiles);
          EXPECT_EQ(count_mismatches(g.color, want.color, "naive", 1e-3f), 0);
        }
      }
    }
  }
}

}  // namespace dof_test
}  // namespace
}  // namespace fg
