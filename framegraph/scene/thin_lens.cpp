#include "framegraph/scene/thin_lens.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fg::scene {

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

}  // namespace fg::scene
