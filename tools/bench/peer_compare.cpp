// Declare + compile of this tree's compiler against skaarj1989/FrameGraph's declare + compile +
// execute, side by side in one process, for tools/bench/compare_peer.sh (which builds this file
// against the peer's sources; none of them is in this tree). Both declare the same synthetic chain
// (tools/bench/synthetic.hpp): pass i creates texture i and reads texture i-1 and one of the eight
// before it, and the last texture is the graph's output (the peer's last pass has a side effect,
// so its culling keeps the chain as ours does). The peer's execute runs empty callbacks and a
// texture whose create and destroy do nothing; it does no validation, aliasing or barriers.
//
//   peer_compare PASSES ROUNDS REPETITIONS [handles]
//     -> "passes N ours_us X (lo..hi) peer_us Y (lo..hi) ratio R (lo..hi)"
//
// With `handles`, ours declares the chain's accesses by handle (synthetic_chain_by_handle), as
// the peer declares its own: the same graph, without a name made and looked up per access.
//
// Each round times REPETITIONS of ours then REPETITIONS of the peer's, alternating, and keeps
// each side's median; the line gives the median over rounds and the lowest and highest round
// medians, and the same of the per-round ratio ours / peer.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fg/FrameGraph.hpp"
#include "framegraph/core/plan.hpp"
#include "tools/bench/synthetic.hpp"

namespace {

/// The peer's texture: a description and nothing to create (the engine's part of execute).
struct PeerTexture {
  struct Desc {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    fg::Format format = fg::Format::rgba8;
  };
  void create(const Desc&, void*) {}
  void destroy(const Desc&, void*) {}
};

/// The chain declared in the peer, compiled and executed; returns how many passes ran.
std::size_t peer_frame(int n) {
  FrameGraph graph;
  std::vector<FrameGraphResource> tex(static_cast<std::size_t>(n));
  std::size_t ran = 0;
  for (int i = 0; i < n; ++i) {
    const fg::bench::ChainStep step = fg::bench::chain_step(i);
    struct Data {};
    graph.addCallbackPass<Data>(
        'p' + std::to_string(i),
        [&](FrameGraph::Builder& b, Data&) {
          const auto w = static_cast<std::uint32_t>(1920 * step.scale);
          const auto h = static_cast<std::uint32_t>(1080 * step.scale);
          auto& out = tex[static_cast<std::size_t>(i)];
          out = b.create<PeerTexture>('t' + std::to_string(i), {w, h, step.format});
          if (i >= 1) b.read(tex[static_cast<std::size_t>(i - 1)]);
          if (step.second_back > 0) b.read(tex[static_cast<std::size_t>(i - step.second_back)]);
          out = b.write(out);
          if (i == n - 1) b.setSideEffect();
        },
        [&ran](const Data&, FrameGraphPassResources&, void*) { ++ran; });
  }
  graph.compile();
  graph.execute();
  return ran;
}

bool g_by_handle = false;

/// The chain declared in this tree's builder (by name, or by handle) and compiled; returns the
/// plan's pass count.
std::size_t our_frame(int n) {
  const fg::GraphDesc g = g_by_handle ? fg::bench::synthetic_chain_by_handle(n, {1920, 1080})
                                      : fg::bench::synthetic_chain(n, {1920, 1080});
  fg::Diagnostics diags;
  const fg::CompiledGraph plan = fg::compile(g, {}, diags);
  if (diags.has_errors()) {
    std::fprintf(stderr, "%s", diags.format().c_str());
    std::exit(1);
  }
  return plan.order.size();
}

/// The median microseconds of `reps` calls of `frame(n)`; `sink` keeps the results alive.
template <typename F>
double median_us(F frame, int n, int reps, std::size_t& sink) {
  std::vector<double> us;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    sink += frame(n);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
  return us[us.size() / 2];
}

/// The median, lowest and highest of `v`.
struct Spread {
  double median, lo, hi;
};
Spread spread(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

}  // namespace

int main(int argc, char** argv) {
  // Fixed malloc thresholds, as compile_compare.cpp sets them and for the same reason.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  if (argc != 4 && !(argc == 5 && std::string(argv[4]) == "handles")) {
    std::fprintf(stderr, "usage: peer_compare PASSES ROUNDS REPETITIONS [handles]\n");
    return 2;
  }
  g_by_handle = argc == 5;
  const int n = std::atoi(argv[1]);
  const int rounds = std::atoi(argv[2]);
  const int reps = std::atoi(argv[3]);
  if (n < 2 || rounds < 1 || reps < 1) return 2;
  std::size_t sink = our_frame(n) + peer_frame(n);  // warm-up: the allocator's pools, the caches
  if (our_frame(n) != peer_frame(n)) {
    std::fprintf(stderr, "the two run different pass counts\n");
    return 1;
  }
  std::vector<double> ours, peer, ratio;
  for (int r = 0; r < rounds; ++r) {
    ours.push_back(median_us(our_frame, n, reps, sink));
    peer.push_back(median_us(peer_frame, n, reps, sink));
    ratio.push_back(ours.back() / peer.back());
  }
  const Spread o = spread(ours), p = spread(peer), q = spread(ratio);
  std::printf("%spasses %d ours_us %.2f (%.2f..%.2f) peer_us %.2f (%.2f..%.2f) ratio %.3f (%.3f..%.3f)%s\n",
              g_by_handle ? "handles " : "", n, o.median,
              o.lo, o.hi, p.median, p.lo, p.hi, q.median, q.lo, q.hi, sink == 0 ? " (empty)" : "");
  return 0;
}
