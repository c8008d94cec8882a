// ssr.linear and ssr.hiz: screen-space reflection rays. Both write, per ray, its hit's uv,
// confidence and length into one layer of `hit`, so either can feed reflect.reproject.
#include <sstream>

#include "framegraph/registry/params.hpp"
#include "passes/builtin.hpp"
#include "passes/ssr/ssr_params.hpp"

namespace fg::passes {
namespace {

using namespace ssr_params;

std::vector<ParamSchema> common_params() {
  return {
      quality_knob(param_int(kRaysPerPixel, 1, 1, 16,
                "rays traced per pixel, one layer of `hit` each; rough surfaces draw them from GGX visible normals"), {1, 2, 4}),
      quality_knob(param_float(kThickness, 0.1, 0.001, 10.0, "depth a surface is assumed to have behind it, view-space metres"), {0.05, 0.1, 0.2}),
      param_float(kMaxRoughness, 0.6, 0.0, 1.0, "surfaces rougher than this get no ray"),
      param_float(kMaxDistance, 50.0, 0.1, 1000.0, "longest ray, view-space metres"),
      param_bool(kJitter, true, "new ray directions and start offsets every frame (for temporal accumulation)"),
      param_int(kSeed, 0, 0, 1 << 20,
                "added to the frame number that draws the rays: a converged reference averages renders of one "
                "frame with different seeds"),
      param_float(kEdgeFade, 0.1, 0.0, 0.5, "fraction of the screen over which hits near its border fade out"),
  };
}

SlotSchema hit_output() {
  SlotSchema s = out_texture("hit", Access::storage_write, Format::rgba32f, {Format::rgba32f, Format::rgba16f},
                             "per ray (one layer each): hit uv in xy, confidence in z (0 = miss), ray length in "
                             "view-space metres in w; rgba16f rounds uv to about half a pixel at 1280 wide");
  s.layers_param = kRaysPerPixel.name;
  return s;
}

// SSR is not needed when no material of the scene is smoother than the cutoff.
std::optional<std::string> ssr_needed(const Params& p, const SceneFacts& facts) {
  if (!facts.smoothest_roughness) return std::nullopt;
  const double cutoff = p[kMaxRoughness];
  if (*facts.smoothest_roughness <= cutoff) return std::nullopt;
  std::ostringstream o;
  o << "no material is smoother than max_roughness " << cutoff << " (the smoothest has roughness "
    << *facts.smoothest_roughness << ")";
  return o.str();
}

}  // namespace

void register_ssr(Registry& reg) {
  PassType lin;
  lin.name = "ssr.linear";
  lin.family = "ssr";
  lin.dynamic_resolution = true;
  lin.doc = "Screen-space reflections by a perspective-correct DDA march in screen space (McGuire and Mara 2014)";
  lin.inputs = {in_texture("depth", kDepthFormats, "reverse-Z depth"),
                in_texture("normal", kNormalFormats, "view-space normal + roughness")};
  lin.outputs = {hit_output()};
  lin.params = common_params();
  lin.params.push_back(quality_knob(param_int(kMaxSteps, 64, 1, 1024, "march steps per ray"), {32, 64, 128, 256}));
  lin.params.push_back(quality_knob(param_float(kStride, 1.0, 1.0, 64.0, "pixels advanced per step (hits refined by bisection)"), {4, 2, 1}));
  lin.needed = ssr_needed;
  reg.add(std::move(lin));

  PassType hiz;
  hiz.name = "ssr.hiz";
  hiz.family = "ssr";
  hiz.dynamic_resolution = true;
  hiz.doc = "Screen-space reflections traced through the Hi-Z depth pyramid (closest-depth tracing, cell crossing)";
  hiz.inputs = {in_texture("depth", kDepthFormats, "reverse-Z depth"),
                in_texture("normal", kNormalFormats, "view-space normal + roughness"),
                in_texture("hiz", {Format::r32f, Format::rg32f}, "depth pyramid from hiz.build")};
  hiz.outputs = {hit_output()};
  hiz.params = common_params();
  hiz.params.push_back(quality_knob(param_int(kMaxSteps, 64, 1, 1024, "traversal steps per ray"), {32, 64, 128, 256}));
  hiz.params.push_back(param_int(kStartLevel, 0, 0, 15, "pyramid level the traversal starts at"));
  hiz.renamed_params = {{"max_iterations", std::string(kMaxSteps.name)}};
  hiz.needed = ssr_needed;
  reg.add(std::move(hiz));
}

}  // namespace fg::passes
