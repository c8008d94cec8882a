#version 450
// Hi-Z reduction for an rg32f pyramid (closest in r, farthest in g). See hiz_reduce.glsl.
#extension GL_GOOGLE_include_directive : require
#define HIZ_FORMAT rg32f
#define HIZ_FARTHEST 1
#include "hiz/hiz_reduce.glsl"
