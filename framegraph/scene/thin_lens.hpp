#pragma once
// The thin lens: the depth-of-field passes blur by it, the lens-accumulation reference renders
// through it, and the tests' CPU reference checks both against it. Lengths in metres unless a
// name says otherwise.
//
// A thin lens of focal length f and f-number N focused at z_f images a point at view depth z as a
// disc on the sensor of diameter f^2 / (N (z_f - f)) * (z - z_f) / z. On an image W pixels wide
// over a sensor s wide, the signed radius in pixels is
//     coc(z) = K (1 - z_f / z),   K = 0.5 f^2 / (N (z_f - f)) * W / s,
// negative in front of the focal plane, positive behind, clamped to max_coc.
//
// The reference renders the scene through a pinhole moved over a disc of radius R in the lens
// plane, shearing the frustum so the focal plane stays put; a point at depth z then moves on the
// image by (offset / z_f)(1 - z_f / z) of the focal plane's width, 2 z_f tan(fov_x / 2) = W pixels.
// The blur discs agree when R = K * 2 z_f tan(fov_x / 2) / W, i.e.
//     R = f^2 z_f tan(fov_x / 2) / (N (z_f - f) s).

#include <array>
#include <cstdint>

namespace fg::scene {

struct ThinLens {
  double focal_m = 0.05;
  double f_number = 2.8;
  double focus_m = 5.0;
  double sensor_m = 0.036;
  double max_coc_px = 16.0;

  /// The lens can focus at focus_m (beyond its focal length) and has an aperture.
  bool valid() const { return focus_m > focal_m * 1.001 && f_number > 0.0 && sensor_m > 0.0; }
  /// K above, for an image `width` pixels wide.
  double coc_scale_px(std::uint32_t width) const;
  /// The signed, clamped CoC radius in pixels of view depth `z` (metres; infinity allowed).
  double coc_px(double z, std::uint32_t width) const;
  /// The unclamped one.
  double coc_px_unclamped(double z, std::uint32_t width) const;
  /// R above, for a horizontal field of view with tan(fov_x / 2) = tan_half_fov_x.
  double aperture_radius_m(double tan_half_fov_x) const;
};

/// A point on the unit disc for a point of the unit square (Shirley and Chiu's concentric map,
/// which keeps strata compact).
std::array<double, 2> concentric_disc(double u, double v);

}  // namespace fg::scene
