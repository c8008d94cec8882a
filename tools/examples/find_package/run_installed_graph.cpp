// Renders the installed graphs/taa_only.yaml with the installed built-in passes on the first
// Vulkan device (lavapipe on a machine without a GPU): the SPIR-V compiled into the libraries and
// the graphs installed beside them are all it needs. Exit status 0 when the frames render and the
// displayed image is not blank.
#include <cstdio>
#include <exception>

#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/runner.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "passes/vk_builtin.hpp"

int main() {
  try {
    fg::Diagnostics diags;
    const fg::Registry reg = fg::passes::builtin_registry();
    const auto graph = fg::yaml::load_graph_file(std::string(FRAMEGRAPH_GRAPHS_DIR) + "/taa_only.yaml", reg, diags);
    fg::scene::Runtime rt;
    if (auto scene = fg::scene::make_builtin_scene("room", diags)) rt.scene = std::move(*scene);
    if (auto path = fg::scene::camera_path("translating", rt.scene, diags)) rt.path = *path;
    if (!graph || diags.has_errors()) {
      std::fputs(diags.format().c_str(), stderr);
      return 1;
    }
    fg::vk::Context ctx;
    fg::vk::GpuGraphOptions o;
    o.compile.output_size = {64, 36};
    o.runtime = &rt;
    fg::vk::GpuGraph gpu(ctx, *graph, fg::passes::builtin_pass_library(), o, diags);
    if (!gpu.ok()) {
      std::fputs(diags.format().c_str(), stderr);
      return 1;
    }
    fg::vk::Runner run(ctx);
    for (std::uint64_t f = 0; f < 4; ++f) run.run_frame(gpu, f);
    const auto ldr = gpu.read("ldr", 3);
    if (!ldr) {
      std::fputs("cannot read 'ldr'\n", stderr);
      return 1;
    }
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < ldr->bytes.size(); ++i)
      if (i % 4 != 3) sum += ldr->bytes[i];
    const double mean = static_cast<double>(sum) / (static_cast<double>(ldr->bytes.size()) * 0.75);
    std::printf("rendered 4 frames of taa_only.yaml at 64x36 on %s: mean display value %.1f of 255\n",
                ctx.device_name().c_str(), mean);
    return mean > 10.0 && mean < 245.0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "run_installed_graph: %s\n", e.what());
    return 1;
  }
}
