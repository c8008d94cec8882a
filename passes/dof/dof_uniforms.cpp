#include "passes/dof/dof_uniforms.hpp"

#include <stdexcept>
#include <string>

#include "passes/dof/dof_params.hpp"

namespace fg::passes {

using namespace dof_params;

Extent2D dof_tile_count(Extent2D full, std::uint32_t tile) {
  return {std::max(1u, full.width / tile), std::max(1u, full.height / tile)};
}

gpu::DofUniforms dof_uniforms(const Params& p, Extent2D full, DepthPlanes planes, bool naive, bool count_guards) {
  const ThinLens lens = thin_lens(p);
  if (!lens.valid())
    throw std::invalid_argument("the lens cannot focus at " + std::to_string(lens.focus_m) +
                                " m with a focal length of " + std::to_string(lens.focal_m * 1000.0) + " mm");
  gpu::DofUniforms u{};
  u.lens = glm::vec4(static_cast<float>(lens.coc_scale_px(full.width)), static_cast<float>(lens.focus_m),
                     static_cast<float>(p[kMaxCoc]), naive ? p[kCocSizeInPixels] : 0.0f);
  const auto tile = static_cast<std::uint32_t>(p[kTileSize]);
  const auto d = depth_coefficients(planes);
  u.depth = glm::vec4(static_cast<float>(d[0]), static_cast<float>(d[1]), static_cast<float>(d[2]),
                      1.0f / static_cast<float>(tile));
  u.size = glm::vec4(static_cast<float>(full.width), static_cast<float>(full.height),
                     1.0f / static_cast<float>(full.width), 1.0f / static_cast<float>(full.height));
  const Extent2D tiles = dof_tile_count(full, tile);
  u.tiles = glm::ivec4(static_cast<int>(tile), static_cast<int>(tiles.width), static_cast<int>(tiles.height),
                       naive ? p[kNumSamples] : p[kRings]);
  int flags = p[kSpread] ? gpu::kDofSpread : 0;
  if (count_guards) flags |= gpu::kDofCountGuards;
  u.params = glm::vec4(p[kBackgroundRange], p[kAlphaScale], 0.0f, 0.0f);
  if (naive) {
    if (p[kDilateTiles]) flags |= gpu::kDofDilate;
    u.modes = glm::ivec4(p[kCocSign], p[kTileSampling], flags, p[kNormalization]);
    u.params.z = 1.0f / static_cast<float>(p[kNumSamples]);
  } else {
    if (p[kMedian]) flags |= gpu::kDofMedian;
    if (p[kHalfResolution]) flags |= gpu::kDofHalfRes;
    if (p[kBackgroundFill]) flags |= gpu::kDofBackgroundFill;
    u.modes = glm::ivec4(p[kSeparation], p[kTileSampling], flags, 0);
    const auto kernel = ring_kernel(p[kRings]);
    std::copy(kernel.begin(), kernel.end(), u.kernel);
    u.params.w = static_cast<float>(kernel.size());
  }
  return u;
}

}  // namespace fg::passes
