#pragma once
// reflect.reproject's params by key: its schema (reproject.cpp) is declared from them and its
// implementation (reproject_vk.cpp) reads through them, so the two cannot disagree on a name or
// a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::reproject_params {

inline constexpr Param<Choice> kMethod{"method"};
inline constexpr Param<Choice> kClamp{"clamp"};
inline constexpr Param<Choice> kRayVectors{"ray_vectors"};
inline constexpr Param<float> kBlend{"blend"};
inline constexpr Param<float> kVarianceGamma{"variance_gamma"};
inline constexpr Param<float> kParallaxK{"parallax_k"};

}  // namespace fg::passes::reproject_params
