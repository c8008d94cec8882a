// reflect.reproject: resolves SSR hits into reflection colour and accumulates it over frames,
// reprojecting last frame's reflection by one of the origin document's methods.
#include "passes/builtin.hpp"
#include "passes/reproject/reproject_params.hpp"

namespace fg::passes {

void register_reproject(Registry& reg) {
  using namespace reproject_params;
  PassType t;
  t.name = "reflect.reproject";
  t.family = "reproject";
  t.dynamic_resolution = true;
  t.doc = "Resolves SSR hits into reflected colour and accumulates it on history found by a reprojection method";
  t.inputs = {
      in_texture("hit", {Format::rgba32f, Format::rgba16f}, "SSR hits, one layer per ray (ssr.linear, ssr.hiz)"),
      in_texture("color", kHdrFormats, "HDR colour the hits look up (the lit frame)"),
      in_texture("depth", kDepthFormats, "reverse-Z depth"),
      in_texture("normal", kNormalFormats, "view-space normal + roughness"),
      in_texture("motion", kMotionFormats, "surface motion in pixels"),
      in_history("history", kHdrFormats, "last frame's accumulated reflection (reflection@prev)"),
      in_history("depth_history", kDepthFormats, "last frame's depth (depth@prev); needed by method depth_history",
                 true),
  };
  SlotSchema vector = out_texture("vector", Access::storage_write, Format::rgba32f, {Format::rgba32f, Format::rgba16f},
                                  "the reprojection vector in pixels (rg) and 1 where the method held (b), for "
                                  "inspection and tests");
  vector.optional = true;
  t.outputs = {out_texture("reflection", Access::storage_write, Format::rgba16f, kHdrFormats,
                           "accumulated reflection, premultiplied: rgb = confidence * colour, a = confidence"),
               vector};
  t.params = {
      quality_knob(param_enum(kMethod, "candidates", {"surface", "depth_history", "candidates", "parallax_candidates"},
                 "surface: motion at the incidence point; depth_history: the exact 10-step reconstruction; "
                 "candidates: the smallest of the vectors right under camera rotation (the surface's), camera "
                 "translation (the reflection's virtual point's) and object motion (the hit's); parallax_candidates: "
                 "the published 4-vector variant")),
      quality_knob(param_enum(kClamp, "variance", {"none", "aabb", "variance"}, "neighbourhood clamp of the history")),
      param_enum(kRayVectors, "average", {"average", "first"},
                 "with several rays: the mean of the successful rays' vectors, or the first one's"),
      quality_knob(param_float(kBlend, 0.9, 0.0, 1.0, "weight of the history when it is valid"), {0.8, 0.9, 0.95}),
      param_float(kVarianceGamma, 1.0, 0.1, 4.0, "width of the variance box in standard deviations"),
      param_float(kParallaxK, 0.02, 0.0, 10.0,
                  "parallax_candidates: v * saturate(1 - ray_length * k), 1 / metres (hand-tuned in the method)"),
  };
  t.check = [](const PassDecl& d, const PassType&, Diagnostics& diags) {
    if (d.enum_param(kMethod) == "depth_history" && !d.input("depth_history")) {
      diags.error(d.loc, "pass '" + d.name + "' uses method depth_history but binds no 'depth_history' input",
                  "bind `depth_history: depth@prev` and mark depth `history: true`, or choose another method");
    }
  };
  reg.add(std::move(t));
}

}  // namespace fg::passes
