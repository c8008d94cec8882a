#version 450
// dof.naive: its guard counters to zero before the frame counts them.
layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 0) buffer Guards { uint background_guards; uint foreground_guards; } guards;

void main() {
  guards.background_guards = 0u;
  guards.foreground_guards = 0u;
}
