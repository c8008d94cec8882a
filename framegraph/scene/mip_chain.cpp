#include "framegraph/scene/mip_chain.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace fg::scene {
namespace {

// An image of linear values, four channels a texel, rows top to bottom.
struct Plane {
  std::uint32_t width = 0, height = 0;
  std::vector<float> texels;
};

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linear_to_srgb(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

const std::array<float, 256>& srgb_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table;
}

Plane decode(std::uint32_t width, std::uint32_t height, std::span<const std::uint8_t> rgba8, TextureEncoding enc) {
  Plane p{width, height, std::vector<float>(rgba8.size())};
  const auto& table = srgb_table();
  for (std::size_t i = 0; i < rgba8.size(); ++i) {
    const bool colour = enc == TextureEncoding::srgb && i % 4 != 3;
    p.texels[i] = colour ? table[rgba8[i]] : static_cast<float>(rgba8[i]) / 255.0f;
  }
  return p;
}

MipLevel encode(const Plane& p, TextureEncoding enc) {
  MipLevel level{p.width, p.height, std::vector<std::uint8_t>(p.texels.size())};
  for (std::size_t i = 0; i < p.texels.size(); ++i) {
    const bool colour = enc == TextureEncoding::srgb && i % 4 != 3;
    const float v = std::clamp(colour ? linear_to_srgb(p.texels[i]) : p.texels[i], 0.0f, 1.0f);
    level.rgba8[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return level;
}

// The texels of a row of `from` that texel i of a row of `to` covers, with the part of each it
// covers over the footprint's length: the box filter of one axis.
struct Tap {
  std::uint32_t index;
  float weight;
};
std::vector<std::vector<Tap>> footprints(std::uint32_t from, std::uint32_t to) {
  std::vector<std::vector<Tap>> out(to);
  const double scale = static_cast<double>(from) / to;
  for (std::uint32_t i = 0; i < to; ++i) {
    const double lo = i * scale, hi = (i + 1) * scale;
    for (auto k = static_cast<std::uint32_t>(lo); k < from && k < hi; ++k) {
      const double part = std::min<double>(k + 1, hi) - std::max<double>(k, lo);
      if (part > 0) out[i].push_back({k, static_cast<float>(part / scale)});
    }
  }
  return out;
}

// One level down: along x, then along y.
Plane halve(const Plane& src) {
  const std::uint32_t w = std::max(src.width / 2, 1u), h = std::max(src.height / 2, 1u);
  const auto fx = footprints(src.width, w), fy = footprints(src.height, h);
  std::vector<float> rows(std::size_t{w} * src.height * 4, 0.0f);
  for (std::uint32_t y = 0; y < src.height; ++y)
    for (std::uint32_t x = 0; x < w; ++x)
      for (const Tap& t : fx[x])
        for (std::size_t c = 0; c < 4; ++c)
          rows[(std::size_t{y} * w + x) * 4 + c] +=
              t.weight * src.texels[(std::size_t{y} * src.width + t.index) * 4 + c];
  Plane out{w, h, std::vector<float>(std::size_t{w} * h * 4, 0.0f)};
  for (std::uint32_t y = 0; y < h; ++y)
    for (const Tap& t : fy[y])
      for (std::size_t i = 0; i < std::size_t{w} * 4; ++i)
        out.texels[std::size_t{y} * w * 4 + i] += t.weight * rows[std::size_t{t.index} * w * 4 + i];
  return out;
}

}  // namespace

std::uint32_t mip_level_count(std::uint32_t width, std::uint32_t height) {
  if (width == 0 || height == 0) return 0;
  std::uint32_t n = 0;
  for (std::uint32_t s = std::max(width, height); s > 0; s >>= 1) ++n;
  return n;
}

std::vector<MipLevel> make_mip_chain(std::uint32_t width, std::uint32_t height, std::span<const std::uint8_t> rgba8,
                                     TextureEncoding encoding) {
  std::vector<MipLevel> chain;
  if (width == 0 || height == 0 || rgba8.size() != std::size_t{width} * height * 4) return chain;
  Plane level = decode(width, height, rgba8, encoding);
  const std::uint32_t levels = mip_level_count(width, height);
  for (std::uint32_t n = 1; n < levels; ++n) {
    level = halve(level);
    chain.push_back(encode(level, encoding));
  }
  return chain;
}

const std::vector<MipLevel>* stored_mip_chain(const Texture& texture, TextureEncoding encoding) {
  const auto& chain = encoding == TextureEncoding::srgb ? texture.srgb_mips : texture.linear_mips;
  const std::uint32_t levels = mip_level_count(texture.width, texture.height);
  if (levels == 0 || chain.size() != levels - 1) return nullptr;
  for (std::uint32_t n = 1; n < levels; ++n) {
    const MipLevel& l = chain[n - 1];
    if (l.width != std::max(texture.width >> n, 1u) || l.height != std::max(texture.height >> n, 1u) ||
        l.rgba8.size() != std::size_t{l.width} * l.height * 4)
      return nullptr;
  }
  return &chain;
}

void generate_mips(Scene& scene) {
  const auto make = [&](int index, TextureEncoding enc) {
    if (index < 0 || index >= static_cast<int>(scene.textures.size())) return;
    Texture& t = scene.textures[static_cast<std::size_t>(index)];
    if (stored_mip_chain(t, enc)) return;
    (enc == TextureEncoding::srgb ? t.srgb_mips : t.linear_mips) = make_mip_chain(t.width, t.height, t.rgba8, enc);
  };
  for (const Material& m : scene.materials) {
    make(m.base_color_texture, TextureEncoding::srgb);
    make(m.metal_rough_texture, TextureEncoding::linear);
  }
}

}  // namespace fg::scene
