// ssr.linear and ssr.hiz: screen-space reflection rays. Both write hit UV and confidence, so either
// can feed reflect.reproject.
#include "passes/builtin.hpp"

namespace fg::passes {
namespace {

std::vector<ParamSchema> common_params() {
  return {
      param_int("rays_per_pixel", 1, 1, 16, "rays traced per pixel (results averaged)"),
      param_float("thickness", 0.1, 0.001, 10.0, "depth a surface is assumed to have, view-space metres"),
      param_float("max_roughness", 0.6, 0.0, 1.0, "rougher surfaces get no ray"),
      param_float("max_distance", 50.0, 0.1, 1000.0, "longest ray, view-space metres"),
      param_bool("jitter", true, "jitter ray start and direction per frame (for temporal accumulation)"),
      param_float("edge_fade", 0.1, 0.0, 0.5, "fraction of the screen over which hits near its border fade out"),
  };
}

SlotSchema hit_output() {
  return out_texture("hit", Access::storage_write, Format::rgba16f, {Format::rgba16f, Format::rgba32f},
                     "hit UV in xy, confidence in z (0 = miss), ray length in view-space metres in w");
}

}  // namespace

void register_ssr(Registry& reg) {
  PassType lin;
  lin.name = "ssr.linear";
  lin.family = "ssr";
  lin.doc = "Screen-space reflections by linear ray marching in screen space";
  lin.inputs = {in_texture("depth", kDepthFormats, "reverse-Z depth"),
                in_texture("normal", kNormalFormats, "view-space normal + roughness")};
  lin.outputs = {hit_output()};
  lin.params = common_params();
  lin.params.push_back(param_int("max_steps", 64, 1, 1024, "march steps per ray"));
  lin.params.push_back(param_float("stride", 1.0, 0.1, 64.0, "pixels advanced per step"));
  reg.add(std::move(lin));

  PassType hiz;
  hiz.name = "ssr.hiz";
  hiz.family = "ssr";
  hiz.doc = "Screen-space reflections traced through the Hi-Z depth pyramid";
  hiz.inputs = {in_texture("depth", kDepthFormats, "reverse-Z depth"),
                in_texture("normal", kNormalFormats, "view-space normal + roughness"),
                in_texture("hiz", {Format::r32f, Format::rg32f, Format::r16f}, "depth pyramid from hiz.build")};
  hiz.outputs = {hit_output()};
  hiz.params = common_params();
  hiz.params.push_back(param_int("max_iterations", 64, 1, 512, "traversal steps per ray"));
  hiz.params.push_back(param_int("start_level", 0, 0, 15, "pyramid level the traversal starts at"));
  reg.add(std::move(hiz));
}

}  // namespace fg::passes
