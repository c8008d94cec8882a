#pragma once
// The params of scene.gbuffer and scene.lighting by key: their schemas (scene.cpp) are declared
// from them and their implementations (gbuffer_vk.cpp) read through them, so the two cannot
// disagree on a name or a type.
#include "framegraph/registry/pass_type.hpp"

namespace fg::passes::scene_params {

// scene.gbuffer.
inline constexpr Param<bool> kJitter{"jitter"};
inline constexpr Param<int> kJitterPhases{"jitter_phases"};
inline constexpr Param<bool> kObjectMotion{"object_motion"};
inline constexpr Param<float> kLodBias{"lod_bias"};
// scene.lighting.
inline constexpr Param<Vec<3>> kSunDirection{"sun_direction"};
inline constexpr Param<Vec<3>> kSunColor{"sun_color"};
inline constexpr Param<float> kSunIntensity{"sun_intensity"};
inline constexpr Param<float> kAmbient{"ambient"};

}  // namespace fg::passes::scene_params
