// probe.capture, probe.prefilter and probe.brdf_lut: a reflection probe of the lit scene, its
// GGX-prefiltered mips and the split-sum lookup table, for composite's fallback where SSR misses.
#include "framegraph/registry/params.hpp"
#include "passes/builtin.hpp"
#include "passes/probe/probe_params.hpp"

namespace fg::passes {
namespace {

using namespace probe_params;

ParamSchema max_roughness_param() {
  return param_float(kMaxRoughness, 0.6, 0.0, 1.0,
                     "with no material smoother than this the pass is skipped (the composite's fade end)");
}

// Not needed where nothing is smooth enough to reflect: SSR is skipped there too.
std::optional<std::string> needed(const Params& p, const SceneFacts& f) {
  if (f.smoothest_roughness && *f.smoothest_roughness > p[kMaxRoughness]) return "nothing is smooth";
  return std::nullopt;
}

}  // namespace

void register_probe(Registry& reg) {
  PassType c;
  c.name = "probe.capture";
  c.family = "probe.capture";
  c.queue = Queue::graphics;
  c.doc = "Renders the lit scene into a cube map from the scene's first probe (or one at the centre of its bounds)";
  c.outputs = {out_texture("cube", Access::color, Format::rgba16f, kHdrFormats,
                           "the lit scene around the probe, linear HDR: declare it `cube: true` with a square extent "
                           "(the face size)")};
  c.params = {
      param_vec(kSunDirection, {-0.4, -1.0, -0.3}, -1.0, 1.0, "direction the light travels, world space"),
      param_vec(kSunColor, {1.0, 0.95, 0.9}, 0.0, 1e4, "linear RGB radiance scale of the light"),
      param_float(kSunIntensity, 3.0, 0.0, 1e5, "light intensity multiplier"),
      param_float(kAmbient, 0.3, 0.0, 1e4, "uniform ambient term"),
      param_bool(kMovingObjects, false, "draw objects that move too (left to SSR by default)"),
      param_float(kNear, 0.05, 1e-4, 10.0, "near plane of the faces, metres from the probe"),
      max_roughness_param(),
  };
  c.needed = needed;
  reg.add(std::move(c));

  PassType f;
  f.name = "probe.prefilter";
  f.family = "probe.prefilter";
  f.doc = "GGX-prefilters a cube map for roughness (split sum, N = V = R): mip m for roughness m / (mips - 1)";
  f.inputs = {in_texture("cube", kHdrFormats, "the captured cube map")};
  SlotSchema out = out_texture("prefiltered", Access::storage_write, Format::rgba16f, kHdrFormats,
                               "the prefiltered cube map: `cube: true`, the capture's extent, mips as wanted; mip 0 "
                               "is the mirror");
  f.outputs = {out};
  f.params = {
      quality_knob(param_int(kSamples, 64, 1, 4096, "GGX samples per texel of the rough mips"), {16, 32, 64, 128, 256}),
      max_roughness_param()};
  f.needed = needed;
  reg.add(std::move(f));

  PassType l;
  l.name = "probe.brdf_lut";
  l.family = "probe.brdf_lut";
  l.doc = "The split-sum lookup table: for cos(theta_v) (x) and roughness (y), the scale and bias of F0";
  l.outputs = {out_texture("lut", Access::storage_write, Format::rgba16f, kHdrFormats,
                           "scale in r, bias in g; declare a fixed extent (32x32 is plenty)")};
  l.params = {quality_knob(param_int(kSamples, 256, 1, 4096, "GGX samples per texel"), {64, 256, 1024}),
              max_roughness_param()};
  l.needed = needed;
  reg.add(std::move(l));
}

}  // namespace fg::passes
