// dof.gather and dof.naive: depth of field. dof.gather is scatter-as-gather with tile max-CoC /
// min-depth and signed CoC; dof.naive is the origin document's shader, kept as a baseline.
#include "passes/builtin.hpp"

namespace fg::passes {
namespace {

std::vector<ParamSchema> lens_params() {
  return {
      param_float("focus_distance", 5.0, 0.01, 1000.0, "distance in focus, view-space metres"),
      param_float("aperture", 2.8, 0.5, 64.0, "f-number of the thin lens"),
      param_float("focal_length", 50.0, 1.0, 1000.0, "focal length, millimetres (36 mm sensor width)"),
      param_float("max_coc", 16.0, 0.0, 64.0, "largest circle of confusion radius, pixels"),
  };
}

}  // namespace

void register_dof(Registry& reg) {
  PassType g;
  g.name = "dof.gather";
  g.family = "dof";
  g.doc = "Scatter-as-gather depth of field: signed CoC, tiles, presort, gather, median, composite";
  g.inputs = {in_texture("color", kHdrFormats, "HDR colour"), in_texture("depth", kDepthFormats, "reverse-Z depth")};
  g.outputs = {
      out_texture("color", Access::storage_write, Format::rgba16f, kHdrFormats, "HDR colour with depth of field")};
  g.params = lens_params();
  g.params.push_back(param_int("tile_size", 16, 4, 64, "tile edge in pixels for max-CoC / min-depth"));
  g.params.push_back(param_int("rings", 3, 1, 8, "sample rings of the gather kernel"));
  g.params.push_back(param_enum("separation", "signed_coc", {"signed_coc", "tile_depth"},
                                "near/far split: by CoC sign, or by depth against the tile's closest depth"));
  g.params.push_back(param_enum("tile_sampling", "point", {"point", "linear"},
                                "how tile maps are sampled after 3x3 dilation (point is conservative)"));
  g.params.push_back(param_bool("spread", true, "weight samples by whether their CoC reaches the pixel"));
  g.params.push_back(param_float("alpha_scale", 1.0, 0.1, 4.0, "foreground alpha constant (the origin's 2)"));
  g.params.push_back(param_float("background_range", 2.5, 0.01, 100.0, "tile_depth separation range, metres"));
  g.params.push_back(param_bool("median", true, "3x3 median post-filter of the gathered layers"));
  const auto slots_in = g.inputs;
  const auto slots_out = g.outputs;
  reg.add(std::move(g));

  PassType n;
  n.name = "dof.naive";
  n.family = "dof";
  n.doc = "The origin document's gather shader as written (abs CoC, no spread term), as a baseline";
  n.inputs = slots_in;
  n.outputs = slots_out;
  n.params = lens_params();
  n.params.push_back(param_int("num_samples", 5, 1, 16, "samples per axis each side (the origin's NUM_SAMPLES)"));
  n.params.push_back(param_int("tile_size", 20, 4, 64, "tile edge in pixels"));
  n.params.push_back(param_enum("tile_sampling", "linear", {"linear", "point"}, "how the tile map is sampled"));
  n.params.push_back(param_float("background_range", 2.5, 0.01, 100.0, "the origin's BACKGROUND_RANGE, metres"));
  reg.add(std::move(n));
}

}  // namespace fg::passes
