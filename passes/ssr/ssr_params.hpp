#pragma once
// The params of ssr.linear and ssr.hiz by key: their schemas (ssr.cpp) are declared from them
// and their implementation (ssr_vk.cpp) reads through them, so the two cannot disagree on a name
// or a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::ssr_params {

// Both types.
inline constexpr Param<int> kRaysPerPixel{"rays_per_pixel"};
inline constexpr Param<float> kThickness{"thickness"};
inline constexpr Param<double> kMaxRoughness{"max_roughness"};
inline constexpr Param<float> kMaxDistance{"max_distance"};
inline constexpr Param<bool> kJitter{"jitter"};
inline constexpr Param<int> kSeed{"seed"};
inline constexpr Param<float> kEdgeFade{"edge_fade"};
/// Steps per ray: march steps (linear) or traversal steps (hiz); ssr.hiz once called it
/// max_iterations.
inline constexpr Param<int> kMaxSteps{"max_steps"};
// ssr.linear.
inline constexpr Param<float> kStride{"stride"};
// ssr.hiz.
inline constexpr Param<int> kStartLevel{"start_level"};

}  // namespace fg::passes::ssr_params
