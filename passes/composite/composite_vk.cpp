// composite on Vulkan: one compute dispatch over the output, with the probe fallback when a
// probe is bound.
#include <cstring>
#include <memory>
#include <span>

#include "composite_shaders.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/scene/view_camera.hpp"
#include "framegraph/vk/check.hpp"
#include "framegraph/vk/compute.hpp"
#include "framegraph/vk/upload.hpp"
#include "passes/composite/composite_params.hpp"
#include "passes/vk_builtin.hpp"
#include "shaders/composite/composite_interface.h"

namespace fg::passes {
namespace {

using Kind = vk::ComputeBinding::Kind;
using namespace composite_params;

// Without a probe the shader and its bindings are today's; with one, composite_probe.comp.
struct Variant {
  std::span<const std::uint32_t> spirv;
  std::vector<vk::ComputeBinding> bindings;
};

Variant variant_of(vk::CreateContext& cc, const vk::ParityUniforms& probe_uniforms) {
  std::vector<vk::ComputeBinding> b = {{cc.input("color"), Kind::sampled},
                                       {cc.input("reflection"), Kind::sampled},
                                       {cc.input("normal"), Kind::sampled},
                                       {cc.input("albedo"), Kind::sampled},
                                       {cc.output("color"), Kind::storage_image}};
  const vk::SlotRef probe = cc.optional_input("probe"), out = cc.optional_output("reflection");
  if (!probe) {
    if (out)
      throw vk::Error("pass '" + cc.pass.name +
                      "' (composite): output 'reflection' is the reflection blended with "
                      "the probe; bind input 'probe' (with 'brdf_lut' and 'depth') or leave it unbound");
    return {shaders::composite::composite_comp(), std::move(b)};
  }
  const vk::SlotRef lut = cc.optional_input("brdf_lut"), depth = cc.optional_input("depth");
  if (!lut || !depth)
    throw vk::Error("pass '" + cc.pass.name + "' (composite): input 'probe' needs inputs 'brdf_lut' and 'depth' too");
  b.push_back({probe, Kind::sampled});
  b.push_back({lut, Kind::sampled});
  b.push_back({depth, Kind::sampled});
  b.push_back({{}, Kind::uniform_buffer, 0, {}, false, probe_uniforms.buffers()});
  b.push_back({out, Kind::storage_image, 0, cc.output("color")});  // unbound: not written
  return {shaders::composite::composite_probe_comp(), std::move(b)};
}

class Composite : public vk::ComputePass {
 public:
  Composite(vk::CreateContext& cc, std::unique_ptr<vk::ParityUniforms> uniforms, Variant v)
      : ComputePass(cc, v.spirv, std::move(v.bindings), sizeof(gpu::CompositePush), cc.output("color")),
        name_(cc.pass.name),
        uniforms_(std::move(uniforms)) {
    const auto fade = cc.params[kRoughnessFade];
    push_.params =
        glm::vec4(cc.params[kReflectionIntensity], static_cast<float>(fade[0]), static_cast<float>(fade[1]), 0.0f);
    if (const vk::SlotRef probe = cc.optional_input("probe")) {
      // The probe's position and box are the scene's, as probe.capture rendered it from.
      if (!cc.runtime)
        throw vk::Error("pass '" + name_ + "' (composite): input 'probe' needs the scene it was captured in; run it through fg run");
      has_probe_ = true;
      const scene::Probe pr = scene::default_probe(cc.runtime->scene);
      probe_.position = glm::vec4(pr.position, static_cast<float>(cc.image(probe).mips));
      probe_.box_min = glm::vec4(pr.box.min, 0.0f);
      probe_.box_max = glm::vec4(pr.box.max, 0.0f);
      probe_.flags.x = (pr.box.empty() ? 0 : gpu::kCompositeProbeBox) |
                       (cc.optional_output("reflection") ? gpu::kCompositeReflectionOut : 0);
      probe_.flags.y = cc.params[kProbeSteps];
    }
  }
  void fill_push(vk::RecordContext& rc, std::vector<std::uint8_t>& push) override {
    const View* view = rc.view();
    if (!view)
      throw vk::Error("pass '" + name_ + "': frame " + std::to_string(rc.frame.index) +
                      " has no view: draw a G-buffer before it, or set the engine's (GpuGraph::set_view)");
    gpu::CompositePush p = push_;
    const scene::ViewCamera cam = scene::view_camera(*view);
    p.inv_proj = glm::inverse(cam.proj_jittered);
    const Extent2D e = dispatch_extent(rc);
    p.size = glm::ivec4(static_cast<int>(e.width), static_cast<int>(e.height), 0, 0);
    std::memcpy(push.data(), &p, sizeof(p));
    if (has_probe_) {
      gpu::CompositeProbeUniforms u = probe_;
      u.inv_view = glm::inverse(cam.view);
      uniforms_->write(rc.frame.parity, &u, sizeof(u));
    }
  }

 private:
  std::string name_;
  std::unique_ptr<vk::ParityUniforms> uniforms_;
  bool has_probe_ = false;
  gpu::CompositePush push_{};
  gpu::CompositeProbeUniforms probe_{};
};

}  // namespace

void register_composite_vk(vk::PassLibrary& lib) {
  lib.add("composite", [](vk::CreateContext& cc) {
    auto uniforms = std::make_unique<vk::ParityUniforms>(cc.ctx, sizeof(gpu::CompositeProbeUniforms));
    Variant v = variant_of(cc, *uniforms);
    return std::make_unique<Composite>(cc, std::move(uniforms), std::move(v));
  });
}

}  // namespace fg::passes
