#pragma once
// The synthetic graphs the benchmarks compile: pass i creates texture i, reads texture i-1 and
// one of the eight textures before it (chosen by a fixed hash, so every run builds the same graph).

#include <cstdint>
#include <string>

#include "framegraph/core/builder.hpp"

namespace fg::bench {

inline GraphDesc synthetic_chain(int passes, Extent2D size = {1920, 1080}) {
  GraphBuilder b(size);
  const Format formats[] = {Format::rgba16f, Format::rgba8, Format::r32f, Format::rg16f};
  const float scales[] = {1.0f, 0.5f, 1.0f, 0.25f};
  for (int i = 0; i < passes; ++i) {
    const std::string tex = "t" + std::to_string(i);
    b.texture(tex, formats[i % 4]).scale(scales[(i / 4) % 4]);
    auto p = b.pass("p" + std::to_string(i));
    if (i >= 1) p.read("t" + std::to_string(i - 1));
    if (i >= 2) {
      const auto h = static_cast<std::uint32_t>(i) * 2654435761u;
      const int back = 2 + static_cast<int>((h >> 16) % 8);  // 2..9 back: one of the eight before i-1
      if (i - back >= 0) p.read("t" + std::to_string(i - back));
    }
    p.write(tex);
  }
  b.output("t" + std::to_string(passes - 1));
  return std::move(b).build();
}

}  // namespace fg::bench
