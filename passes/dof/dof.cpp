// dof.gather and dof.naive: depth of field. dof.gather is scatter-as-gather (Jimenez 2014) with
// a signed CoC, dilated tile maps, a presort into near and far layers with the spread term, a
// ring kernel, a median and a composite; dof.naive is the origin document's shader as written,
// with params that flip its choices one at a time, kept as the baseline its questions are
// answered against (README.md).
#include <sstream>

#include "framegraph/registry/params.hpp"
#include "passes/builtin.hpp"
#include "passes/dof/dof_lens.hpp"
#include "passes/dof/dof_params.hpp"

namespace fg::passes {
namespace {

using namespace dof_params;

std::vector<ParamSchema> lens_params() {
  return {
      param_float(kFocusDistance, 5.0, 0.01, 1000.0, "distance in focus, view-space metres"),
      param_float(kFNumber, 2.8, 0.5, 64.0, "the thin lens's f-number; 64 is a pinhole (no depth of field)"),
      param_float(kFocalLength, 50.0, 1.0, 1000.0, "focal length, millimetres"),
      param_float(kSensorWidth, 36.0, 1.0, 100.0, "sensor width, millimetres: the image's width on the sensor"),
      param_float(kMaxCoc, 16.0, 0.0, 64.0, "largest circle of confusion radius, pixels (0: none)"),
      param_float(kNear, 0.0, 0.0, 1e4,
                  "the projection's near plane, metres, for linear depth from reverse-Z; 0: the scene camera's planes"),
      param_float(kFar, 0.0, 0.0, 1e7, "the projection's far plane, metres, when near is set (0: infinitely far)"),
  };
}

// The lens must be able to focus where it is asked to, and the planes must be in order.
void check_lens(const PassDecl& d, const PassType& t, Diagnostics& diags) {
  const auto at = [&](Param<double> key) {
    const auto it = d.param_key_locs.find(std::string(key.name));
    return it != d.param_key_locs.end() ? it->second : d.loc;
  };
  try {
    const Params p(t, d.name, d.params);
    const ThinLens lens = thin_lens(p);
    if (!lens.valid()) {
      std::ostringstream o;
      o << "pass '" << d.name << "' focuses at " << lens.focus_m << " m, inside its focal length of "
        << lens.focal_m * 1000.0 << " mm: a thin lens cannot form that image";
      diags.error(at(kFocusDistance), o.str(), "set focus_distance beyond the focal length");
    }
    const double near = p[kNear], far = p[kFar];
    if (near > 0.0 && far > 0.0 && far <= near) {
      std::ostringstream o;
      o << "pass '" << d.name << "' has far " << far << " m, not beyond near " << near << " m";
      diags.error(at(kFar), o.str(), "set far beyond near, or 0 for an infinite far plane");
    }
  } catch (const SchemaError&) {
    // A param is missing or mistyped: bind_params has reported it.
  }
}

std::vector<SlotSchema> inputs() {
  return {in_texture("color", kHdrFormats, "HDR colour"), in_texture("depth", kDepthFormats, "reverse-Z depth")};
}

SlotSchema output() {
  return out_texture("color", Access::storage_write, Format::rgba16f, kHdrFormats, "HDR colour with depth of field");
}

SlotSchema guards() {
  SlotSchema s;
  s.name = "guards";
  s.kind = ResourceKind::buffer;
  s.access = Access::storage_write;
  s.optional = true;
  s.doc = "two uints: the pixels whose background, and whose foreground, weights summed to 0 this frame (a "
          "division that would be NaN, guarded); a buffer of 8 bytes";
  return s;
}

// Not needed with a pinhole lens: nothing blurs.
std::optional<std::string> dof_needed(const Params& p, const SceneFacts&) {
  if (p[kFNumber] < 64.0 && p[kMaxCoc] >= 0.5) return std::nullopt;
  std::ostringstream o;
  o << "a pinhole lens (f/" << p[kFNumber] << ", max_coc " << p[kMaxCoc]
    << " px): nothing blurs";
  return o.str();
}

// The lens reference is the ground truth of the blur: a reference's graph leaves the pass out and
// renders through its lens.
PassRoles dof_roles() {
  PassRoles r;
  r.estimate_from = r.estimate_to = "color";
  r.lens = thin_lens;
  return r;
}

}  // namespace

void register_dof(Registry& reg) {
  PassType g;
  g.name = "dof.gather";
  g.family = "dof";
  g.doc = "Scatter-as-gather depth of field: signed CoC, dilated tiles, presort with spread, ring gather, "
          "median, composite";
  g.inputs = inputs();
  g.outputs = {output(), guards(),
               scratch_texture("coc", Format::r16f, 1.0f, 1, "signed CoC, pixels", "color"),
               scratch_texture("tiles", Format::rg32f, 0.25f, 2, "per tile: max |CoC|, closest depth; dilated", "color"),
               scratch_texture("layers", Format::rgba16f, 1.0f, 2, "gathered near and far layers", "color"),
               scratch_texture("filtered", Format::rgba16f, 1.0f, 2, "the layers after the median", "color")};
  g.outputs.back().scratch_when = kMedian.name;
  g.params = lens_params();
  g.params.push_back(param_int(kTileSize, 16, 4, 64, "tile edge in pixels for max-CoC / closest depth"));
  g.params.push_back(quality_knob(param_int(kRings, 3, 1, 8, "sample rings of the gather kernel (8 r samples on ring r)"), {2, 3, 4, 5, 6}));
  g.params.push_back(param_enum(kSeparation, "signed_coc", {"signed_coc", "tile_depth"},
                                "near/far split: by the CoC's sign, or by depth against the tile's closest depth"));
  g.params.push_back(param_enum(kTileSampling, "point", {"point", "linear"},
                                "how the dilated tile map is read (point is conservative)"));
  g.params.push_back(param_bool(kSpread, true, "a sample counts only where its CoC reaches the pixel"));
  g.params.push_back(param_float(kAlphaScale, 1.0, 0.1, 4.0, "foreground alpha constant (the document's 2)"));
  g.params.push_back(param_float(kBackgroundRange, 2.5, 0.01, 100.0, "tile_depth separation range, metres"));
  g.params.push_back(param_bool(kBackgroundFill, true,
                                "behind a blurred near pixel, background samples count whatever their CoC "
                                "(stand-ins for the background it hides)"));
  g.params.push_back(quality_knob(param_bool(kMedian, true, "3x3 median of the gathered layers")));
  g.params.push_back(quality_knob(param_bool(kHalfResolution, false, "gather at half resolution, upsample in the composite"), {1, 0}));
  g.needed = dof_needed;
  g.check = check_lens;
  g.roles = dof_roles();
  reg.add(std::move(g));

  PassType n;
  n.name = "dof.naive";
  n.family = "dof";
  n.doc = "The origin document's gather shader as written (abs CoC, no spread, linear tiles), as a baseline";
  n.inputs = inputs();
  n.outputs = {output(), guards(),
               scratch_texture("coc", Format::r16f, 1.0f, 1, "signed CoC, pixels", "color"),
               scratch_texture("tiles", Format::rg32f, 0.25f, 2, "per tile: max |CoC|, closest depth; dilated", "color")};
  n.params = lens_params();
  n.params.push_back(quality_knob(param_int(kNumSamples, 5, 1, 16, "the document's NUM_SAMPLES: (2 n + 1)^2 samples"), {2, 3, 5, 8}));
  n.params.push_back(param_float(kCocSizeInPixels, 10.0, 1.0, 64.0, "the document's COC_SIZE_IN_PIXELS"));
  n.params.push_back(param_int(kTileSize, 20, 4, 64, "tile edge in pixels (the document's 20)"));
  n.params.push_back(param_enum(kTileSampling, "linear", {"linear", "point"}, "how the tile map is read"));
  n.params.push_back(param_float(kBackgroundRange, 2.5, 0.01, 100.0, "the document's BACKGROUND_RANGE, metres"));
  n.params.push_back(param_float(kAlphaScale, 2.0, 0.1, 4.0, "the constant of the foreground alpha (the document's 2)"));
  n.params.push_back(param_enum(kNormalization, "weight", {"weight", "sample_count"},
                                "each layer divided by its weight sum (as written) or by SAMPLE_COUNT"));
  n.params.push_back(param_enum(kCocSign, "abs", {"abs", "signed"},
                                "abs(coc) with DepthCmp2 (as written), or the CoC's sign sorting near from far"));
  n.params.push_back(param_bool(kSpread, false, "weight by whether a sample's CoC reaches the pixel (not written)"));
  n.params.push_back(param_bool(kDilateTiles, false, "read the 3x3-dilated tile map (not written)"));
  n.needed = dof_needed;
  n.check = check_lens;
  n.roles = dof_roles();
  reg.add(std::move(n));
}

}  // namespace fg::passes
