#version 450
// Hi-Z reduction for an r32f pyramid (closest depth only). See hiz_reduce.glsl.
#extension GL_GOOGLE_include_directive : require
#define HIZ_FORMAT r32f
#define HIZ_FARTHEST 0
#include "hiz/hiz_reduce.glsl"
