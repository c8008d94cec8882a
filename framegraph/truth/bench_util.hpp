#pragma once
// Measurements shared by the GPU benchmarks: medians, wall time of whole frames, and the
// same-bytes compute copy that per-pass times are compared against.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fg_vk_shaders.hpp"
#include "framegraph/core/builder.hpp"
#include "framegraph/vk/callback_pass.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/runner.hpp"

namespace fg::bench {

/// Command-line options of a benchmark program: each takes one value. An unknown option, a
/// missing value or a value its handler rejects prints the usage and exits non-zero, so a typo
/// never starts a half-hour run with the defaults; --help prints the usage and exits 0.
class Args {
 public:
  explicit Args(std::string usage) : usage_(std::move(usage)) {}
  /// `apply` returns false when the value is invalid.
  Args& option(std::string name, std::string help, std::function<bool(const std::string&)> apply) {
    options_.push_back({std::move(name), std::move(help), std::move(apply)});
    return *this;
  }
  void parse(int argc, char** argv) const {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        print(stdout);
        std::exit(0);
      }
      const Option* o = nullptr;
      for (const auto& c : options_)
        if (c.name == a) o = &c;
      if (!o) fail("unknown option '" + a + "'");
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      const std::string v = argv[++i];
      if (!o->apply(v)) fail("invalid value '" + v + "' for " + a);
    }
  }

 private:
  struct Option {
    std::string name, help;
    std::function<bool(const std::string&)> apply;
  };
  [[noreturn]] void fail(const std::string& why) const {
    std::fprintf(stderr, "error: %s\n", why.c_str());
    print(stderr);
    std::exit(2);
  }
  void print(std::FILE* f) const {
    std::fprintf(f, "usage: %s\n", usage_.c_str());
    for (const auto& o : options_) std::fprintf(f, "  %-12s %s\n", o.name.c_str(), o.help.c_str());
  }
  std::string usage_;
  std::vector<Option> options_;
};

/// Parses a positive integer in [lo, hi] into `out`.
inline bool parse_int(const std::string& v, int lo, int hi, int& out) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < lo || n > hi) return false;
  out = static_cast<int>(n);
  return true;
}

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

/// Median wall time of what each graph of `with` adds over graph `without`: frames of them all
/// alternate (`without`, then each of `with` in turn), after 3 warm-up rounds, and the median of
/// each one's differences from `without` is taken, so a drift of the machine's speed (common
/// here) cancels and touches all of them alike.
inline std::vector<double> paired_wall_ms(vk::Context& ctx, const std::vector<vk::GpuGraph*>& with,
                                          vk::GpuGraph& without, int frames) {
  vk::Runner run(ctx);
  auto wall = [&](vk::GpuGraph& g, std::uint64_t f) {
    const auto t0 = std::chrono::steady_clock::now();
    run.run_frame(g, f);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<std::vector<double>> d(with.size());
  for (int f = 0; f < frames + 3; ++f) {
    const double b = wall(without, static_cast<std::uint64_t>(f));
    for (std::size_t k = 0; k < with.size(); ++k) {
      const double a = wall(*with[k], static_cast<std::uint64_t>(f));
      if (f >= 3) d[k].push_back(a - b);
    }
  }
  std::vector<double> out;
  for (auto& v : d) out.push_back(std::max(0.0, median(v)));
  return out;
}

/// The same for one graph.
inline double paired_wall_ms(vk::Context& ctx, vk::GpuGraph& with, vk::GpuGraph& without, int frames) {
  return paired_wall_ms(ctx, std::vector<vk::GpuGraph*>{&with}, without, frames).front();
}

/// The two graphs a copy is measured with: `fill` clears `src`; with `with_copy`, `copy` then
/// copies it into `dst`. Both passes are callback passes running the backend's own bypass shaders
/// (util/clear.comp, util/copy.comp).
inline GraphDesc copy_graph(bool with_copy, Format format, Extent2D extent, vk::PassLibrary& lib) {
  using Kind = vk::ComputeBinding::Kind;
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
}

/// Wall time of one compute copy of a `format` texture of `extent`: a frame that clears and copies,
/// minus a frame that only clears. For benchmarks whose passes are timed by wall clock the same
/// way; 0 when the difference drowns in the noise.
inline double copy_ms(vk::Context& ctx, Format format, Extent2D extent, int frames) {
  vk::PassLibrary with_lib, without_lib;
  Diagnostics d;
  vk::GpuGraph with(ctx, copy_graph(true, format, extent, with_lib), with_lib, {}, d);
  vk::GpuGraph without(ctx, copy_graph(false, format, extent, without_lib), without_lib, {}, d);
  if (!with.ok() || !without.ok()) return 0;
  return std::max(0.0, frame_wall_ms(ctx, with, frames) - frame_wall_ms(ctx, without, frames));
}

/// GPU time of the same copy as its pass's timestamps give it, passes serialised: the median over
/// `frames` frames after 3 warm-up frames. The instrument per-pass times are taken with
/// (GpuGraph::pass_milliseconds), so the ratio of a pass to it compares like with like: at small
/// sizes the wall-clock difference of copy_ms() is within the noise of a frame's submission and
/// can come out as 0. 0 when the queue has no timestamps.
inline double copy_timestamp_ms(vk::Context& ctx, Format format, Extent2D extent, int frames) {
  vk::PassLibrary lib;
  Diagnostics d;
  vk::GpuGraphOptions go;
  go.serialize_for_timing = true;
  vk::GpuGraph g(ctx, copy_graph(true, format, extent, lib), lib, go, d);
  if (!g.ok()) return 0;
  const auto& order = g.plan().order;
  std::size_t at = order.size();
  for (std::size_t i = 0; i < order.size(); ++i)
    if (g.plan().graph.passes[static_cast<std::size_t>(order[i])].name == "copy") at = i;
  if (at == order.size()) return 0;
  vk::Runner run(ctx);
  std::vector<double> ms;
  for (int f = 0; f < frames + 3; ++f) {
    run.run_frame(g, static_cast<std::uint64_t>(f));
    if (f >= 3) ms.push_back(g.pass_milliseconds()[at]);
  }
  return median(ms);
}

}  // namespace fg::bench
