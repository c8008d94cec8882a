#pragma once
// The testkit types' params by key, shared by their schemas (testkit.cpp) and implementations
// (testkit_vk.cpp), as a built-in family shares its own.
#include "framegraph/registry/pass_type.hpp"

namespace fg::test::testkit_params {

inline constexpr Param<float> kBase{"base"};       ///< test.fill
inline constexpr Param<float> kScale{"scale"};     ///< test.mad
inline constexpr Param<float> kOffset{"offset"};   ///< test.mad
inline constexpr Param<float> kRange{"range"};     ///< test.gradient
inline constexpr Param<Choice> kFactor{"factor"};  ///< test.select
inline constexpr Param<int> kTrips{"trips"};       ///< test.loop
inline constexpr Param<bool> kByLane{"by_lane"};   ///< test.loop
inline constexpr Param<int> kMip{"mip"};           ///< test.cube_mip

}  // namespace fg::test::testkit_params
