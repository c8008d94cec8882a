// One measurement of declare + compile on a synthetic graph, for tools/bench/compare_compile.sh,
// which builds this file against this tree's compiler and against a baseline revision's and runs
// the two alternately. Only the public GraphBuilder and fg::compile are used, so the same source
// builds against both.
//
//   compile_compare time SHAPE PASSES REPETITIONS   -> "median_us X"
//   compile_compare memory SHAPE PASSES             -> "peak_heap_bytes X allocations Y max_rss_kb Z"
//
// With `time-recycled` and `memory-recycled`, each repetition is a frame of an engine that
// rebuilds its graph every frame into the last frame's storage: the description declared into
// the last one (GraphBuilder's recycling constructor) and compiled with the last plan as
// storage. Only a compiler that offers both runs them; another exits with status 3. The memory
// figures are then those of one frame after a warm-up frame: the heap's peak while it runs,
// counting the storage it took over, and the allocations it makes.
//
// SHAPE is chain (the README's shape), gather or long (tools/bench/synthetic.hpp); handles is
// the chain with its accesses declared by handle, by a compiler that offers handles (a baseline
// without them declares the same graph by name).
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

fg::GraphDesc declare(const std::string& shape, int n, fg::GraphDesc* recycled = nullptr) {
  const fg::Extent2D size{1920, 1080};
  if (shape == "chain") return fg::bench::synthetic_chain(n, size, recycled);
  if (shape == "handles") return fg::bench::synthetic_chain_by_handle(n, size, recycled);
  if (shape == "gather") return fg::bench::synthetic_gather(n, size, recycled);
  if (shape == "long") return fg::bench::synthetic_long_lifetimes(n, size, recycled);
  std::fprintf(stderr, "unknown shape '%s' (chain, handles, gather or long)\n", shape.c_str());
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

// Whether fg::compile takes a plan to reuse as storage.
template <typename Plan = fg::CompiledGraph>
constexpr bool kCompileRecycles = requires(const fg::GraphDesc& g, fg::Diagnostics& d, Plan p) {
  fg::compile(g, fg::CompileOptions{}, d, std::move(p));
};

// Last frame's description and plan, the storage of the next frame's.
struct Frame {
  fg::GraphDesc desc;
  fg::CompiledGraph plan;
};

// One frame: declare into last frame's description, compile into last frame's plan.
template <typename Plan = fg::CompiledGraph>
std::size_t recycled_frame(Frame& f, const std::string& shape, int n) {
  if constexpr (kCompileRecycles<Plan> && fg::bench::kBuilderRecycles<>) {
    f.desc = declare(shape, n, &f.desc);
    fg::Diagnostics diags;
    f.plan = fg::compile(f.desc, {}, diags, Plan(std::move(f.plan)));
    if (diags.has_errors()) {
      std::fprintf(stderr, "%s", diags.format().c_str());
      std::exit(1);
    }
    return f.plan.order.size();
  } else {
    std::fprintf(stderr, "this compiler does not recycle a description or a plan\n");
    std::exit(3);
  }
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
  if (args.size() >= 3 && (args[0] == "time" || args[0] == "time-recycled")) {
    const int n = std::atoi(args[2].c_str());
    const int reps = args.size() > 3 ? std::atoi(args[3].c_str()) : 72;
    if (n < 1 || reps < 1) return 2;
    Frame frame;
    const bool recycled = args[0] == "time-recycled";
    const auto once = [&] { return recycled ? recycled_frame(frame, args[1], n) : declare_and_compile(args[1], n); };
    std::size_t sink = once();  // warm-up: the allocator's pools, the caches (and the storage)
    std::vector<double> us;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      sink += once();
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
    std::printf("median_us %.2f %s\n", us[us.size() / 2], sink == 0 ? "(empty plan)" : "");
    return 0;
  }
  if (args.size() == 3 && (args[0] == "memory" || args[0] == "memory-recycled")) {
    const int n = std::atoi(args[2].c_str());
    if (n < 1) return 2;
    const std::size_t start = g_live;
    Frame frame;
    const bool recycled = args[0] == "memory-recycled";
    if (recycled) recycled_frame(frame, args[1], n);       // the warm-up frame leaves its storage
    const std::size_t before = recycled ? start : g_live;  // recycled: the storage it takes over counts
    g_peak = g_live;
    g_allocations = 0;
    if (recycled)
      recycled_frame(frame, args[1], n);
    else
      declare_and_compile(args[1], n);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("peak_heap_bytes %zu allocations %zu max_rss_kb %ld\n", g_peak - before, g_allocations, ru.ru_maxrss);
    return 0;
  }
  std::fprintf(stderr,
               "usage: compile_compare time[-recycled] SHAPE PASSES [REPETITIONS] | memory[-recycled] SHAPE PASSES\n");
  return 2;
}
