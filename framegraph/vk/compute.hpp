#pragma once
// Compute passes from one shader. ComputeProgram is the pipeline and its layouts; ComputeSets
// writes a pair of descriptor sets (one per frame parity) once, for a list of slot bindings;
// ComputePass puts them together as one dispatch of 8x8 groups over an image's extent, with a
// push-constant block filled per frame. Passes with several dispatches use the first two alone.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/observer.hpp"
#include "framegraph/vk/pass.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/spirv.hpp"

namespace fg::vk {

/// Specialization constants: constant_id i takes values[i] (32-bit ints, uints, floats or bools
/// as their bit patterns). Passes fold what they know at creation into the shader this way, so
/// the compiler removes the branches the pass's params rule out.
using SpecConstants = std::vector<std::uint32_t>;

/// One binding of the shader, in binding order: a slot and how it is bound.
struct ComputeBinding {
  enum class Kind {
    sampled,        ///< an input through a sampler (linear where the format filters, else nearest)
    storage_image,  ///< an image for imageLoad/imageStore, at `mip`
    storage_buffer,
    uniform_buffer,  ///< a pass-owned buffer (`owned`), not a slot
  };
  SlotRef slot;
  Kind kind = Kind::sampled;
  std::uint32_t mip = 0;  ///< storage images: which mip the view shows
  /// For an optional slot left unbound: the slot bound in its place (the shader is told through
  /// its push constants not to read it).
  SlotRef fallback;
  /// Images: bind the 2D_ARRAY view (sampler2DArray, image2DArray) whatever the layer count.
  bool array = false;
  /// Instead of a slot: a buffer the pass owns, one per frame parity (uniforms it writes per
  /// frame). Kind must be uniform_buffer or storage_buffer.
  std::array<VkBuffer, 2> owned{VK_NULL_HANDLE, VK_NULL_HANDLE};
};

/// A pass's layout disagrees with its shader's own declarations (a binding of another kind or
/// missing, a push-constant block larger than the pass pushes): found from the SPIR-V before any
/// Vulkan object is made, so the mistake is an error naming the shader, never a crash. The
/// message names the shader and the binding with both kinds; GpuGraph adds the pass.
class ShaderInterfaceError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Where `kinds` (binding i of kinds[i], set 0) and `push_bytes` disagree with what `shader`
/// declares, one line each; empty when they agree. A shader binding the layout lacks, a kind
/// other than the shader's, an array of descriptors, a set other than 0, a layout binding the
/// shader does not declare, and a push-constant block the pushed bytes do not cover are problems.
std::vector<std::string> interface_problems(const SpirvInfo& shader, const std::vector<ComputeBinding::Kind>& kinds,
                                            std::uint32_t push_bytes);

/// The shader's name for messages: its path under shaders/, or its source when it is a
/// hot-reloaded override; "the shader" when neither is known.
std::string shader_label(std::span<const std::uint32_t> spirv);

/// A compute pipeline with one descriptor set of `kinds` (binding i of kinds[i]) and a push
/// constant range of `push_bytes`. Its device objects come from the Context's ProgramCache: a
/// program made from the same SPIR-V, constants, kinds and push size before is not compiled again.
/// The constructor throws ShaderInterfaceError when `kinds` or `push_bytes` disagree with the
/// shader (interface_problems).
class ComputeProgram {
 public:
  ComputeProgram(Context& ctx, std::span<const std::uint32_t> spirv, const std::vector<ComputeBinding::Kind>& kinds,
                 std::uint32_t push_bytes, const SpecConstants& spec = {});
  VkPipeline pipeline() const { return objects_->pipeline.get(); }
  VkPipelineLayout layout() const { return objects_->layout.get(); }
  VkDescriptorSetLayout set_layout() const { return objects_->set_layouts.front().get(); }
  const std::vector<ComputeBinding::Kind>& kinds() const { return kinds_; }
  /// Whether the shader takes binding i as a layered image (sampler2DArray, image2DArray).
  bool arrayed(std::size_t i) const { return i < arrayed_.size() && arrayed_[i]; }
  /// Whether the shader takes binding i as a cube map (samplerCube).
  bool cube(std::size_t i) const { return i < cube_.size() && cube_[i]; }
  /// The shader's name for messages (shader_label).
  const std::string& shader() const { return shader_; }
  std::uint32_t push_bytes() const { return push_bytes_; }
  /// Binds the pipeline, `set` and, when the program has any, `push` (push_bytes long).
  void bind(VkCommandBuffer cmd, VkDescriptorSet set, const void* push) const;

 private:
  std::vector<ComputeBinding::Kind> kinds_;
  std::vector<bool> arrayed_;
  std::vector<bool> cube_;
  std::string shader_;
  std::uint32_t push_bytes_;
  std::shared_ptr<const ProgramObjects> objects_;
};

/// One descriptor set per frame phase (PassResources::phases; 2 unless the graph reads `@prev2` or
/// deeper) for `program`, written once from `bindings` (whose kinds must be the program's). Throws SlotError naming the
/// pass and slot when a binding has nothing bound and no fallback. A binding to a per-frame import
/// (GpuGraphOptions::per_frame_imports) gets a set for each image of its ring too, so a pass binding imports with rings
/// of 3 and 2 has 2 x 3 x 2 sets, and get() picks the one of this frame's images.
class ComputeSets {
 public:
  ComputeSets(const CreateContext& cc, const ComputeProgram& program, const std::vector<ComputeBinding>& bindings);
  /// The set of frame phase `phase` (FrameInfo::phase), for the images the per-frame imports are
  /// this frame.
  VkDescriptorSet get(int phase) const;

 private:
  Unique<VkSampler> linear_;
  Unique<VkSampler> nearest_;
  Unique<VkDescriptorPool> pool_;
  const PassResources* res_ = nullptr;
  std::vector<SlotRef> rings_;         // the per-frame imports bound, one each
  std::vector<std::uint32_t> sizes_;   // their ring sizes
  std::uint32_t phases_ = 2;
  std::vector<VkDescriptorSet> sets_;  // [phase + phases * (position 0 + size 0 * (position 1 + ...))]
};

/// Base for single-dispatch compute passes; subclasses fill push constants.
class ComputePass : public PassImpl {
 public:
  /// `extent` names the image whose extent (at `extent_mip`) sets the dispatch size; it must be
  /// bound.
  ComputePass(CreateContext& cc, std::span<const std::uint32_t> spirv, std::vector<ComputeBinding> bindings,
              std::uint32_t push_bytes, SlotRef extent, std::uint32_t extent_mip = 0, const SpecConstants& spec = {});
  void record(RecordContext& rc) override;

 protected:
  /// Fills `push` (sized to push_bytes) for this frame; the default leaves it zeroed.
  virtual void fill_push(RecordContext& rc, std::vector<std::uint8_t>& push);
  /// This frame's dispatch extent in texels: the part of the extent image the frame covers
  /// (RecordContext::extent, below the largest render scale a part of it) at extent_mip.
  Extent2D dispatch_extent(const RecordContext& rc) const;

 private:
  ComputeProgram program_;
  ComputeSets sets_;
  SlotRef extent_slot_;
  std::uint32_t extent_mip_ = 0;
  Extent2D group_{8, 8};
};

/// Groups of `group` that cover `e`.
inline void dispatch_groups(VkCommandBuffer cmd, Extent2D e, Extent2D group) {
  dispatch(cmd, (e.width + group.width - 1) / group.width, (e.height + group.height - 1) / group.height, 1);
}

/// Groups of 8x8 that cover `e`.
inline void dispatch_8x8(VkCommandBuffer cmd, Extent2D e) { dispatch(cmd, (e.width + 7) / 8, (e.height + 7) / 8, 1); }

/// The workgroup size a compute shader declares (its LocalSize execution mode); 8x8 when the
/// SPIR-V declares none. Dispatches use it, so a shader may change its group size alone.
Extent2D local_size(std::span<const std::uint32_t> spirv);

/// Specialization constants by id, as bit patterns.
using SpecById = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

/// A compute pipeline from SPIR-V (shared by passes that build their own layouts). `extra` sets
/// specialization constants by id beyond those `spec` sets by position.
Unique<VkPipeline> make_compute_pipeline(Context& ctx, std::span<const std::uint32_t> spirv, VkPipelineLayout layout,
                                         const SpecConstants& spec = {}, const SpecById& extra = {});
/// The same on any device, the constants by id, with `flags` (the cost model asks for statistics).
Unique<VkPipeline> make_compute_pipeline(VkDevice device, std::span<const std::uint32_t> spirv, VkPipelineLayout layout,
                                         const SpecById& spec, VkPipelineCreateFlags flags = 0);
/// A compute program's layouts on `device`: set 0 of `kinds` (binding i of kinds[i]), a set 1 of
/// one storage buffer when `counting_set` (the cost model's loop counts), and a push constant
/// range of `push_bytes`. The pipeline is left for the caller.
ProgramObjects make_compute_layouts(VkDevice device, const std::vector<ComputeBinding::Kind>& kinds, bool counting_set,
                                    std::uint32_t push_bytes);
/// A shader module; the caller destroys it.
Unique<VkShaderModule> make_shader_module(Context& ctx, std::span<const std::uint32_t> spirv);
/// The same on any device (the cost model makes programs again on a compiler-only device).
Unique<VkShaderModule> make_shader_module(VkDevice device, std::span<const std::uint32_t> spirv);
/// A compute-to-compute memory dependency inside a pass (one dispatch's storage writes made
/// visible to the next dispatch's reads).
void compute_barrier(VkCommandBuffer cmd);

}  // namespace fg::vk
