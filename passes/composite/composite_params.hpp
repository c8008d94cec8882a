#pragma once
// composite's params by key: its schema (composite.cpp) is declared from them and its
// implementation (composite_vk.cpp) reads through them, so the two cannot disagree on a name or
// a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::composite_params {

inline constexpr Param<float> kReflectionIntensity{"reflection_intensity"};
inline constexpr Param<Vec<2>> kRoughnessFade{"roughness_fade"};
inline constexpr Param<int> kProbeSteps{"probe_steps"};

}  // namespace fg::passes::composite_params
