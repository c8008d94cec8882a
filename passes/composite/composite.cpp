// composite: adds the resolved reflection onto the lit colour.
#include "passes/builtin.hpp"
#include "passes/composite/composite_params.hpp"

namespace fg::passes {

void register_composite(Registry& reg) {
  using namespace composite_params;
  PassType t;
  t.name = "composite";
  t.family = "composite";
  t.dynamic_resolution = true;
  t.doc =
      "Adds reflections to lit colour, weighted by Schlick Fresnel from the material and faded by roughness; "
      "where SSR is not confident, a probe's (optional) reflection fills in";
  t.inputs = {in_texture("color", kHdrFormats, "lit HDR colour"),
              in_texture("reflection", kHdrFormats, "reflection, premultiplied by confidence (alpha)"),
              in_texture("normal", kNormalFormats, "view-space normal + roughness"),
              in_texture("albedo", kAlbedoFormats, "base colour + metalness"),
              // The fallback where SSR is not confident: a probe's prefiltered cube map, read
              // along the reflected ray (box-projected where the scene boxes the probe).
              in_texture("probe", kHdrFormats, "prefiltered probe cube map (mip m: roughness m / (mips - 1))", true),
              in_texture("brdf_lut", kHdrFormats, "split-sum table (scale, bias of F0) for the probe term", true),
              in_texture("depth", kDepthFormats, "reverse-Z depth: the surface's world position for the probe", true)};
  t.outputs = {out_texture("color", Access::storage_write, Format::rgba16f, kHdrFormats, "HDR colour with reflections"),
               out_texture("reflection", Access::storage_write, Format::rgba16f, kHdrFormats,
                           "with a probe: the reflection blended with the probe, premultiplied by its confidence")};
  t.outputs.back().optional = true;
  t.params = {param_float(kReflectionIntensity, 1.0, 0.0, 4.0, "scale of the reflection term"),
              param_vec(kRoughnessFade, {0.4, 0.6}, 0.0, 1.0,
                        "roughness where the reflection starts to fade, and where it is gone"),
              param_int(kProbeSteps, 16, 0, 256,
                        "with a probe: steps marched through its distances before the lookup (0: box projection "
                        "alone)")};
  // The mirror reference is the ground truth of the reflection term: its graph leaves this out.
  t.roles.estimate_from = t.roles.estimate_to = "color";
  t.roles.reflection = "reflection";
  t.roles.reflection_out = "reflection";
  t.roles.reflection_normal = "normal";
  t.roles.reflection_fade = kRoughnessFade.name;
  reg.add(std::move(t));
}

}  // namespace fg::passes
