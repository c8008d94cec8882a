// dof.gather and dof.naive on Vulkan. Each is a chain of dispatches inside one pass, with a
// compute-to-compute barrier between them; the images between dispatches are the pass's scratch
// slots (coc, tiles, layers, filtered), which the graph plans and aliases like any transient.
//   dof.gather: [clear guards] -> coc -> tiles -> dilate -> gather (full or half) -> [median] -> composite
//   dof.naive:  [clear guards] -> coc -> tiles -> dilate -> naive
// The uniform block (shaders/dof/dof_interface.h) carries the thin lens, the depth
// linearisation of the scene camera's planes (or the pass's near/far params) and the modes.
#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "dof_shaders.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/dof/dof_params.hpp"
#include "passes/dof/dof_uniforms.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/dof/dof_interface.h"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;

// The camera planes: the pass's near and far params, or, when near is 0, the scene camera's (the
// frame's view replaces them each frame; without a scene, the defaults stand until it does).
DepthPlanes depth_planes(const vk::CreateContext& cc) {
  const double near = cc.params[dof_params::kNear];
  if (near > 0.0) return {near, cc.params[dof_params::kFar]};
  if (const auto* rt = cc.runtime) return {rt->near, rt->far};
  return {};
}

// The depth linearisation of `planes` in the block's depth.xyz (depth.w is the tile size's inverse).
void set_depth_planes(gpu::DofUniforms& u, DepthPlanes planes) {
  const auto d = depth_coefficients(planes);
  u.depth = glm::vec4(static_cast<float>(d[0]), static_cast<float>(d[1]), static_cast<float>(d[2]), u.depth.w);
}

gpu::DofUniforms make_uniforms(const vk::CreateContext& cc, Extent2D full, bool naive) {
  try {
    return dof_uniforms(cc.params, full, depth_planes(cc), naive, cc.optional_output("guards").bound());
  } catch (const std::invalid_argument& e) {
    throw vk::Error("pass '" + cc.pass.name + "': " + e.what());
  }
}

// What both types share: the uniform block, the guard counters (the graph's buffer, or a pass-owned
// one nobody reads when `guards` is unbound), the CoC and tile dispatches, and the size checks.
class DofBase : public vk::PassImpl {
 protected:
  DofBase(vk::CreateContext& cc, bool naive)
      : name_(cc.pass.name),
        color_(cc.input("color")),
        depth_(cc.input("depth")),
        out_(cc.output("color")),
        guards_(cc.optional_output("guards")),
        coc_slot_(cc.output("coc")),
        tiles_slot_(cc.output("tiles")),
        uniforms_(cc.ctx, sizeof(gpu::DofUniforms)),
        clear_(cc.ctx, shaders::dof::dof_clear_guards_comp(), {Kind::storage_buffer}, 0),
        coc_(cc.ctx, shaders::dof::dof_coc_comp(), {Kind::uniform_buffer, Kind::sampled, Kind::storage_image}, 0),
        tiles_(cc.ctx, shaders::dof::dof_tiles_comp(),
               {Kind::uniform_buffer, Kind::sampled, Kind::storage_image, Kind::storage_image}, 0),
        dilate_(cc.ctx, shaders::dof::dof_dilate_comp(), {Kind::uniform_buffer, Kind::storage_image}, 0) {
    full_ = cc.image(out_).extent;
    check_extent(cc, color_, full_, 1, "the colour input");
    check_extent(cc, depth_, full_, 1, "the depth input");
    check_extent(cc, coc_slot_, full_, 1, "scratch 'coc'");
    tiles_n_ = dof_tile_count(full_, static_cast<std::uint32_t>(cc.params[dof_params::kTileSize]));
    check_extent(cc, tiles_slot_, tiles_n_, 2, "scratch 'tiles'", true);
    u_ = make_uniforms(cc, full_, naive);
    planes_from_view_ = !(cc.params[dof_params::kNear] > 0.0);
    if (!guards_) {
      for (auto& b : own_guards_) b = vk::HostBuffer(cc.ctx, 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    } else if (const vk::BoundBuffer* b = cc.res.buffer(guards_, 0); !b || b->size < 8) {
      throw vk::SlotError("pass '" + name_ + "': the guards buffer must hold 8 bytes (two uints)");
    }
    clear_sets_ = std::make_unique<vk::ComputeSets>(cc, clear_, std::vector<vk::ComputeBinding>{guards_binding()});
    coc_sets_ = std::make_unique<vk::ComputeSets>(
        cc, coc_, std::vector<vk::ComputeBinding>{ubo(), {depth_, Kind::sampled}, {coc_slot_, Kind::storage_image}});
    tiles_sets_ = std::make_unique<vk::ComputeSets>(
        cc, tiles_,
        std::vector<vk::ComputeBinding>{
            ubo(), {depth_, Kind::sampled}, {coc_slot_, Kind::storage_image}, {tiles_slot_, Kind::storage_image, 0, {}, true}});
    dilate_sets_ = std::make_unique<vk::ComputeSets>(
        cc, dilate_, std::vector<vk::ComputeBinding>{ubo(), {tiles_slot_, Kind::storage_image, 0, {}, true}});
  }

  vk::ComputeBinding ubo() const { return {{}, Kind::uniform_buffer, 0, {}, false, uniforms_.buffers()}; }
  vk::ComputeBinding guards_binding() const {
    if (guards_) return {guards_, Kind::storage_buffer};
    return {{}, Kind::storage_buffer, 0, {}, false, {own_guards_[0].get(), own_guards_[1].get()}};
  }

  void check_extent(const vk::CreateContext& cc, const vk::SlotRef& s, Extent2D at_least, std::uint32_t layers,
                    const char* what, bool larger_ok = false) const {
    const vk::BoundImage& img = cc.image(s);
    const bool size_ok = larger_ok ? img.extent.width >= at_least.width && img.extent.height >= at_least.height
                                   : img.extent == at_least;
    if (!size_ok || img.layers < layers)
      throw vk::SlotError("pass '" + name_ + "': " + what + " is " + std::to_string(img.extent.width) + "x" +
                          std::to_string(img.extent.height) + " with " + std::to_string(img.layers) +
                          " layer(s); it needs " + (larger_ok ? "at least " : "") + std::to_string(at_least.width) +
                          "x" + std::to_string(at_least.height) + " with " + std::to_string(layers));
  }

  // Clears the counters, then the CoC and its tiles, dilated.
  void record_tiles(vk::RecordContext& rc) {
    if (planes_from_view_) {
      const View* view = rc.view();
      if (!view)
        throw vk::Error("pass '" + name_ + "' has near 0 (the camera's planes) but frame " +
                        std::to_string(rc.frame.index) +
                        " has no view: draw a G-buffer before it, set the engine's (GpuGraph::set_view), or set its "
                        "near and far params to the projection's");
      set_depth_planes(u_, {view->near, view->far});
    }
    uniforms_.write(rc.frame.parity, &u_, sizeof(u_));
    if (guards_) {
      clear_.bind(rc.cmd, clear_sets_->get(rc.frame.phase), nullptr);
      vk::dispatch(rc.cmd, 1, 1, 1);
    }
    coc_.bind(rc.cmd, coc_sets_->get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, full_);
    vk::compute_barrier(rc.cmd);
    tiles_.bind(rc.cmd, tiles_sets_->get(rc.frame.phase), nullptr);
    vk::dispatch(rc.cmd, tiles_n_.width, tiles_n_.height, 1);  // a workgroup per tile
    vk::compute_barrier(rc.cmd);
    dilate_.bind(rc.cmd, dilate_sets_->get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, tiles_n_);
    vk::compute_barrier(rc.cmd);
  }

  std::string name_;
  vk::SlotRef color_, depth_, out_, guards_, coc_slot_, tiles_slot_;
  vk::ParityUniforms uniforms_;
  vk::HostBuffer own_guards_[2];
  vk::ComputeProgram clear_, coc_, tiles_, dilate_;
  std::unique_ptr<vk::ComputeSets> clear_sets_, coc_sets_, tiles_sets_, dilate_sets_;
  gpu::DofUniforms u_{};
  Extent2D full_{}, tiles_n_{};
  bool planes_from_view_ = false;  // near param 0: the planes are the frame view's
};

class DofGather : public DofBase {
 public:
  explicit DofGather(vk::CreateContext& cc)
      : DofBase(cc, false),
        layers_(cc.output("layers")),
        filtered_(cc.optional_output("filtered")),
        median_on_(cc.params[dof_params::kMedian]),
        gather_(cc.ctx, shaders::dof::dof_gather_comp(),
                {Kind::uniform_buffer, Kind::sampled, Kind::sampled, Kind::storage_image, Kind::storage_image,
                 Kind::storage_image, Kind::storage_buffer},
                0,
                // Its specialization constants: separation, tile sampling, flags (all fixed at creation).
                {static_cast<std::uint32_t>(u_.modes.x), static_cast<std::uint32_t>(u_.modes.y),
                 static_cast<std::uint32_t>(u_.modes.z)}),
        median_(cc.ctx, shaders::dof::dof_median_comp(), {Kind::uniform_buffer, Kind::storage_image, Kind::storage_image},
                0),
        composite_(cc.ctx, shaders::dof::dof_composite_comp(),
                   {Kind::uniform_buffer, Kind::sampled, Kind::storage_image, Kind::storage_image, Kind::storage_image},
                   0) {
    gathered_ = cc.params[dof_params::kHalfResolution]
                    ? Extent2D{std::max(1u, full_.width / 2), std::max(1u, full_.height / 2)}
                    : full_;
    check_extent(cc, layers_, gathered_, 2, "scratch 'layers'", true);
    if (median_on_) check_extent(cc, filtered_, gathered_, 2, "scratch 'filtered'", true);
    gather_sets_ = std::make_unique<vk::ComputeSets>(
        cc, gather_,
        std::vector<vk::ComputeBinding>{ubo(),
                                        {color_, Kind::sampled},
                                        {depth_, Kind::sampled},
                                        {coc_slot_, Kind::storage_image},
                                        {tiles_slot_, Kind::storage_image, 0, {}, true},
                                        {layers_, Kind::storage_image, 0, {}, true},
                                        guards_binding()});
    if (median_on_)
      median_sets_ = std::make_unique<vk::ComputeSets>(
          cc, median_,
          std::vector<vk::ComputeBinding>{
              ubo(), {layers_, Kind::storage_image, 0, {}, true}, {filtered_, Kind::storage_image, 0, {}, true}});
    composite_sets_ = std::make_unique<vk::ComputeSets>(
        cc, composite_,
        std::vector<vk::ComputeBinding>{ubo(),
                                        {color_, Kind::sampled},
                                        {coc_slot_, Kind::storage_image},
                                        {median_on_ ? filtered_ : layers_, Kind::storage_image, 0, {}, true},
                                        {out_, Kind::storage_image}});
  }

  void record(vk::RecordContext& rc) override {
    record_tiles(rc);
    gather_.bind(rc.cmd, gather_sets_->get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, gathered_);
    vk::compute_barrier(rc.cmd);
    if (median_on_) {
      median_.bind(rc.cmd, median_sets_->get(rc.frame.phase), nullptr);
      vk::dispatch_8x8(rc.cmd, gathered_);
      vk::compute_barrier(rc.cmd);
    }
    composite_.bind(rc.cmd, composite_sets_->get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, full_);
  }

 private:
  vk::SlotRef layers_, filtered_;
  bool median_on_;
  Extent2D gathered_{};
  vk::ComputeProgram gather_, median_, composite_;
  std::unique_ptr<vk::ComputeSets> gather_sets_, median_sets_, composite_sets_;
};

class DofNaive : public DofBase {
 public:
  explicit DofNaive(vk::CreateContext& cc)
      : DofBase(cc, true),
        naive_(cc.ctx, shaders::dof::dof_naive_comp(),
               {Kind::uniform_buffer, Kind::sampled, Kind::sampled, Kind::storage_image, Kind::storage_image,
                Kind::storage_image, Kind::storage_buffer},
               0),
        sets_(cc, naive_,
              {ubo(),
               {color_, Kind::sampled},
               {depth_, Kind::sampled},
               {coc_slot_, Kind::storage_image},
               {tiles_slot_, Kind::storage_image, 0, {}, true},
               {out_, Kind::storage_image},
               guards_binding()}) {}

  void record(vk::RecordContext& rc) override {
    record_tiles(rc);
    naive_.bind(rc.cmd, sets_.get(rc.frame.phase), nullptr);
    vk::dispatch_8x8(rc.cmd, full_);
  }

 private:
  vk::ComputeProgram naive_;
  vk::ComputeSets sets_;
};

const EnumMap::Values kTileSamplingValues = {{"point", gpu::kDofTilePoint}, {"linear", gpu::kDofTileLinear}};

}  // namespace

void register_dof_vk(vk::PassLibrary& lib) {
  lib.add("dof.gather", [](vk::CreateContext& cc) { return std::make_unique<DofGather>(cc); },
          {{dof_params::kSeparation, {{"signed_coc", gpu::kDofSignedCoc}, {"tile_depth", gpu::kDofTileDepth}}},
           {dof_params::kTileSampling, kTileSamplingValues}});
  lib.add("dof.naive", [](vk::CreateContext& cc) { return std::make_unique<DofNaive>(cc); },
          {{dof_params::kTileSampling, kTileSamplingValues},
           {dof_params::kNormalization, {{"weight", gpu::kDofByWeight}, {"sample_count", gpu::kDofBySampleCount}}},
           {dof_params::kCocSign, {{"abs", gpu::kDofAbsCoc}, {"signed", gpu::kDofSigned}}}});
}

}  // namespace fg::passes
