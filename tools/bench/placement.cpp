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
// With `--exact [nodes=1000000]` it measures how far the bound is reachable: for each random DAG
// the greedy placement (compiled without the exact search) leaves above 1.01, the exact search
// (detail/pack_search.hpp) over its layouts (layout_of says which), first for one within 1.01 of
// the bound, then for any lower than the greedy's, each within `nodes` nodes. Without history or
// cached resources the general heap is the whole layout and the answers are exact.
//
// `--nodes=N`, last, compiles the random DAGs with CompileOptions::placement_search_nodes = N
// (0: the greedy alone).
//
//   fg_bench_placement [graphs=300] [-v (each graph above 1.01) | -t | --exact [nodes] [-v]] [--nodes=N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "framegraph/core/detail/pack_search.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"
#include "tests/unit/random_graph.hpp"

namespace {

// The options every random DAG compiles with: --nodes=N sets the exact search's nodes per placed
// resource (CompileOptions::placement_search_nodes).
fg::CompileOptions dag_options;

double ratio(const fg::MemoryPlan& m) {
  return static_cast<double>(m.aliased_bytes) / static_cast<double>(std::max<std::uint64_t>(m.peak_live_bytes, 1));
}

// The plan's layout as the exact search sees it: its slot heaps end to end, each a wall apart,
// with the history copies fixed at their starts, and the general heap above them; every other
// placed resource free to move, with its lifetime (outputs and exported resources alive the whole
// frame, as plan_memory has them). The slot heaps are at their copies' sizes (the layouts without
// slot growth: the plan's own may grow them); cached heaps hold nothing else and are left out
// (`cached` says their bytes). `base`: where the general heap starts; `height`: the plan's
// layout without the cached heaps.
struct Layout {
  std::vector<fg::detail::PackItem> items;
  std::vector<std::uint64_t> walls;
  std::uint64_t base = 0, cached = 0, height = 0;  // height: the plan's, as the search counts it
};
Layout layout_of(const fg::CompiledGraph& plan) {
  const auto& m = plan.memory;
  Layout out;
  int last_pos = 0;
  for (const auto& p : plan.lifetimes.phys) last_pos = std::max(last_pos, p.last_use);
  std::vector<std::uint64_t> start(m.heaps.size(), 0);
  const auto is_copy = [&](std::size_t i) {
    const auto& p = plan.lifetimes.phys[i];
    return p.role == fg::Role::history_prev ||
           (p.role == fg::Role::history_current && plan.lifetimes.prev_of[static_cast<std::size_t>(p.logical)] >= 0);
  };
  std::vector<std::uint64_t> copy_bytes(m.heaps.size(), 0);  // a slot heap at its copy's size: no growth
  for (std::size_t i = 0; i < m.placements.size(); ++i)
    if (m.placements[i].heap >= 0 && is_copy(i))
      copy_bytes[static_cast<std::size_t>(m.placements[i].heap)] = m.placements[i].size;
  for (std::size_t h = 0; h < m.heaps.size(); ++h) {
    const auto role = m.heaps[h].role;
    if (role == fg::HeapRole::cached) {
      out.cached += m.heaps[h].bytes;
    } else if (role != fg::HeapRole::general) {
      if (out.base > 0) out.walls.push_back(out.base);
      start[h] = out.base;
      out.base += copy_bytes[h];
    }
  }
  if (out.base > 0) out.walls.push_back(out.base);
  out.height = m.aliased_bytes - out.cached;
  for (std::size_t h = 0; h < m.heaps.size(); ++h)
    if (m.heaps[h].role == fg::HeapRole::general) start[h] = out.base;
  for (std::size_t i = 0; i < m.placements.size(); ++i) {
    const auto& pl = m.placements[i];
    if (pl.heap < 0 || m.heaps[static_cast<std::size_t>(pl.heap)].role == fg::HeapRole::cached) continue;
    const auto& p = plan.lifetimes.phys[i];
    const auto& res = plan.graph.resources[static_cast<std::size_t>(p.logical)];
    fg::detail::PackItem it{pl.size, pl.alignment, p.first_use, p.last_use};
    if (p.role == fg::Role::transient && (res.output || res.exported)) it.first = 0, it.last = last_pos;
    if (is_copy(i)) it.fixed = true, it.offset = start[static_cast<std::size_t>(pl.heap)] + pl.offset;
    out.items.push_back(it);
  }
  return out;
}

// --exact: what the exact search says of each random DAG above 1.01.
int exact(int graphs, std::uint64_t nodes, bool verbose) {
  for (const bool slots : {true, false}) {
    fg::test::RandomGraphOptions gopt;
    gopt.history = gopt.cached = slots;
    int above = 0, by_rule = 0, unreachable = 0, reachable = 0, undecided = 0, better = 0, optimal = 0;
    double total_seconds = 0;
    std::vector<double> after;
    for (int k = 0; k < graphs; ++k) {
      const auto seed = static_cast<std::uint32_t>(k + 1);
      fg::Diagnostics d;
      fg::CompileOptions greedy = dag_options;
      greedy.placement_search_nodes = 0;  // the greedy's layout, measured
      const auto plan = fg::compile(fg::test::random_graph(seed, fg::test::random_pass_count(seed), gopt), greedy, d);
      const auto& m = plan.memory;
      const double r = ratio(m);
      if (r <= 1.01) {
        after.push_back(r);
        continue;
      }
      ++above;
      const Layout lay = layout_of(plan);
      // The highest top that keeps the whole within 1.01 of the bound (the slot heaps' end at least).
      const std::uint64_t limit = m.peak_live_bytes * 101 / 100;
      const bool possible = limit >= lay.cached + lay.base;
      // Whatever the layout: each copy alone at the start of a slot heap, each cached resource alone.
      std::uint64_t own = lay.cached;
      for (const auto& it : lay.items)
        if (it.fixed) own += it.size;
      if (own > limit) ++by_rule;
      const std::uint64_t target = possible ? limit - lay.cached : 0;
      const auto t0 = std::chrono::steady_clock::now();
      auto within =
          possible ? fg::detail::pack_search(lay.items, lay.walls, target + 1, nodes) : fg::detail::PackResult{};
      if (!possible) within.complete = true;
      const char* verdict = "undecided";
      std::uint64_t lowest = lay.height;
      bool proved = false;
      if (within.found) {
        ++reachable, verdict = "reachable";
        lowest = std::max(within.height, lay.base);
        const auto lower = fg::detail::pack_search(lay.items, lay.walls, lowest, nodes);  // and the lowest there is
        if (lower.found) lowest = std::max(lower.height, lay.base);
        proved = lower.complete;
      } else if (within.complete) {
        ++unreachable, verdict = "unreachable";
      } else {
        ++undecided;
      }
      if (!within.found) {
        const auto lower = fg::detail::pack_search(lay.items, lay.walls, lay.height, nodes);
        if (lower.found) lowest = std::max(lower.height, lay.base);
        proved = lower.complete;
      }
      total_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (lowest < lay.height) ++better;
      if (proved) ++optimal;
      const double best_ratio =
          static_cast<double>(lay.cached + lowest) / static_cast<double>(std::max<std::uint64_t>(m.peak_live_bytes, 1));
      after.push_back(best_ratio);
      if (verbose)
        std::printf(
            "  seed %d: %zu resources, %zu slot heaps, plan %.4f, %s within 1.01 (%llu nodes), lowest found %.4f%s\n",
            k + 1, lay.items.size(), lay.walls.size(), r, verdict, static_cast<unsigned long long>(within.nodes),
            best_ratio, proved ? " (optimal)" : "");
    }
    std::sort(after.begin(), after.end());
    std::printf(
        "exact search%s, %llu nodes a search: %d of %d graphs above 1.01; within 1.01 unreachable %d (%d by the copies "
        "and cached resources alone), reachable %d, "
        "undecided %d; a lower layout found for %d, proved optimal %d; with the lowest found: median %.4f, worst "
        "%.4f, %d above 1.01 (%.1f s)\n",
        slots ? "" : " without history or cached", static_cast<unsigned long long>(nodes), above, graphs, unreachable,
        by_rule, reachable, undecided, better, optimal, after[after.size() / 2], after.back(),
        static_cast<int>(std::count_if(after.begin(), after.end(), [](double x) { return x > 1.01; })), total_seconds);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[argc - 1]).rfind("--nodes=", 0) == 0)
    dag_options.placement_search_nodes = std::strtoull(argv[--argc] + 8, nullptr, 10);
  const int graphs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 300;
  const bool verbose = argc > 2 && std::string(argv[2]) == "-v";
  const bool timed = argc > 2 && std::string(argv[2]) == "-t";
  if (argc > 2 && std::string(argv[2]) == "--exact") {
    const std::uint64_t nodes = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1000000;
    return exact(graphs, nodes, argc > 4 && std::string(argv[4]) == "-v");
  }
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
  std::uint64_t digest = 14695981039346656037ull;  // of every placement: compilers and builds compared
  for (const bool slots : {true, false}) {
    fg::test::RandomGraphOptions gopt;
    gopt.history = gopt.cached = slots;
    std::vector<double> r;
    for (int k = 0; k < graphs; ++k) {
      const auto seed = static_cast<std::uint32_t>(k + 1);
      fg::Diagnostics d;
      const auto plan =
          fg::compile(fg::test::random_graph(seed, fg::test::random_pass_count(seed), gopt), dag_options, d);
      r.push_back(ratio(plan.memory));
      for (const auto& pl : plan.memory.placements) {  // FNV-1a over every heap and offset
        for (const std::uint64_t v : {static_cast<std::uint64_t>(pl.heap), pl.offset})
          digest = (digest ^ v) * 1099511628211ull;
      }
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
  std::printf("placement digest of the random DAGs: %016llx\n", static_cast<unsigned long long>(digest));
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
        const auto plan = fg::compile(dag, dag_options, d);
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
