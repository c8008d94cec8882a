#pragma once
// tonemap's params by key: its schema (tonemap.cpp) is declared from them and its implementation
// (tonemap_vk.cpp) reads through them, so the two cannot disagree on a name or a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::tonemap_params {

inline constexpr Param<Choice> kOperator{"operator"};
inline constexpr Param<double> kExposure{"exposure"};  ///< EV stops

}  // namespace fg::passes::tonemap_params
