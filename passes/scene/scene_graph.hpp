#pragma once
// The scene passes as the studies' graphs begin (taa, dof and reproject measure their passes on
// the room with them). Part of the bench-and-test library (fg_studies), not of the shipped passes.

#include "framegraph/core/builder.hpp"

namespace fg::passes {

/// The scene prefix of the study graphs: scene.gbuffer writing the declared `depth`, `normal`,
/// `albedo` (and `motion` when asked), then scene.lighting writing `hdr`.
void add_scene_passes(GraphBuilder& b, bool jitter, bool motion);

}  // namespace fg::passes
