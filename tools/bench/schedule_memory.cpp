// `schedule: memory` against the declaration order on seeded random DAGs (tests/unit/random_graph.hpp):
// the peak-live reduction (median and worst over `graphs` graphs), then the compile time of both
// at 10, 100, 1000 and 10 000 passes, alternating in one process, medians of 11 (pin it: taskset -c 0).
//
//   fg_bench_schedule [graphs=300]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "tests/unit/random_graph.hpp"

namespace {

fg::CompiledGraph compiled(const fg::GraphDesc& g, fg::Schedule s) {
  fg::CompileOptions opts;
  opts.schedule = s;
  fg::Diagnostics d;
  return fg::compile(g, opts, d);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_to_compile(const fg::GraphDesc& g, fg::Schedule s, int reps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) {
    auto plan = compiled(g, s);
    if (plan.order.empty()) std::abort();  // keeps the work
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

}  // namespace

int main(int argc, char** argv) {
  const int graphs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 300;
  std::vector<double> ratio;
  int improved = 0;
  for (int k = 0; k < graphs; ++k) {
    const auto seed = static_cast<std::uint32_t>(k + 1);
    const fg::GraphDesc g = fg::test::random_graph(seed, fg::test::random_pass_count(seed));
    const auto a = compiled(g, fg::Schedule::declaration).memory.peak_live_bytes;
    const auto b = compiled(g, fg::Schedule::memory).memory.peak_live_bytes;
    ratio.push_back(a ? static_cast<double>(b) / static_cast<double>(a) : 1.0);
    improved += b < a;
  }
  std::sort(ratio.begin(), ratio.end());
  std::vector<double> lowered(ratio.begin(), ratio.begin() + improved);
  std::printf(
      "random DAGs (10..500 passes): %d graphs, %d lower; peak-live memory/declaration: median %.4f, "
      "best %.4f, worst %.4f\n",
      graphs, improved, ratio[ratio.size() / 2], ratio.front(), ratio.back());
  if (!lowered.empty()) std::printf("  of those lower: median %.4f\n", lowered[lowered.size() / 2]);
  for (int n : {10, 100, 1000, 10000}) {
    const fg::GraphDesc g = fg::test::random_graph(7, n);
    const int reps = n >= 10000 ? 1 : (n >= 1000 ? 5 : (n >= 100 ? 50 : 500));
    std::vector<double> decl, mem;
    for (int i = 0; i < 11; ++i) {
      decl.push_back(seconds_to_compile(g, fg::Schedule::declaration, reps));
      mem.push_back(seconds_to_compile(g, fg::Schedule::memory, reps));
    }
    std::printf("compile, %4d passes: declaration %8.1f us, memory %8.1f us, %.2fx\n", n, median(decl) * 1e6,
                median(mem) * 1e6, median(mem) / median(decl));
  }
  return 0;
}
