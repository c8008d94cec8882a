// How close the memory plan comes to its lower bound: aliased_bytes / peak_live_bytes (both as
// MemoryPlan reports them, over every placed resource, history slots and cached heaps included)
// on graphs/default.yaml at 1280x720, 1920x1080 and 3840x2160, and its median and worst over
// seeded random DAGs (tests/unit/random_graph.hpp, seeds 1..graphs, 10 to 500 passes). The
// compile time of the placement's hard shapes is in fg_bench_compile (BM_GatherCompile,
// BM_LongLifetimesCompile).
//
// With `-t` it also prints how long the DAGs with history take to compile: the sum over graphs of
// the fastest of 7 compiles each (run it under taskset -c 1 on a quiet core).
//
//   fg_bench_placement [graphs=300] [-v (each graph above 1.01) | -t]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "tests/unit/random_graph.hpp"

namespace {

double ratio(const fg::MemoryPlan& m) {
  return static_cast<double>(m.aliased_bytes) / static_cast<double>(std::max<std::uint64_t>(m.peak_live_bytes, 1));
}

}  // namespace

int main(int argc, char** argv) {
  const int graphs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 300;
  const bool verbose = argc > 2 && std::string(argv[2]) == "-v";
  const bool timed = argc > 2 && std::string(argv[2]) == "-t";
  const fg::Registry reg = fg::passes::builtin_registry();
  fg::Diagnostics diags;
  const auto g = fg::yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/graphs/default.yaml", reg, diags);
  if (!g) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    return 1;
  }
  for (const fg::Extent2D size : {fg::Extent2D{1280, 720}, fg::Extent2D{1920, 1080}, fg::Extent2D{3840, 2160}}) {
    fg::CompileOptions opts;
    opts.output_size = size;
    fg::Diagnostics d;
    const auto m = fg::compile(*g, opts, d).memory;
    std::printf("default.yaml %ux%u: aliased %llu, peak-live %llu, ratio %.4f\n", size.width, size.height,
                static_cast<unsigned long long>(m.aliased_bytes), static_cast<unsigned long long>(m.peak_live_bytes),
                ratio(m));
  }
  // With and without history and cached resources (the second: the general heap alone).
  for (const bool slots : {true, false}) {
    fg::test::RandomGraphOptions gopt;
    gopt.history = gopt.cached = slots;
    std::vector<double> r;
    for (int k = 0; k < graphs; ++k) {
      const auto seed = static_cast<std::uint32_t>(k + 1);
      fg::Diagnostics d;
      const auto plan = fg::compile(fg::test::random_graph(seed, fg::test::random_pass_count(seed), gopt), {}, d);
      r.push_back(ratio(plan.memory));
      if (verbose && r.back() > 1.01) std::printf("  seed %d: %.4f\n", k + 1, r.back());
    }
    const auto above = [&r](double limit) {
      return static_cast<int>(std::count_if(r.begin(), r.end(), [limit](double x) { return x > limit; }));
    };
    const auto worst = std::max_element(r.begin(), r.end());
    std::vector<double> sorted = r;
    std::sort(sorted.begin(), sorted.end());
    std::printf(
        "random DAGs%s: %d graphs, %d at the bound; aliased/peak-live median %.4f, worst %.4f (seed %d); %d above "
        "1.01\n",
        slots ? "" : " without history or cached", graphs, graphs - above(1.0), sorted[sorted.size() / 2], *worst,
        static_cast<int>(worst - r.begin()) + 1, above(1.01));
  }
  if (timed) {
    double total = 0, slowest = 0;
    int slowest_seed = 0;
    for (int k = 0; k < graphs; ++k) {
      const auto seed = static_cast<std::uint32_t>(k + 1);
      const fg::GraphDesc dag = fg::test::random_graph(seed, fg::test::random_pass_count(seed));
      double best = 0;
      for (int rep = 0; rep < 7; ++rep) {
        fg::Diagnostics d;
        const auto t0 = std::chrono::steady_clock::now();
        const auto plan = fg::compile(dag, {}, d);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        best = rep == 0 ? us : std::min(best, us);
      }
      total += best;
      if (best > slowest) slowest = best, slowest_seed = k + 1;
    }
    std::printf("compile time of the random DAGs: %.0f us in all, the slowest %.0f us (seed %d)\n", total, slowest,
                slowest_seed);
  }
  return 0;
}
