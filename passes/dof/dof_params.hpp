#pragma once
// The params of dof.gather and dof.naive by key: their schemas (dof.cpp) are declared from them
// and their implementations (dof_vk.cpp, dof_uniforms.cpp, dof_lens.cpp) read through them, so
// the two cannot disagree on a name or a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::dof_params {

// The lens and the depth planes, both types.
inline constexpr Param<double> kFocusDistance{"focus_distance"};  ///< metres
inline constexpr Param<double> kFNumber{"f_number"};
inline constexpr Param<double> kFocalLength{"focal_length"};  ///< millimetres
inline constexpr Param<double> kSensorWidth{"sensor_width"};  ///< millimetres
inline constexpr Param<double> kMaxCoc{"max_coc"};            ///< pixels
inline constexpr Param<double> kNear{"near"};
inline constexpr Param<double> kFar{"far"};
// Both types.
inline constexpr Param<int> kTileSize{"tile_size"};
inline constexpr Param<Choice> kTileSampling{"tile_sampling"};
inline constexpr Param<bool> kSpread{"spread"};
inline constexpr Param<float> kAlphaScale{"alpha_scale"};
inline constexpr Param<float> kBackgroundRange{"background_range"};
// dof.gather.
inline constexpr Param<int> kRings{"rings"};
inline constexpr Param<Choice> kSeparation{"separation"};
inline constexpr Param<bool> kBackgroundFill{"background_fill"};
inline constexpr Param<bool> kMedian{"median"};
inline constexpr Param<bool> kHalfResolution{"half_resolution"};
// dof.naive.
inline constexpr Param<int> kNumSamples{"num_samples"};
inline constexpr Param<float> kCocSizeInPixels{"coc_size_in_pixels"};
inline constexpr Param<Choice> kNormalization{"normalization"};
inline constexpr Param<Choice> kCocSign{"coc_sign"};
inline constexpr Param<bool> kDilateTiles{"dilate_tiles"};

}  // namespace fg::passes::dof_params
