// taa: temporal anti-aliasing on graph-owned history.
#include "passes/builtin.hpp"
#include "passes/taa/taa_params.hpp"

namespace fg::passes {

namespace {

// Both TAA types take the same slots, so either can replace the other in a graph.
std::vector<SlotSchema> taa_inputs() {
  return {
      in_texture("color", kHdrFormats, "this frame's jittered HDR colour"),
      in_history("history", kHdrFormats, "last frame's TAA output (taa_out@prev)"),
      in_texture("depth", kDepthFormats, "reverse-Z depth, for closest-depth motion dilation", true),
      in_texture("motion", kMotionFormats, "motion in pixels; without it the camera is taken as static", true),
      in_history("depth_history", kDepthFormats,
                 "last frame's depth (depth@prev): rejects disoccluded history; exact when motion has a "
                 "third channel holding last frame's depth",
                 true),
  };
}

std::vector<SlotSchema> taa_outputs() {
  return {out_texture("color", Access::storage_write, Format::rgba16f, kHdrFormats, "anti-aliased HDR colour")};
}

ParamSchema disocclusion_param() {
  return param_float(taa_params::kDisocclusion, 0.01, 0.0, 1.0,
                     "with depth_history: relative depth tolerance; history is disoccluded when the surface's "
                     "depth last frame lies outside the range of last frame's 3x3 depths around it by more");
}

// Supersampling is the ground truth of what TAA accumulates: a reference's graph leaves it out.
PassRoles taa_roles() {
  PassRoles r;
  r.estimate_from = r.estimate_to = "color";
  r.temporal = true;
  return r;
}

}  // namespace

void register_taa(Registry& reg) {
  using namespace taa_params;
  PassType t;
  t.name = "taa";
  t.family = "taa";
  t.doc = "Temporal anti-aliasing: reprojected history, neighbourhood rectification in YCoCg";
  t.inputs = taa_inputs();
  t.outputs = taa_outputs();
  t.params = {
      quality_knob(param_enum(kHistoryFilter, "catmull_rom", {"bilinear", "catmull_rom"}, "history sampling filter")),
      quality_knob(param_enum(kRectification, "variance_clip", {"none", "aabb_clamp", "aabb_clip", "variance_clip"},
                 "how history is constrained to the current neighbourhood")),
      quality_knob(param_float(kVarianceGamma, 3.0, 0.25, 4.0,
                  "variance box half-width in standard deviations (wide: at rest the converged history is kept; "
                  "1.25 is the usual tighter box)"), {1.25, 2.0, 3.0}),
      quality_knob(param_float(kBlend, 0.1, 0.01, 1.0, "weight of the current frame"), {0.05, 0.1, 0.2}),
      quality_knob(param_float(kHistorySharpness, 1.0, 0.0, 1.0,
                  "with catmull_rom: 0 is Catmull-Rom; up to 1, a sharper cubic (Keys' a from -0.5 to -1) "
                  "against the blur that resampling history every frame accumulates under motion"), {0.0, 0.5, 1.0}),
      quality_knob(param_enum(kReconstruction, "unjitter", {"centre", "unjitter"},
                 "this frame's sample: its texel as drawn (jittered), or, as far as history moved, this frame "
                 "resampled by Catmull-Rom at the pixel's unjittered centre")),
      quality_knob(param_float(kMotionBlend, 0.5, 0.0, 1.0,
                  "the current frame's weight where resampling blurs history most (half-texel offsets), rising "
                  "from `blend` where history lands on texel centres (at rest); at or below `blend`: off"), {0.0, 0.3, 0.5, 0.7}),
      param_bool(kLumaWeighting, true, "weight samples by 1/(1+luma) against HDR fireflies"),
      param_bool(kDilateMotion, true, "take motion from the closest depth in 3x3"),
      disocclusion_param(),
  };
  t.roles = taa_roles();
  reg.add(std::move(t));

  PassType f;
  f.name = "taa.fast";
  f.family = "taa";
  f.doc = "Cheap temporal anti-aliasing: 5-texel cross, bilinear history, clamp, feedback by luminance difference";
  f.inputs = taa_inputs();
  f.outputs = taa_outputs();
  f.params = {
      quality_knob(param_float(kFeedbackMin, 0.88, 0.0, 0.99, "history weight where history and this frame differ most"), {0.8, 0.88, 0.94}),
      quality_knob(param_float(kFeedbackMax, 0.97, 0.0, 0.99, "history weight where they agree"), {0.94, 0.97, 0.99}),
      param_bool(kLumaWeighting, true, "weight samples by 1/(1+luma) against HDR fireflies"),
      param_bool(kDilateMotion, true, "take motion from the closest depth in the 5-texel cross"),
      disocclusion_param(),
  };
  f.roles = taa_roles();
  reg.add(std::move(f));

  // The upscaler reads this frame at the render size and writes the display size: its slots say
  // so, and a graph that binds them otherwise is refused at the binding.
  PassType u;
  u.name = "taa.upscale";
  u.dynamic_resolution = true;
  u.family = "upscale";
  u.doc = "Temporal upscaling: this frame's jittered render-size samples accumulated, weighted by their distance to "
          "each display pixel, into display-size history (reprojected by depth-dilated motion, rectified in YCoCg)";
  auto render = [](SlotSchema s) {
    s.resolution = SlotResolution::render;
    return s;
  };
  auto display = [](SlotSchema s) {
    s.resolution = SlotResolution::display;
    return s;
  };
  u.inputs = {
      render(in_texture("color", kHdrFormats, "this frame's jittered HDR colour, render size")),
      display(in_history("history", kHdrFormats, "last frame's output, display size (taa_out@prev); alpha holds its weight")),
      render(in_texture("depth", kDepthFormats, "reverse-Z depth, render size: closest-depth motion dilation", true)),
      render(in_texture("motion", kMotionFormats, "motion in render pixels; without it the camera is taken as static", true)),
      render(in_history("depth_history", kDepthFormats, "last frame's depth (depth@prev), render size: rejects disoccluded history", true)),
      render(in_history("color_history", kHdrFormats,
                        "last frame's colour (color@prev), render size: its samples gathered again where they lie this "
                        "frame, unblurred by history's resampling",
                        true)),
      render(in_history("color_history2", kHdrFormats,
                        "the frame before last's colour (color@prev2), render size: its samples gathered too, with "
                        "color_history and motion_history",
                        true)),
      render(in_history("motion_history", kMotionFormats,
                        "last frame's motion (motion@prev), render size: where the frame before last's samples lie",
                        true)),
      render(in_history("color_history3", kHdrFormats,
                        "the colour three frames back (color@prev3), render size: its samples gathered too, with "
                        "color_history2, motion_history and motion_history2",
                        true)),
      render(in_history("motion_history2", kMotionFormats,
                        "the frame before last's motion (motion@prev2), render size: where the samples three frames "
                        "back lie",
                        true)),
  };
  SlotSchema depth_out = display(out_texture("depth", Access::storage_write, Format::r32f, {Format::r32f},
                                             "the depth of the render sample nearest each display pixel, for passes "
                                             "after the upscaler that need depth at the display size (depth of field)"));
  depth_out.optional = true;
  u.outputs = {display(out_texture("color", Access::storage_write, Format::rgba16f, {Format::rgba16f, Format::rgba32f},
                                   "upscaled HDR colour, display size; alpha: the weight accumulated")),
               depth_out};
  u.params = {
      quality_knob(param_enum(kKernel, "gaussian", {"gaussian", "lanczos2", "box"},
                              "this frame's estimate at a display pixel: a Gaussian of the samples' distance in display "
                              "pixels, or Lanczos 2 in render pixels")),
      quality_knob(param_float(kSigma, 0.3, 0.2, 1.5,
                               "the Gaussian's standard deviation in display pixels; it also weighs how much each "
                               "frame's samples count against history"), {0.35, 0.45, 0.6}),
      quality_knob(param_enum(kRectification, "aabb_clamp", {"none", "aabb_clamp", "aabb_clip", "variance_clip"},
                              "how history is constrained to this frame's 3x3 render texels (a box of fewer, wider "
                              "samples than at the display size: clamping keeps converged detail that clips lose)")),
      quality_knob(param_float(kVarianceGamma, 3.0, 0.25, 4.0, "variance box half-width in standard deviations"),
                   {1.5, 2.0, 3.0}),
      quality_knob(param_float(kBlend, 0.1, 0.01, 1.0,
                               "this frame's share once history is full where the pixel moves half a display pixel or "
                               "more a frame (history keeps at most 1 / blend - 1 samples' weight, as TAA at the "
                               "display size does)"), {0.05, 0.1, 0.2}),
      quality_knob(param_enum(kHistoryFilter, "lanczos3", {"lanczos3", "cubic"},
                              "how history is resampled where it moves: Lanczos 3 over 6x6 display pixels, or the "
                              "cubic of `history_sharpness` over 4x4 without corners; either held within the 2x2 "
                              "pixels around")),
      quality_knob(param_float(kHistorySharpness, 0.5, 0.0, 1.0,
                               "with history_filter: cubic, 0 is Catmull-Rom; up to 1, a sharper cubic"), {0.0, 0.5, 1.0}),
      quality_knob(param_float(kMotionBlend, 0.5, 0.0, 1.0,
                               "this frame's share where resampling blurs history most (half-pixel offsets), rising "
                               "from `blend` where history lands on pixel centres; at or below `blend`: off"),
                   {0.3, 0.5, 0.7}),
      quality_knob(param_float(kMotionBox, 2.5, 0.0, 4.0,
                               "with aabb_clamp, where history moves it is also held within this many standard "
                               "deviations of the render samples nearest the pixel (inside the 3x3 box); 0: off"),
                   {0.0, 2.0, 2.5, 3.0}),
      quality_knob(param_float(kEdgeBox, 1.5, 0.0, 4.0,
                               "with motion_box, where history moves across a depth edge (the 3x3 render texels' "
                               "depths differ by more than 3 %) the width of that box instead, in standard deviations; "
                               "0: motion_box's there too"),
                   {0.0, 1.0, 1.5}),
      quality_knob(param_float(kPreviousWeight, 1.0, 0.0, 2.0,
                               "with `color_history` bound, how much last frame's render samples count, gathered where "
                               "they lie this frame (moved by the pixel's motion, held to the box history is): a "
                               "frame's samples that no resampling has blurred; 0: off"),
                   {0.0, 1.0, 1.5}),
      quality_knob(param_float(kBeforeLastWeight, 0.5, 0.0, 2.0,
                               "with `color_history2` and `motion_history` bound as well, how much the frame before "
                               "last's render samples count, gathered where they lie this frame; 0: off"),
                   {0.0, 0.5, 1.0}),
      quality_knob(param_float(kThirdBackWeight, 0.5, 0.0, 2.0,
                               "with `color_history3` and `motion_history2` bound as well, how much the render samples "
                               "of three frames back count, gathered where they lie this frame; 0: off"),
                   {0.0, 0.5, 1.0}),
      quality_knob(param_float(kStillBlend, 0.05, 0.01, 1.0,
                               "this frame's share once history is full where the pixel does not move (history keeps "
                               "at most 1 / still_blend - 1 samples' weight there), nearing `blend` as the motion "
                               "nears half a display pixel a frame"),
                   {0.03, 0.05, 0.1}),
      param_bool(kLumaWeighting, true, "weight samples by 1/(1+luma) against HDR fireflies"),
      param_bool(kDilateMotion, true, "take motion from the closest depth in the 3x3 render texels"),
      disocclusion_param(),
  };
  u.roles = taa_roles();
  reg.add(std::move(u));
}

}  // namespace fg::passes
