#include "passes/dof/dof_uniforms.hpp"

#include <stdexcept>
#include <string>

namespace fg::passes {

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
                     p.real("max_coc"), naive ? p.real("coc_size_in_pixels") : 0.0f);
  const auto tile = static_cast<std::uint32_t>(p.integer("tile_size"));
  const auto d = depth_coefficients(planes);
  u.depth = glm::vec4(static_cast<float>(d[0]), static_cast<float>(d[1]), static_cast<float>(d[2]),
                      1.0f / static_cast<float>(tile));
  u.size = glm::vec4(static_cast<float>(full.width), static_cast<float>(full.height),
                     1.0f / static_cast<float>(full.width), 1.0f / static_cast<float>(full.height));
  const Extent2D tiles = dof_tile_count(full, tile);
  u.tiles = glm::ivec4(static_cast<int>(tile), static_cast<int>(tiles.width), static_cast<int>(tiles.height),
                       static_cast<int>(p.integer(naive ? "num_samples" : "rings")));
  int flags = p.boolean("spread") ? gpu::kDofSpread : 0;
  if (count_guards) flags |= gpu::kDofCountGuards;
  u.params = glm::vec4(p.real("background_range"), p.real("alpha_scale"), 0.0f, 0.0f);
  if (naive) {
    if (p.boolean("dilate_tiles")) flags |= gpu::kDofDilate;
    u.modes = glm::ivec4(p.enum_value("coc_sign"), p.enum_value("tile_sampling"), flags, p.enum_value("normalization"));
    u.params.z = 1.0f / static_cast<float>(p.integer("num_samples"));
  } else {
    if (p.boolean("median")) flags |= gpu::kDofMedian;
    if (p.boolean("half_resolution")) flags |= gpu::kDofHalfRes;
    if (p.boolean("background_fill")) flags |= gpu::kDofBackgroundFill;
    u.modes = glm::ivec4(p.enum_value("separation"), p.enum_value("tile_sampling"), flags, 0);
    const auto kernel = ring_kernel(static_cast<int>(p.integer("rings")));
    std::copy(kernel.begin(), kernel.end(), u.kernel);
    u.params.w = static_cast<float>(kernel.size());
  }
  return u;
}

}  // namespace fg::passes
