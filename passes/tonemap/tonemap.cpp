// tonemap: HDR to display-referred sRGB.
#include "passes/builtin.hpp"
#include "passes/tonemap/tonemap_params.hpp"

namespace fg::passes {

void register_tonemap(Registry& reg) {
  using namespace tonemap_params;
  PassType t;
  t.name = "tonemap";
  t.family = "tonemap";
  t.doc = "Exposure and a tone curve from HDR to 8-bit sRGB";
  t.inputs = {in_texture("color", kHdrFormats, "HDR colour, linear")};
  t.outputs = {out_texture("color", Access::storage_write, Format::rgba8, {Format::rgba8, Format::rgba16f},
                           "display colour, sRGB-encoded by the shader")};
  t.params = {
      param_enum(kOperator, "aces", {"aces", "reinhard", "hable", "clamp"}, "tone curve"),
      param_float(kExposure, 0.0, -16.0, 16.0, "exposure adjustment in EV stops"),
  };
  t.roles.display = "color";
  reg.add(std::move(t));
}

}  // namespace fg::passes
