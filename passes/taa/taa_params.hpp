#pragma once
// The params of taa and taa.fast by key: their schemas (taa.cpp) are declared from them and
// their implementations (taa_vk.cpp) read through them, so the two cannot disagree on a name or
// a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::taa_params {

// Both types.
inline constexpr Param<bool> kLumaWeighting{"luma_weighting"};
inline constexpr Param<bool> kDilateMotion{"dilate_motion"};
inline constexpr Param<float> kDisocclusion{"disocclusion"};
// taa.
inline constexpr Param<Choice> kHistoryFilter{"history_filter"};
inline constexpr Param<Choice> kRectification{"rectification"};
inline constexpr Param<float> kVarianceGamma{"variance_gamma"};
inline constexpr Param<float> kBlend{"blend"};
inline constexpr Param<float> kHistorySharpness{"history_sharpness"};
inline constexpr Param<Choice> kReconstruction{"reconstruction"};
inline constexpr Param<float> kMotionBlend{"motion_blend"};
// taa.upscale (with kHistoryFilter, kRectification, kVarianceGamma, kBlend, kHistorySharpness and
// kMotionBlend).
inline constexpr Param<Choice> kKernel{"kernel"};
inline constexpr Param<float> kSigma{"sigma"};
inline constexpr Param<float> kMotionBox{"motion_box"};
inline constexpr Param<float> kPreviousWeight{"previous_weight"};
inline constexpr Param<float> kBeforeLastWeight{"before_last_weight"};
inline constexpr Param<float> kStillBlend{"still_blend"};
inline constexpr Param<float> kEdgeBox{"edge_box"};
inline constexpr Param<float> kThirdBackWeight{"third_back_weight"};
// taa.fast.
inline constexpr Param<float> kFeedbackMin{"feedback_min"};
inline constexpr Param<float> kFeedbackMax{"feedback_max"};

}  // namespace fg::passes::taa_params
