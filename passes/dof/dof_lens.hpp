#pragma once
// The depth-of-field passes' lens (the scene's thin lens, framegraph/scene/thin_lens.hpp) as
// their params give it, and the planes their linear depth comes from.

#include <array>

#include "framegraph/registry/params.hpp"
#include "framegraph/scene/thin_lens.hpp"

namespace fg::passes {

using scene::ThinLens;

/// The lens params of a dof.* pass (focal_length and sensor_width in millimetres).
ThinLens thin_lens(const Params& p);

/// The planes of a reverse-Z projection; far 0 or infinite: no far plane.
struct DepthPlanes {
  double near = 0.1;
  double far = 200.0;
};

/// (a, b, c) with view depth = a / (d b + c) for reverse-Z depth d: (n, 1 - n/f, n/f).
std::array<double, 3> depth_coefficients(DepthPlanes planes);

}  // namespace fg::passes
