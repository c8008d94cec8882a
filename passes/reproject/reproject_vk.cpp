// reflect.reproject on Vulkan: one dispatch per frame. The matrices come from this frame's view
// (its cameras this frame and last frame), in a uniform buffer per frame parity; shaders/reproject/reproject_interface.h is the block both sides see.
#include <glm/glm.hpp>

#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/reproject/reproject_params.hpp"
#include "passes/vk_builtin.hpp"
#include "reproject_shaders.hpp"
#include "shaders/reproject/reproject_interface.h"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace reproject_params;

class Reproject : public vk::PassImpl {
 public:
  explicit Reproject(vk::CreateContext& cc)
      : name_(cc.pass.name),
        history_(cc.input("history")),
        depth_history_(cc.optional_input("depth_history")),
        uniforms_(cc.ctx, sizeof(gpu::ReprojectUniforms)),
        program_(cc.ctx, shaders::reproject::reproject_comp(),
                 {Kind::sampled, Kind::sampled, Kind::sampled, Kind::sampled, Kind::sampled, Kind::sampled,
                  Kind::sampled, Kind::storage_image, Kind::storage_image, Kind::uniform_buffer},
                 0, spec(cc)),
        sets_(cc, program_,
              {{cc.input("hit"), Kind::sampled, 0, {}, true},
               {cc.input("color"), Kind::sampled},
               {cc.input("depth"), Kind::sampled},
               {cc.input("normal"), Kind::sampled},
               {cc.input("motion"), Kind::sampled},
               {history_, Kind::sampled},
               {depth_history_, Kind::sampled, 0, cc.input("depth")},
               {cc.output("reflection"), Kind::storage_image},
               {cc.optional_output("vector"), Kind::storage_image, 0, cc.output("reflection")},
               {{}, Kind::uniform_buffer, 0, {}, false, uniforms_.buffers()}}) {
    out_ = cc.output("reflection");
    const Extent2D extent = cc.image(out_).extent;
    group_ = vk::local_size(shaders::reproject::reproject_comp());
    const Extent2D hit = cc.image(cc.input("hit")).extent;
    if (!(hit == extent))
      throw vk::Error("pass '" + name_ + "': the hits are " + std::to_string(hit.width) + "x" +
                      std::to_string(hit.height) + ", the reflection " + std::to_string(extent.width) + "x" +
                      std::to_string(extent.height));
    u_.params = glm::vec4(cc.params[kBlend], cc.params[kVarianceGamma], cc.params[kParallaxK], 0);
    u_.modes = glm::ivec4(cc.params[kMethod], cc.params[kClamp], cc.params[kRayVectors],
                          cc.optional_output("vector") ? gpu::kReprojectWriteVector : 0);
  }

  // The shader's specialization constants: method, clamp, ray_vectors, whether the vector
  // output is bound.
  static vk::SpecConstants spec(vk::CreateContext& cc) {
    return {static_cast<std::uint32_t>(cc.params[kMethod]), static_cast<std::uint32_t>(cc.params[kClamp]),
            static_cast<std::uint32_t>(cc.params[kRayVectors]), cc.optional_output("vector") ? 1u : 0u};
  }

  void record(vk::RecordContext& rc) override {
    const View* view = rc.view();
    if (!view)
      throw vk::Error("pass '" + name_ + "': frame " + std::to_string(rc.frame.index) +
                      " has no view: draw a G-buffer before it, or set the engine's (GpuGraph::set_view)");
    const scene::ViewCamera cur = scene::view_camera(*view), prev = scene::view_camera(*view, true);
    gpu::ReprojectUniforms u = u_;
    // The part of the images this frame covers: every size and clamp of the shader is this one.
    // Last frame's reflection and depth share it whenever they are valid (history_valid: a copy
    // written at another render scale is not).
    const Extent2D extent = rc.extent(out_);
    u.size = glm::vec4(static_cast<float>(extent.width), static_cast<float>(extent.height),
                       1.0f / static_cast<float>(extent.width), 1.0f / static_cast<float>(extent.height));
    u.inv_view_proj = glm::inverse(cur.view_proj_jittered);
    u.prev_view_proj = prev.view_proj;
    u.prev_inv_view_proj = glm::inverse(prev.view_proj);
    u.view = cur.view;
    u.eye = glm::vec4(cur.eye, 1.0f);
    u.prev_eye = glm::vec4(prev.eye, 1.0f);
    u.jitter = glm::vec4(cur.jitter_px, prev.jitter_px);
    if (rc.res.history_valid(history_, rc.frame)) u.modes.w |= gpu::kReprojectHistoryValid;
    if (rc.res.history_valid(depth_history_, rc.frame)) u.modes.w |= gpu::kReprojectDepthHistoryValid;
    uniforms_.write(rc.frame.parity, &u, sizeof(u));
    program_.bind(rc.cmd, sets_.get(rc.frame.phase), nullptr);
    vk::dispatch_groups(rc.cmd, extent, group_);
  }

 private:
  std::string name_;
  vk::SlotRef history_, depth_history_;
  vk::ParityUniforms uniforms_;
  vk::ComputeProgram program_;
  vk::ComputeSets sets_;
  gpu::ReprojectUniforms u_{};
  vk::SlotRef out_;
  Extent2D group_{};  // the shader's workgroup size
};

}  // namespace

void register_reproject_vk(vk::PassLibrary& lib) {
  lib.add("reflect.reproject", [](vk::CreateContext& cc) { return std::make_unique<Reproject>(cc); },
          {{kMethod,
            {{"surface", gpu::kReprojectSurface},
             {"depth_history", gpu::kReprojectDepthHistory},
             {"candidates", gpu::kReprojectCandidates},
             {"parallax_candidates", gpu::kReprojectParallaxCandidates}}},
           {kClamp, {{"none", gpu::kClampNone}, {"aabb", gpu::kClampAabb}, {"variance", gpu::kClampVariance}}},
           {kRayVectors, {{"average", gpu::kRayVectorsAverage}, {"first", gpu::kRayVectorsFirst}}}});
}

}  // namespace fg::passes
