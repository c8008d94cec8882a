#version 450
// The G-buffer without a motion output, for graphs that bind no motion slot.
#extension GL_GOOGLE_include_directive : require
#define FG_GBUFFER_NO_MOTION
#include "scene/gbuffer_main.glsl"
