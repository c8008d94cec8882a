#pragma once
// The uniform block of the depth-of-field dispatches (shaders/dof/dof_interface.h), made from a
// pass's params for the Vulkan implementation and for the tests' CPU reference alike.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "framegraph/core/graph.hpp"
#include "framegraph/registry/params.hpp"
#include "passes/dof/dof_lens.hpp"
#include "shaders/dof/dof_interface.h"

namespace fg::passes {

/// dof.gather's ring kernel: the centre, then ring r = 1..rings of 8 r samples at radius
/// r / rings (odd rings turned by half a step so samples of neighbouring rings do not line up).
/// Each entry is (x, y, distance, 0) in units of the gather radius.
inline std::vector<glm::vec4> ring_kernel(int rings) {
  rings = std::clamp(rings, 1, 8);
  std::vector<glm::vec4> k{glm::vec4(0.0f)};
  for (int r = 1; r <= rings; ++r) {
    const int count = 8 * r;
    const double radius = static_cast<double>(r) / rings;
    for (int i = 0; i < count; ++i) {
      const double angle = (i + 0.5 * (r & 1)) / count * 2.0 * std::numbers::pi;
      k.emplace_back(static_cast<float>(radius * std::cos(angle)), static_cast<float>(radius * std::sin(angle)),
                     static_cast<float>(radius), 0.0f);
    }
  }
  static_assert(1 + 4 * 8 * 9 == gpu::kDofMaxKernel);
  return k;
}

/// Tiles across and down for an image of `full` and tiles of `tile` pixels (the last row and
/// column take what is left).
Extent2D dof_tile_count(Extent2D full, std::uint32_t tile);

/// The block for a dof.gather (naive false) or dof.naive pass with params `p` on an image of
/// `full`, with linear depth from `planes`. `count_guards`: the guards buffer is bound. Throws
/// std::invalid_argument when the lens cannot focus where it is asked to.
gpu::DofUniforms dof_uniforms(const Params& p, Extent2D full, DepthPlanes planes, bool naive, bool count_guards);

}  // namespace fg::passes
