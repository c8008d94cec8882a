#pragma once
// Seeded random render graphs for the property tests (memory and barriers). Every graph is valid
// by construction: passes read only resources already written (or imported), so the declaration
// order is a topological order, and each pass uses each resource through one layout.

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "framegraph/core/builder.hpp"

namespace fg::test {

/// What the generator may put in a graph.
struct RandomGraphOptions {
  bool history = true;   ///< history resources, some read as @prev
  bool external = true;  ///< imported and exported resources
  /// Cached resources, each written by a pass of its own (sometimes fed by a pass only it reads)
  /// and read by later passes: conditional passes, and plans that skip them.
  bool cached = true;
  /// History reads go up to this many frames back (`@prevK`, K drawn from 1..history_depth); at 1,
  /// every one is `@prev` and the graph is the one drawn before deeper history existed.
  int history_depth = 1;
};

/// A valid graph of `passes` passes drawn from `seed`: mixed formats, extents and buffers, dead
/// chains, read-modify-write chains, re-writes, side effects and a few outputs. Declared into
/// `recycled`'s storage when given (GraphBuilder's recycling constructor); the same graph either way.
inline GraphDesc random_graph(std::uint32_t seed, int passes, RandomGraphOptions opt = {},
                              GraphDesc* recycled = nullptr) {
  std::mt19937 rng(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto chance = [&](int percent) { return pick(0, 99) < percent; };

  enum class Kind { color, depth, buffer };
  struct Res {
    std::string name;
    Kind kind;
    bool history = false;
    bool imported = false;
    bool cached = false;
  };
  static const Format kColor[] = {Format::r8,    Format::rgba8,   Format::rgba16f,    Format::r32f,
                                  Format::rg16f, Format::rgba32f, Format::r11g11b10f, Format::rg32ui};
  static const Format kDepth[] = {Format::d16, Format::d32f, Format::d24s8};
  static const float kScales[] = {0.125f, 0.25f, 0.5f, 1.0f};

  const Extent2D sizes[] = {{640, 360}, {1280, 720}, {1920, 1080}, {333, 217}};
  const Extent2D size = sizes[pick(0, 3)];
  GraphBuilder b = recycled ? GraphBuilder(std::move(*recycled), size) : GraphBuilder(size);
  std::vector<Res> res;
  std::vector<int> readable;  // resources with contents this frame (written, or imported)
  std::vector<int> textures;

  auto new_texture = [&](bool depth) {
    Res r{'t' + std::to_string(res.size()), depth ? Kind::depth : Kind::color};
    auto rb = b.texture(r.name, depth ? kDepth[pick(0, 2)] : kColor[pick(0, 7)]);
    const int e = pick(0, 9);
    bool base = true;
    // Each draw is a statement of its own: the order in which a call's arguments are evaluated is
    // unspecified (g++ goes right to left, clang++ left to right), and two draws in one call gave
    // each compiler a different graph for the same seed. The order here is the one g++ gave.
    if (e < 2) {
      const auto height = static_cast<std::uint32_t>(pick(16, 1500));
      const auto width = static_cast<std::uint32_t>(pick(16, 1500));
      rb.extent(width, height);
    } else if (e < 4 && !textures.empty()) {
      // One level deep, at most halving: never collapses to zero texels.
      const float scale = kScales[pick(2, 3)];
      const int of = textures[static_cast<std::size_t>(pick(0, static_cast<int>(textures.size()) - 1))];
      rb.scale_of(res[static_cast<std::size_t>(of)].name, scale);
      base = false;
    } else {
      rb.scale(kScales[pick(0, 3)]);
    }
    if (chance(10)) rb.mips(0);
    if (chance(5)) rb.layers(static_cast<std::uint32_t>(pick(2, 4)));
    if (base) textures.push_back(static_cast<int>(res.size()));
    res.push_back(r);
    return rb;
  };
  auto new_buffer = [&]() {
    Res r{'b' + std::to_string(res.size()), Kind::buffer};
    auto rb = b.buffer(r.name, static_cast<std::uint64_t>(pick(1, 1 << 22)));
    res.push_back(r);
    return rb;
  };

  if (opt.external) {
    const ExternalState states[] = {
        {},
        {Layout::shader_read_only, kStageFragmentShader, kAccessShaderSampledRead},
        {Layout::general, kStageComputeShader, kAccessShaderStorageWrite},
        {Layout::transfer_dst, kStageTransfer, kAccessTransferWrite},
        {Layout::color_attachment, kStageColorAttachmentOutput, kAccessColorAttachmentWrite},
    };
    for (int k = pick(0, 3); k > 0; --k) {
      const bool buffer = chance(30);
      ExternalState entry = states[pick(0, 4)];
      ExternalState exit = chance(50) ? ExternalState{} : states[pick(1, 4)];
      if (buffer) {
        entry.layout = Layout::undefined;
        exit.layout = Layout::undefined;
        new_buffer().imported(entry, exit, chance(70));
      } else {
        new_texture(false).imported(entry, exit, chance(70));
      }
      res.back().imported = true;
      readable.push_back(static_cast<int>(res.size()) - 1);
    }
  }

  auto read_access = [&](Kind k) {
    switch (k) {
      case Kind::color: {
        const Access a[] = {Access::sampled, Access::storage_read, Access::transfer_src};
        return a[pick(0, 2)];
      }
      case Kind::depth: {
        const Access a[] = {Access::sampled, Access::depth_read, Access::transfer_src};
        return a[pick(0, 2)];
      }
      case Kind::buffer: {
        const Access a[] = {Access::storage_read, Access::transfer_src};
        return a[pick(0, 1)];
      }
    }
    return Access::sampled;
  };
  auto write_access = [&](Kind k) {
    switch (k) {
      case Kind::color: {
        const Access a[] = {Access::storage_write, Access::color, Access::transfer_dst};
        return a[pick(0, 2)];
      }
      case Kind::depth: {
        const Access a[] = {Access::depth_write, Access::transfer_dst};
        return a[pick(0, 1)];
      }
      case Kind::buffer: {
        const Access a[] = {Access::storage_write, Access::transfer_dst};
        return a[pick(0, 1)];
      }
    }
    return Access::storage_write;
  };

  // Reads for a conditional pass: no history resource (its copy's state next frame depends on
  // every frame's uses), no read-modify-write.
  auto conditional_reads = [&](PassBuilder& pb) {
    std::vector<int> seen;
    for (int k = pick(0, 2); k > 0 && !readable.empty(); --k) {
      const int r = readable[static_cast<std::size_t>(pick(0, static_cast<int>(readable.size()) - 1))];
      const Res& rr = res[static_cast<std::size_t>(r)];
      if (rr.history || std::find(seen.begin(), seen.end(), r) != seen.end()) continue;
      pb.read(rr.name, read_access(rr.kind));
      seen.push_back(r);
    }
  };
  // A cached resource's writer, sometimes fed by a pass whose output only it reads.
  auto cached_chain = [&](int i) {
    std::string fed;
    if (chance(40)) {
      auto fp = b.pass('p' + std::to_string(i) + "feed");
      fp.queue(chance(50) ? Queue::graphics : Queue::compute);
      conditional_reads(fp);
      new_texture(false);
      fed = res.back().name;
      fp.write(fed, write_access(Kind::color));
    }
    auto wp = b.pass('p' + std::to_string(i));
    wp.queue(chance(50) ? Queue::graphics : Queue::compute);
    conditional_reads(wp);
    if (!fed.empty()) wp.read(fed, Access::sampled);
    const CacheUpdate update = chance(60)   ? CacheUpdate::on_change
                               : chance(50) ? CacheUpdate::once
                                            : CacheUpdate::every;
    const auto every = update == CacheUpdate::every ? static_cast<std::uint32_t>(pick(1, 8)) : 0u;
    if (chance(75))
      new_texture(false).cached(update, every);
    else
      new_buffer().cached(update, every);
    res.back().cached = true;
    wp.write(res.back().name, write_access(res.back().kind));
    readable.push_back(static_cast<int>(res.size()) - 1);
  };

  for (int i = 0; i < passes; ++i) {
    if (opt.cached && chance(4)) {
      cached_chain(i);
      continue;
    }
    auto pb = b.pass('p' + std::to_string(i));
    const int q = pick(0, 19);
    pb.queue(q < 9 ? Queue::graphics : q < 18 ? Queue::compute : Queue::transfer);
    std::vector<int> reads, writes;
    // Reads lean towards recent resources (long chains) with a tail of old ones (long lifetimes).
    for (int k = pick(0, 3); k > 0 && !readable.empty(); --k) {
      const int n = static_cast<int>(readable.size());
      const int idx = chance(70) ? std::max(0, n - 1 - pick(0, 6)) : pick(0, n - 1);
      const int r = readable[static_cast<std::size_t>(idx)];
      if (std::find(reads.begin(), reads.end(), r) != reads.end()) continue;
      const Res& rr = res[static_cast<std::size_t>(r)];
      Access a = read_access(rr.kind);
      // Read-modify-write: storage (or depth) read plus write of the same resource.
      if (rr.cached) {  // read every frame, written by its own pass only
        pb.read(rr.name, a);
        reads.push_back(r);
        continue;
      }
      if (chance(12) && rr.kind != Kind::depth) {
        pb.read(rr.name, Access::storage_read).write(rr.name, Access::storage_write);
        writes.push_back(r);
      } else if (chance(10) && rr.kind == Kind::depth) {
        pb.read(rr.name, Access::depth_read).write(rr.name, Access::depth_write);
        writes.push_back(r);
      } else {
        pb.read(rr.name, a);
      }
      reads.push_back(r);
    }
    if (opt.history && chance(12)) {
      std::vector<int> hist;
      for (int r : readable)
        if (res[static_cast<std::size_t>(r)].history) hist.push_back(r);
      if (!hist.empty()) {
        const Res& rr =
            res[static_cast<std::size_t>(hist[static_cast<std::size_t>(pick(0, static_cast<int>(hist.size()) - 1))])];
        const Access a =
            rr.kind == Kind::buffer ? Access::storage_read : (chance(50) ? Access::sampled : read_access(rr.kind));
        const int frames = opt.history_depth > 1 ? pick(1, opt.history_depth) : 1;
        pb.read_prev(rr.name, static_cast<std::uint32_t>(frames), a);
      }
    }
    // A new version of something already written, not touched otherwise by this pass.
    if (chance(10) && !readable.empty()) {
      const int r = readable[static_cast<std::size_t>(pick(0, static_cast<int>(readable.size()) - 1))];
      if (!res[static_cast<std::size_t>(r)].cached && std::find(reads.begin(), reads.end(), r) == reads.end() &&
          std::find(writes.begin(), writes.end(), r) == writes.end()) {
        pb.write(res[static_cast<std::size_t>(r)].name, write_access(res[static_cast<std::size_t>(r)].kind));
        writes.push_back(r);
      }
    }
    const int fresh = writes.empty() ? (chance(80) ? 1 : 2) : pick(0, 1);
    for (int k = 0; k < fresh; ++k) {
      const int kind = pick(0, 9);
      if (kind < 6) {
        auto rb = new_texture(false);
        if (opt.history && chance(10)) {
          rb.history(chance(50) ? FirstFrame::clear : FirstFrame::invalid);
          res.back().history = true;
        } else if (opt.external && chance(3)) {
          rb.exported(chance(50)
                          ? ExternalState{}
                          : ExternalState{Layout::shader_read_only, kStageFragmentShader, kAccessShaderSampledRead});
        }
      } else if (kind < 8) {
        auto rb = new_texture(true);
        if (opt.history && chance(5)) {
          rb.history();
          res.back().history = true;
        }
      } else {
        auto rb = new_buffer();
        if (opt.history && chance(8)) {
          rb.history();
          res.back().history = true;
        }
      }
      const int r = static_cast<int>(res.size()) - 1;
      pb.write(res.back().name, write_access(res.back().kind));
      writes.push_back(r);
      readable.push_back(r);
    }
    if (chance(3)) pb.side_effect();
  }
  // A few outputs, mostly late resources; never imported-only ones that nothing wrote.
  const int n_out = pick(1, 4);
  for (int k = 0; k < n_out; ++k) {
    const int n = static_cast<int>(readable.size());
    const int idx = chance(60) ? std::max(0, n - 1 - pick(0, 3)) : pick(0, n - 1);
    const Res& rr = res[static_cast<std::size_t>(readable[static_cast<std::size_t>(idx)])];
    b.output(rr.name);
  }
  return std::move(b).build();
}

/// Graph sizes for a property run: `count` seeds, pass counts spread over [10, 500] with more
/// small graphs than large ones so the suite stays fast.
/// Moves about `percent` in 100 of the compute passes of `g` (no colour or depth attachment, no
/// presentation) to the compute queue, drawn from `seed` apart from the graph's own draws.
inline void assign_compute_queue(GraphDesc& g, std::uint32_t seed, int percent) {
  std::mt19937 rng(seed ^ 0x9e3779b9u);
  for (auto& p : g.passes) {
    bool compute = p.queue == Queue::compute;
    for (const auto* list : {&p.reads, &p.writes})
      for (const auto& a : *list)
        compute = compute && a.access != Access::color && a.access != Access::depth_read &&
                  a.access != Access::depth_write && a.access != Access::present;
    p.async_compute = compute && std::uniform_int_distribution<int>(0, 99)(rng) < percent;
  }
}

inline int random_pass_count(std::uint32_t seed) {
  std::mt19937 rng(seed * 2654435761u + 1);
  const double t = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  return 10 + static_cast<int>(490.0 * t * t * t);
}

/// A digest of everything the generator draws into a graph (FNV-1a over the fields, floats by
/// their bits): equal digests, the same graph. The property tests hold ratios and counts measured
/// on these graphs, so a seed must give the same graph whatever compiler built the generator.
inline std::uint64_t graph_digest(const GraphDesc& g) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&h](std::uint64_t v) {
    for (int k = 0; k < 8; ++k, v >>= 8) h = (h ^ (v & 0xffu)) * 1099511628211ull;
  };
  const auto mix_text = [&](std::string_view s) {
    mix(s.size());
    for (const char c : s) mix(static_cast<unsigned char>(c));
  };
  const auto mix_float = [&](float f) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    mix(bits);
  };
  const auto mix_state = [&](const ExternalState& e) {
    mix(static_cast<std::uint64_t>(e.layout));
    mix(static_cast<std::uint64_t>(e.stages));
    mix(static_cast<std::uint64_t>(e.access));
  };
  mix(g.output_size.width);
  mix(g.output_size.height);
  for (const auto& r : g.resources) {
    mix_text(r.name.view());
    mix(static_cast<std::uint64_t>(r.kind));
    mix(static_cast<std::uint64_t>(r.format));
    mix(r.layers);
    mix(r.buffer_bytes);
    mix(static_cast<std::uint64_t>(r.history) | static_cast<std::uint64_t>(r.imported) << 1 |
        static_cast<std::uint64_t>(r.exported) << 2 | static_cast<std::uint64_t>(r.keep_contents) << 3 |
        static_cast<std::uint64_t>(r.cached) << 4 | static_cast<std::uint64_t>(r.extent.relative) << 5);
    mix(static_cast<std::uint64_t>(r.first_frame));
    mix(static_cast<std::uint64_t>(r.update));
    mix(r.every);
    mix_state(r.entry);
    mix_state(r.exit);
    mix(r.extent.absolute.width);
    mix(r.extent.absolute.height);
    mix_float(r.extent.scale_x);
    mix_float(r.extent.scale_y);
    mix_text(r.extent.relative_to.view());
    mix(r.mips);
  }
  for (const auto& p : g.passes) {
    mix_text(p.name.view());
    mix(static_cast<std::uint64_t>(p.queue));
    mix(static_cast<std::uint64_t>(p.side_effect));
    for (const auto* list : {&p.reads, &p.writes}) {
      mix(list->size());
      for (const auto& a : *list) {
        mix_text(a.resource.view());
        mix(static_cast<std::uint64_t>(a.access));
        mix(a.prev);
      }
    }
  }
  for (const auto& o : g.outputs) mix_text(o);
  return h;
}

}  // namespace fg::test
