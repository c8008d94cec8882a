// hiz.build: a depth pyramid for hierarchical SSR tracing.
#include "passes/builtin.hpp"

namespace fg::passes {

void register_hiz(Registry& reg) {
  PassType t;
  t.name = "hiz.build";
  t.family = "hiz";
  t.doc = "Builds a min/max depth pyramid (full mip chain) from the depth buffer";
  t.inputs = {in_texture("depth", kDepthFormats, "reverse-Z depth")};
  auto out = out_texture("hiz", Access::storage_write, Format::r32f, {Format::r32f, Format::rg32f, Format::r16f},
                         "depth pyramid; mip 0 is a copy of depth (depth formats cannot be storage images)");
  out.extent_from = "depth";
  out.default_mips = 0;
  t.outputs = {out};
  t.params = {param_enum("reduction", "closest", {"closest", "farthest"},
                         "which depth each texel keeps: the closest (max in reverse-Z) for conservative tracing")};
  reg.add(std::move(t));
}

}  // namespace fg::passes
