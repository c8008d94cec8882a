// Declare + compile cost of synthetic graphs, and the memory the plan needs with and without
// aliasing. Run: ./build/tools/bench/fg_bench_compile [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "tools/bench/synthetic.hpp"

namespace {

void report_memory(benchmark::State& state, const fg::CompiledGraph& plan) {
  const double mib = 1024.0 * 1024.0;
  state.counters["unaliased_MiB"] = static_cast<double>(plan.memory.unaliased_bytes) / mib;
  state.counters["aliased_MiB"] = static_cast<double>(plan.memory.aliased_bytes) / mib;
  state.counters["peak_live_MiB"] = static_cast<double>(plan.memory.peak_live_bytes) / mib;
  state.counters["aliased_over_peak"] = static_cast<double>(plan.memory.aliased_bytes) /
                                        static_cast<double>(std::max<std::uint64_t>(plan.memory.peak_live_bytes, 1));
}

// Declare + compile of an n-pass chain per iteration: `recycle` declares into the last
// iteration's description and compiles into its plan.
void declare_and_compile(benchmark::State& state, bool recycle) {
  const int n = static_cast<int>(state.range(0));
  fg::GraphDesc g;
  fg::CompiledGraph plan;
  for (auto _ : state) {
    if (!recycle) g = {};  // fresh: last iteration's description goes before this one is declared
    g = fg::bench::synthetic_chain(n, {1920, 1080}, recycle ? &g : nullptr);
    fg::Diagnostics diags;
    plan = recycle ? fg::compile(g, {}, diags, std::move(plan)) : fg::compile(g, {}, diags);
    benchmark::DoNotOptimize(plan.order.data());
    if (diags.has_errors()) state.SkipWithError("synthetic graph failed to compile");
  }
  state.counters["per_pass"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetComplexityN(n);
  report_memory(state, plan);
}

// Declaring the graph is part of the measured work: that is what an engine pays each time it
// rebuilds its graph.
void BM_DeclareAndCompile(benchmark::State& state) { declare_and_compile(state, false); }
BENCHMARK(BM_DeclareAndCompile)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->Complexity();

// The same, as an engine that rebuilds its graph every frame into last frame's storage: the
// description declared into the last one (GraphBuilder's recycling constructor), and compiled
// with the last plan as storage.
void BM_DeclareAndCompileRecycled(benchmark::State& state) { declare_and_compile(state, true); }
BENCHMARK(BM_DeclareAndCompileRecycled)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMicrosecond)
    ->Complexity();

// Compile only, the graph declared once.
void BM_CompileOnly(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const fg::GraphDesc g = fg::bench::synthetic_chain(n);
  for (auto _ : state) {
    fg::Diagnostics diags;
    auto plan = fg::compile(g, {}, diags);
    benchmark::DoNotOptimize(plan.order.data());
  }
  state.counters["per_pass"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetComplexityN(n);
}
BENCHMARK(BM_CompileOnly)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond)->Complexity();

// The placement's worst case: N textures all alive until one pass reads them all.
void BM_GatherCompile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const fg::GraphDesc g = fg::bench::synthetic_gather(n);
  fg::CompiledGraph plan;
  for (auto _ : state) {
    fg::Diagnostics diags;
    plan = fg::compile(g, {}, diags);
    benchmark::DoNotOptimize(plan.order.data());
    if (diags.has_errors()) state.SkipWithError("gather graph failed to compile");
  }
  state.SetComplexityN(n);
  report_memory(state, plan);
}
BENCHMARK(BM_GatherCompile)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMicrosecond)->Complexity();

// Many long lifetimes: a quarter of the textures alive at once, each for a quarter of the frame.
void BM_LongLifetimesCompile(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const fg::GraphDesc g = fg::bench::synthetic_long_lifetimes(n);
  fg::CompiledGraph plan;
  for (auto _ : state) {
    fg::Diagnostics diags;
    plan = fg::compile(g, {}, diags);
    benchmark::DoNotOptimize(plan.order.data());
    if (diags.has_errors()) state.SkipWithError("long-lifetime graph failed to compile");
  }
  state.SetComplexityN(n);
  report_memory(state, plan);
}
BENCHMARK(BM_LongLifetimesCompile)->Arg(250)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond)->Complexity();

// The default pipeline at 1920x1080: load + compile, and its memory totals.
void BM_DefaultGraph(benchmark::State& state) {
  const fg::Registry reg = fg::passes::builtin_registry();
  const std::string path = std::string(FG_SOURCE_DIR) + "/graphs/default.yaml";
  fg::CompileOptions opts;
  opts.output_size = fg::Extent2D{1920, 1080};
  fg::CompiledGraph plan;
  for (auto _ : state) {
    fg::Diagnostics diags;
    auto g = fg::yaml::load_graph_file(path, reg, diags);
    if (!g) {
      state.SkipWithError("graphs/default.yaml failed to load");
      break;
    }
    plan = fg::compile(*g, opts, diags);
    benchmark::DoNotOptimize(plan.order.data());
  }
  report_memory(state, plan);
}
BENCHMARK(BM_DefaultGraph)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
