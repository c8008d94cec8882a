#pragma once
// The params of probe.capture, probe.prefilter and probe.brdf_lut by key: their schemas
// (probe.cpp) are declared from them and their implementations (*_vk.cpp) read through them.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::probe_params {

// All three: with no material smoother than this, the pass is not needed.
inline constexpr Param<double> kMaxRoughness{"max_roughness"};
// probe.capture: the light, as scene.lighting's params name it, so a graph sets both alike.
inline constexpr Param<Vec<3>> kSunDirection{"sun_direction"};
inline constexpr Param<Vec<3>> kSunColor{"sun_color"};
inline constexpr Param<float> kSunIntensity{"sun_intensity"};
inline constexpr Param<float> kAmbient{"ambient"};
inline constexpr Param<bool> kMovingObjects{"moving_objects"};
inline constexpr Param<float> kNear{"near"};
// probe.prefilter and probe.brdf_lut.
inline constexpr Param<int> kSamples{"samples"};

}  // namespace fg::passes::probe_params
