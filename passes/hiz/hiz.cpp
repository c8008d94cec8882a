// hiz.build: the depth pyramid the hierarchical SSR tracer walks.
#include "passes/builtin.hpp"

namespace fg::passes {

void register_hiz(Registry& reg) {
  PassType t;
  t.name = "hiz.build";
  t.family = "hiz";
  t.dynamic_resolution = true;  // the chain of the part of the image a frame covers
  t.doc = "Builds the full mip chain of a reverse-Z depth pyramid: each texel keeps the closest depth of its "
          "footprint (and the farthest in g for rg32f); odd sizes covered exactly";
  t.inputs = {in_texture("depth", kDepthFormats, "reverse-Z depth (a depth buffer, or an r32f copy of one)")};
  auto out = out_texture("hiz", Access::storage_write, Format::r32f, {Format::r32f, Format::rg32f},
                         "depth pyramid, full mip chain; mip 0 is the depth buffer itself");
  out.extent_from = "depth";
  out.default_mips = 0;
  t.outputs = {out};
  reg.add(std::move(t));
}

}  // namespace fg::passes
