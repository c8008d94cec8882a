#pragma once
// Measurements shared by the GPU benchmarks: medians, wall time of whole frames, and the
// same-bytes compute copy that per-pass times are compared against.

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "fg_vk_shaders.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/vk/callback_pass.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/runner.hpp"

namespace fg::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Median wall time of a submitted-and-waited frame of `g`, after 3 warm-up frames (the first
/// dispatch of each pipeline pays its LLVM compile on lavapipe).
inline double frame_wall_ms(vk::Context& ctx, vk::GpuGraph& g, int frames) {
  vk::Runner run(ctx);
  std::vector<double> ms;
  for (int f = 0; f < frames + 3; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    run.run_frame(g, static_cast<std::uint64_t>(f));
    if (f >= 3) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return median(ms);
}

/// Median wall time of what graph `with` adds over graph `without`: frames of the two alternate,
/// after 3 warm-up frames each, and the median of the pairs' differences is taken, so a drift of
/// the machine's speed (common here) cancels.
inline double paired_wall_ms(vk::Context& ctx, vk::GpuGraph& with, vk::GpuGraph& without, int frames) {
  vk::Runner run(ctx);
  auto wall = [&](vk::GpuGraph& g, std::uint64_t f) {
    const auto t0 = std::chrono::steady_clock::now();
    run.run_frame(g, f);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<double> d;
  for (int f = 0; f < frames + 3; ++f) {
    const double a = wall(with, static_cast<std::uint64_t>(f)), b = wall(without, static_cast<std::uint64_t>(f));
    if (f >= 3) d.push_back(a - b);
  }
  return std::max(0.0, median(d));
}

/// Wall time of one compute copy of a `format` texture of `extent`: a frame that clears and copies,
/// minus a frame that only clears. Both passes are callback passes running the backend's own
/// bypass shaders (util/clear.comp, util/copy.comp).
inline double copy_ms(vk::Context& ctx, Format format, Extent2D extent, int frames) {
  using Kind = vk::ComputeBinding::Kind;
  auto build = [&](bool with_copy, vk::PassLibrary& lib) {
    GraphBuilder b(extent);
    b.texture("src", format).extent(extent.width, extent.height);
    b.texture("dst", format).extent(extent.width, extent.height);
    vk::add_callback_pass(b, lib, "fill", {}, {{"out", "src", Access::storage_write}}, [](vk::CreateContext& cc) {
      auto pass = std::make_shared<vk::ComputePass>(
          cc, shaders::util::clear_comp(), std::vector<vk::ComputeBinding>{{cc.output("out"), Kind::storage_image}}, 0,
          cc.output("out"));
      return vk::RecordFn([pass](vk::RecordContext& rc) { pass->record(rc); });
    });
    if (with_copy) {
      vk::add_callback_pass(
          b, lib, "copy", {{"color", "src"}}, {{"color", "dst", Access::storage_write}}, [](vk::CreateContext& cc) {
            auto pass = std::make_shared<vk::ComputePass>(
                cc, shaders::util::copy_comp(),
                std::vector<vk::ComputeBinding>{{cc.input("color"), Kind::sampled},
                                                {cc.output("color"), Kind::storage_image}},
                0, cc.output("color"));
            return vk::RecordFn([pass](vk::RecordContext& rc) { pass->record(rc); });
          });
      b.output("dst");
    } else {
      b.output("src");
    }
    return std::move(b).build();
  };
  vk::PassLibrary with_lib, without_lib;
  Diagnostics d;
  vk::GpuGraph with(ctx, build(true, with_lib), with_lib, {}, d);
  vk::GpuGraph without(ctx, build(false, without_lib), without_lib, {}, d);
  if (!with.ok() || !without.ok()) return 0;
  return std::max(0.0, frame_wall_ms(ctx, with, frames) - frame_wall_ms(ctx, without, frames));
}

}  // namespace fg::bench
