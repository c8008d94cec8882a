#pragma once
// The synthetic graphs the benchmarks compile: pass i creates texture i, reads texture i-1 and
// one of the eight textures before it (chosen by a fixed hash, so every run builds the same graph).

#include <algorithm>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "framegraph/core/builder.hpp"

namespace fg::bench {

/// Whether GraphBuilder can declare into a recycled description. The compare driver builds these
/// graphs against older compilers too, which cannot.
template <typename B = GraphBuilder>
inline constexpr bool kBuilderRecycles = std::is_constructible_v<B, GraphDesc&&, Extent2D>;

/// A builder for `size`, declaring into `recycled`'s storage where given and possible.
template <typename B = GraphBuilder>
B builder_for(Extent2D size, GraphDesc* recycled) {
  if constexpr (kBuilderRecycles<B>) {
    if (recycled) return B(std::move(*recycled), size);
  }
  return B(size);
}

/// The chain's pass i: its texture's format and scale, and how far back its second read is (2..9,
/// one of the eight before i-1; 0 for none). Both ways of declaring the chain take it from here.
struct ChainStep {
  Format format;
  float scale;
  int second_back;
};
inline ChainStep chain_step(int i) {
  const Format formats[] = {Format::rgba16f, Format::rgba8, Format::r32f, Format::rg16f};
  const float scales[] = {1.0f, 0.5f, 1.0f, 0.25f};
  int back = 0;
  if (i >= 2) {
    const auto h = static_cast<std::uint32_t>(i) * 2654435761u;
    back = 2 + static_cast<int>((h >> 16) % 8);
    if (i - back < 0) back = 0;
  }
  return {formats[i % 4], scales[(i / 4) % 4], back};
}

/// `recycled`: last frame's description, whose storage the new one takes over (GraphBuilder).
inline GraphDesc synthetic_chain(int passes, Extent2D size = {1920, 1080}, GraphDesc* recycled = nullptr) {
  GraphBuilder b = builder_for(size, recycled);
  for (int i = 0; i < passes; ++i) {
    const ChainStep step = chain_step(i);
    const std::string tex = 't' + std::to_string(i);
    b.texture(tex, step.format).scale(step.scale);
    auto p = b.pass('p' + std::to_string(i));
    if (i >= 1) p.read('t' + std::to_string(i - 1));
    if (step.second_back > 0) p.read('t' + std::to_string(i - step.second_back));
    p.write(tex);
  }
  b.output('t' + std::to_string(passes - 1));
  return std::move(b).build();
}

/// Whether GraphBuilder declares accesses by handle (ResourceBuilder::handle).
template <typename B = GraphBuilder>
inline constexpr bool kBuilderHandles = requires(B b) {
  b.texture(std::string(), Format::rgba8).handle();
};

/// synthetic_chain's graph, its accesses declared by handle where the builder offers handles (as
/// an engine declaring from C++ would), and by name otherwise: the same description either way
/// but for PassAccess::declared_index.
template <typename B = GraphBuilder>
GraphDesc synthetic_chain_by_handle(int passes, Extent2D size = {1920, 1080}, GraphDesc* recycled = nullptr) {
  if constexpr (!kBuilderHandles<B>) {
    return synthetic_chain(passes, size, recycled);
  } else {
    B b = builder_for<B>(size, recycled);
    for (int i = 0; i < passes; ++i) {
      const ChainStep step = chain_step(i);
      auto tex = b.texture('t' + std::to_string(i), step.format).scale(step.scale).handle();
      auto earlier = [tex](int back) {
        auto h = tex;
        h.index -= back;  // texture i is the i-th resource declared
        return h;
      };
      auto p = b.pass('p' + std::to_string(i));
      if (i >= 1) p.read(earlier(1));
      if (step.second_back > 0) p.read(earlier(step.second_back));
      p.write(tex);
    }
    b.output('t' + std::to_string(passes - 1));
    return std::move(b).build();
  }
}

}  // namespace fg::bench

namespace fg::bench {

/// `sources` passes each create a texture, and one last pass reads them all: every lifetime spans
/// the frame, so nothing can alias (the placement's worst case).
inline GraphDesc synthetic_gather(int sources, Extent2D size = {1920, 1080}, GraphDesc* recycled = nullptr) {
  GraphBuilder b = builder_for(size, recycled);
  const Format formats[] = {Format::rgba16f, Format::rgba8, Format::r32f, Format::rg16f};
  {
    for (int i = 0; i < sources; ++i) {
      const std::string tex = 's' + std::to_string(i);
      b.texture(tex, formats[i % 4]).scale(i % 3 == 0 ? 0.5f : 1.0f);
      b.pass("make" + std::to_string(i)).write(tex);
    }
    b.texture("out", Format::rgba16f);
    auto g = b.pass("gather");
    for (int i = 0; i < sources; ++i) g.read('s' + std::to_string(i));
    g.write("out");
    b.output("out");
  }
  return std::move(b).build();
}

/// Many long lifetimes: pass i creates texture i, which pass i + span reads (span = passes / 4),
/// so about a quarter of all textures are alive at once and each lives a quarter of the frame.
inline GraphDesc synthetic_long_lifetimes(int passes, Extent2D size = {1920, 1080}, GraphDesc* recycled = nullptr) {
  GraphBuilder b = builder_for(size, recycled);
  const int span = std::max(1, passes / 4);
  const Format formats[] = {Format::rgba16f, Format::rgba8, Format::r32f, Format::rg16f};
  for (int i = 0; i < passes; ++i) {
    const std::string tex = 't' + std::to_string(i);
    b.texture(tex, formats[i % 4]).scale(i % 2 ? 0.5f : 1.0f);
    auto p = b.pass('p' + std::to_string(i));
    if (i >= span) p.read('t' + std::to_string(i - span));
    if (i >= 1) p.read('t' + std::to_string(i - 1));
    p.write(tex);
  }
  b.texture("out", Format::rgba16f);
  auto last = b.pass("last");
  for (int i = std::max(0, passes - span); i < passes; ++i) last.read('t' + std::to_string(i));
  last.write("out");
  b.output("out");
  return std::move(b).build();
}

}  // namespace fg::bench
