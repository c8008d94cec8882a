#include "passes/dof/dof_lens.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "passes/dof/dof_params.hpp"

namespace fg::passes {

double ThinLens::coc_scale_px(std::uint32_t width) const {
  return 0.5 * focal_m * focal_m / (f_number * (focus_m - focal_m)) * static_cast<double>(width) / sensor_m;
}

double ThinLens::coc_px_unclamped(double z, std::uint32_t width) const {
  return coc_scale_px(width) * (1.0 - focus_m / z);
}

double ThinLens::coc_px(double z, std::uint32_t width) const {
  return std::clamp(coc_px_unclamped(z, width), -max_coc_px, max_coc_px);
}

double ThinLens::aperture_radius_m(double tan_half_fov_x) const {
  return focal_m * focal_m * focus_m * tan_half_fov_x / (f_number * (focus_m - focal_m) * sensor_m);
}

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

std::array<double, 2> concentric_disc(double u, double v) {
  const double ox = 2.0 * u - 1.0, oy = 2.0 * v - 1.0;
  if (ox == 0.0 && oy == 0.0) return {0.0, 0.0};
  const double quarter = std::numbers::pi / 4.0;
  double r, theta;
  if (std::abs(ox) > std::abs(oy)) {
    r = ox;
    theta = quarter * (oy / ox);
  } else {
    r = oy;
    theta = 2.0 * quarter - quarter * (ox / oy);
  }
  return {r * std::cos(theta), r * std::sin(theta)};
}

}  // namespace fg::passes
