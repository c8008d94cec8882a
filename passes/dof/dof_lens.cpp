#include "passes/dof/dof_lens.hpp"

#include <cmath>

#include "passes/dof/dof_params.hpp"

namespace fg::passes {

ThinLens thin_lens(const Params& p) {
  ThinLens l;
  l.focal_m = p[dof_params::kFocalLength] / 1000.0;
  l.f_number = p[dof_params::kFNumber];
  l.focus_m = p[dof_params::kFocusDistance];
  l.sensor_m = p[dof_params::kSensorWidth] / 1000.0;
  l.max_coc_px = p[dof_params::kMaxCoc];
  return l;
}

std::array<double, 3> depth_coefficients(DepthPlanes planes) {
  const double n = planes.near;
  const double r = planes.far > 0.0 && std::isfinite(planes.far) ? n / planes.far : 0.0;
  return {n, 1.0 - r, r};
}

}  // namespace fg::passes
