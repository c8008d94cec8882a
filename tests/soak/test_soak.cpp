// The soak: thousands of frames on one device, the graph rebuilt at a new size every 100 frames
// and reloaded from its file every 500. Resident memory and the graph's device memory must stay
// flat after warm-up, and when the context is closed the validation layer's object tracking must
// find nothing a graph created still alive.
//
// FG_SOAK_FRAMES sets the length (default 5000); a longer run, for example
//   FG_SOAK_FRAMES=100000 ./build/tests/fg_soak_tests
// prints the same figures.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/camera_path.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"

namespace fg {
namespace {

std::uint64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

int soak_frames() {
  const char* env = std::getenv("FG_SOAK_FRAMES");
  const int n = env ? std::atoi(env) : 5000;
  return n >= 1000 ? n : 5000;
}

TEST(Soak, ResizingAndReloadingKeepsMemoryFlatAndLeavesNothingAlive) {
  const int frames = soak_frames();
  const std::string file = std::string(FG_SOURCE_DIR) + "/graphs/taa_only.yaml";
  const Registry reg = passes::builtin_registry();
  const auto lib = passes::builtin_pass_library();
  vk::ContextOptions co;
  co.validation = true;
  auto ctx = std::make_unique<vk::Context>(co);
  Diagnostics d;
  scene::Runtime rt;
  rt.scene = *scene::make_builtin_scene("room", d);
  rt.path = *scene::camera_path("rotating", rt.scene, d);
  const Extent2D sizes[] = {{64, 36}, {80, 45}};
  std::optional<GraphDesc> graph;
  std::unique_ptr<vk::GpuGraph> g;
  std::map<std::uint32_t, std::uint64_t> device_bytes;  // by width: the same every time
  std::uint64_t rss_warm = 0, rss_peak = 0;
  int rebuilds = 0, reloads = 0;
  {
    vk::Runner run(*ctx);
    for (int f = 0; f < frames; ++f) {
      if (f % 500 == 0) {
        graph = yaml::load_graph_file(file, reg, d);
        ASSERT_TRUE(graph.has_value()) << d.format();
        ++reloads;
      }
      if (f % 100 == 0) {
        g.reset();
        vk::GpuGraphOptions o;
        o.compile.output_size = sizes[(f / 100) % 2];
        o.runtime = &rt;
        g = std::make_unique<vk::GpuGraph>(*ctx, *graph, lib, o, d);
        ASSERT_TRUE(g->ok()) << d.format();
        auto [it, first] = device_bytes.emplace(o.compile.output_size->width, g->allocated_bytes());
        EXPECT_EQ(it->second, g->allocated_bytes()) << "device memory grew at frame " << f;
        (void)first;
        ++rebuilds;
      }
      run.run_frame(*g, static_cast<std::uint64_t>(f % 100));
      if (f == 999) rss_warm = resident_bytes();
      if (f >= 999) rss_peak = std::max(rss_peak, resident_bytes());
    }
    const auto out = g->read("ldr", 99);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->extent, sizes[((frames - 1) / 100) % 2]);
  }
  g.reset();
  const auto counts = ctx->close();
  const double growth_mib = static_cast<double>(rss_peak - rss_warm) / (1 << 20);
  std::printf(
      "[soak] %d frames, %d rebuilds, %d reloads; resident %.1f MiB after warm-up, peak %.1f MiB (+%.2f MiB); "
      "device memory %llu / %llu bytes at the two sizes; validation: %d errors, %d warnings\n",
      frames, rebuilds, reloads, static_cast<double>(rss_warm) / (1 << 20), static_cast<double>(rss_peak) / (1 << 20),
      growth_mib, static_cast<unsigned long long>(device_bytes[64]), static_cast<unsigned long long>(device_bytes[80]),
      counts.errors, counts.warnings);
  // Measured: +2.8 MiB from frame 1000 to 5000 (115.6 MiB after warm-up, 40 rebuilds, 8 reloads).
  EXPECT_LT(growth_mib, 8.0) << "resident memory grew after warm-up";
  EXPECT_EQ(counts.errors, 0);
  for (const auto& m : counts.messages) ADD_FAILURE() << m;
}

}  // namespace
}  // namespace fg
