// view.convert: an engine's depth and motion, in the conventions its View declares, turned into
// the internal ones every other pass reads (reverse-Z depth; motion in pixels, current to previous).
#include "passes/builtin.hpp"

namespace fg::passes {

void register_view(Registry& reg) {
  PassType t;
  t.name = "view.convert";
  t.family = "view";
  t.doc =
      "Converts a G-buffer's depth and motion from the conventions of the frame's view (forward or reverse Z, "
      "[0,1] or [-1,1]; motion in pixels or uv, either direction, scaled) to reverse-Z depth and motion in pixels "
      "pointing to last frame";
  t.inputs = {in_texture("depth", kDepthFormats, "depth in the view's depth convention"),
              in_texture("motion", kMotionFormats,
                         "motion in the view's motion convention; a third channel is last frame's depth, in the "
                         "view's depth convention")};
  SlotSchema depth =
      out_texture("depth", Access::storage_write, Format::r32f, {Format::r32f}, "reverse-Z depth (1 near, 0 far)");
  depth.extent_from = "depth";
  SlotSchema motion = out_texture("motion", Access::storage_write, Format::rg16f, kMotionFormats,
                                  "motion in pixels, this frame's pixel to last frame's; a third channel is last "
                                  "frame's reverse-Z depth");
  motion.extent_from = "motion";
  t.outputs = {depth, motion};
  reg.add(std::move(t));
}

}  // namespace fg::passes
