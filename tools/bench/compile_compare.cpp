// One measurement of declare + compile on a synthetic graph, for tools/bench/compare_compile.sh,
// which builds this file against this tree's compiler and against a baseline revision's and runs
// the two alternately. Only the public GraphBuilder and fg::compile are used, so the same source
// builds against both.
//
//   compile_compare time SHAPE PASSES REPETITIONS   -> "median_us X"
//   compile_compare memory SHAPE PASSES             -> "peak_heap_bytes X allocations Y max_rss_kb Z"
//
// SHAPE is chain (the README's shape), gather or long (tools/bench/synthetic.hpp).
//
// glibc's malloc returns the top of the heap to the system when a free leaves more than its trim
// threshold there, and raises that threshold to twice the largest mmap'd block a program has
// freed. So whether each repetition faults its memory in afresh depends on the largest block
// each build happened to allocate, not on the compiler: at 1000 passes this tree paid a page
// fault per 4 KiB touched on every repetition (declare + compile 1.1 ms, against 0.6 ms
// without) while the baseline paid none. Both builds therefore run with the thresholds fixed
// (mallopt below), as an engine that rebuilds its graph every frame would set them or use an
// allocator of its own; FG_COMPARE_DEFAULT_MALLOC=1 keeps glibc's defaults.
#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "framegraph/core/plan.hpp"
#include "tools/bench/synthetic.hpp"

namespace {

// Heap accounting for `memory`: every allocation through operator new, with its size in a header.
std::size_t g_live = 0;
std::size_t g_peak = 0;
std::size_t g_allocations = 0;
constexpr std::size_t kHeader = alignof(std::max_align_t);

fg::GraphDesc declare(const std::string& shape, int n) {
  if (shape == "chain") return fg::bench::synthetic_chain(n);
  if (shape == "gather") return fg::bench::synthetic_gather(n);
  if (shape == "long") return fg::bench::synthetic_long_lifetimes(n);
  std::fprintf(stderr, "unknown shape '%s' (chain, gather or long)\n", shape.c_str());
  std::exit(2);
}

// Declare and compile once; both destroyed before it returns, as when an engine rebuilds its graph.
std::size_t declare_and_compile(const std::string& shape, int n) {
  fg::GraphDesc g = declare(shape, n);
  fg::Diagnostics diags;
  const fg::CompiledGraph plan = fg::compile(g, {}, diags);
  if (diags.has_errors()) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    std::exit(1);
  }
  return plan.order.size();
}

}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n + kHeader);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = n;
  g_live += n;
  g_peak = std::max(g_peak, g_live);
  ++g_allocations;
  return static_cast<char*>(p) + kHeader;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  char* block = static_cast<char*>(p) - kHeader;
  g_live -= *reinterpret_cast<std::size_t*>(block);
  std::free(block);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

int main(int argc, char** argv) {
  if (!std::getenv("FG_COMPARE_DEFAULT_MALLOC")) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: blocks up to 32 MiB come from the heap
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
  }
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() >= 3 && args[0] == "time") {
    const int n = std::atoi(args[2].c_str());
    const int reps = args.size() > 3 ? std::atoi(args[3].c_str()) : 72;
    if (n < 1 || reps < 1) return 2;
    std::size_t sink = declare_and_compile(args[1], n);  // warm-up: the allocator's pools, the caches
    std::vector<double> us;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      sink += declare_and_compile(args[1], n);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
    std::printf("median_us %.2f %s\n", us[us.size() / 2], sink == 0 ? "(empty plan)" : "");
    return 0;
  }
  if (args.size() == 3 && args[0] == "memory") {
    const int n = std::atoi(args[2].c_str());
    if (n < 1) return 2;
    const std::size_t before = g_live;
    g_peak = g_live;
    g_allocations = 0;
    declare_and_compile(args[1], n);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("peak_heap_bytes %zu allocations %zu max_rss_kb %ld\n", g_peak - before, g_allocations, ru.ru_maxrss);
    return 0;
  }
  std::fprintf(stderr, "usage: compile_compare time SHAPE PASSES [REPETITIONS] | memory SHAPE PASSES\n");
  return 2;
}
