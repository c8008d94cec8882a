// scene.gbuffer and scene.lighting: the passes that turn a scene into lit HDR colour.
#include "passes/builtin.hpp"
#include "passes/scene/scene_params.hpp"

namespace fg::passes {

void register_scene(Registry& reg) {
  using namespace scene_params;
  PassType g;
  g.name = "scene.gbuffer";
  g.dynamic_resolution = true;
  g.family = "scene";
  g.queue = Queue::graphics;
  g.doc = "Rasterises the scene: reverse-Z depth, view-space normal + roughness, base colour + metalness, motion";
  g.outputs = {
      out_texture("depth", Access::depth_write, Format::d32f, kDepthAttachmentFormats,
                  "reverse-Z depth (1 near, 0 far)"),
      out_texture("normal", Access::color, Format::rgba16f, kNormalFormats,
                  "view-space normal in xyz, perceptual roughness in w"),
      out_texture("albedo", Access::color, Format::rgba8, kAlbedoFormats, "base colour in rgb, metalness in a"),
      out_texture("motion", Access::color, Format::rg16f, kMotionFormats,
                  "screen motion to last frame in pixels, camera and object motion; a third channel gets the "
                  "surface's reverse-Z depth last frame"),
  };
  g.outputs.back().optional = true;  // motion: only temporal passes need it
  g.roles.scene_depth = "depth";
  g.roles.scene_normal = "normal";
  g.params = {
      param_bool(kJitter, true, "apply the camera's sub-pixel Halton(2,3) jitter (for TAA)"),
      param_int(kJitterPhases, 0, 0, 1024,
                "length of the Halton jitter sequence before it repeats; 0: 8 x (display / render size)^2, as FSR 2 "
                "does (8 at the display size)"),
      param_bool(kObjectMotion, true, "include object motion in the motion vectors (else camera only)"),
      param_float(kLodBias, 0.0, -4.0, 4.0,
                  "added to the mip level of every material texture, log2 texels: negative sharpens; below the "
                  "display size, log2(render width / display width) is added to it (textures as sharp as at the "
                  "display size, as FSR 2 asks)"),
  };
  reg.add(std::move(g));

  PassType l;
  l.name = "scene.lighting";
  l.dynamic_resolution = true;
  l.family = "lighting";
  l.doc = "A directional light and ambient over the G-buffer, into HDR colour";
  l.inputs = {
      in_texture("depth", kDepthFormats, "reverse-Z depth"),
      in_texture("normal", kNormalFormats, "view-space normal + roughness"),
      in_texture("albedo", kAlbedoFormats, "base colour + metalness"),
  };
  l.outputs = {out_texture("color", Access::storage_write, Format::rgba16f, kHdrFormats, "lit HDR colour, linear")};
  l.roles.scene_color = "color";
  l.params = {
      param_vec(kSunDirection, {-0.4, -1.0, -0.3}, -1.0, 1.0, "direction the light travels, world space"),
      param_vec(kSunColor, {1.0, 0.95, 0.9}, 0.0, 1e4, "linear RGB radiance scale of the light"),
      param_float(kSunIntensity, 3.0, 0.0, 1e5, "light intensity multiplier"),
      param_float(kAmbient, 0.3, 0.0, 1e4, "uniform ambient term"),
  };
  reg.add(std::move(l));
}

}  // namespace fg::passes
