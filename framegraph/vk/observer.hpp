#pragma once
// What the backend tells an observer while graphs are built and frames recorded: every program
// made (with what it was made from, so it can be made again on another device), every descriptor
// set written (with the bytes each binding shows), and, while a frame records, each pass, each
// bound program and each dispatch. The cost model's capture (framegraph/vk/cost_capture.hpp) is
// the observer; without one (the normal case) each hook is a null test.
//
// Creation-time hooks reach the observer through the Context (Context::set_observer); recording
// hooks through the thread recording a GpuGraph frame, which installs its context's observer for
// the frame (RecordingScope), so the compute helpers need no extra argument.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace fg::vk {

struct ProgramObjects;

/// A compute program as it can be made again: the shader's words (the normal variant), its
/// specialization constants, descriptor kinds (ComputeBinding::Kind, as ints) and push size.
struct ComputeRecipe {
  std::vector<std::uint32_t> spirv;
  std::vector<std::uint32_t> spec;
  std::vector<int> kinds;
  std::uint32_t push_bytes = 0;
  bool counting = false;  ///< this device's pipeline was made from the counting variant (set 1 bound per dispatch)
};

/// A graphics program as it can be made again on another device: its stages' words, for the
/// record, and a function that makes the whole program (layouts included) on `device` with the
/// pipeline `flags` added (the cost model asks for statistics).
struct GraphicsRecipe {
  std::vector<std::vector<std::uint32_t>> stages;
  std::function<ProgramObjects(VkDevice device, VkPipelineCreateFlags flags)> make;
};

/// One binding of a written descriptor set and the bytes it shows (every mip and layer of the
/// view; a buffer's size; 0 when unknown).
struct BoundBytes {
  std::uint32_t binding = 0;
  std::uint64_t bytes = 0;
  /// Storage images: the bytes of one texel through every layer of the view. A dispatch writes
  /// at most this much per invocation (a half-resolution pass writes a quarter of a full-size
  /// image); 0 for other bindings.
  std::uint64_t texel_column = 0;
};

/// A pass as the executor starts it: its name and type, and what its plan touches, whole
/// resources (every mip and layer) read and written, and the colour attachments it writes.
struct PassInfo {
  std::string name, type;
  std::uint64_t bytes_read = 0;
  std::uint64_t bytes_written = 0;
  std::uint32_t color_targets = 0;
};

class Observer {
 public:
  virtual ~Observer() = default;
  /// Whether programs should be made from their counting variants (shaders/common/cost.glsl).
  virtual bool counting() const = 0;
  virtual void compute_program(VkPipeline pipeline, VkPipelineLayout layout, const ComputeRecipe& recipe) = 0;
  virtual void graphics_program(VkPipeline pipeline, const GraphicsRecipe& recipe) = 0;
  virtual void descriptor_set(VkDescriptorSet set, std::vector<BoundBytes> bindings) = 0;

  virtual void frame_begin(VkCommandBuffer cmd, std::uint64_t frame) = 0;
  virtual void pass_begin(VkCommandBuffer cmd, const PassInfo& pass) = 0;
  virtual void pass_end(VkCommandBuffer cmd) = 0;
  virtual void frame_end(VkCommandBuffer cmd) = 0;
  /// A compute program and its set 0 were bound.
  virtual void bound(VkCommandBuffer cmd, VkPipeline pipeline, VkDescriptorSet set) = 0;
  /// A graphics program was bound (draws follow).
  virtual void bound_graphics(VkCommandBuffer cmd, VkPipeline pipeline) = 0;
  /// Just before vkCmdDispatch of the bound compute program.
  virtual void dispatch(VkCommandBuffer cmd, std::uint32_t x, std::uint32_t y, std::uint32_t z) = 0;
};

namespace detail {
/// The observer of the frame this thread records; nullptr outside one or without an observer.
Observer* recording_observer();
}  // namespace detail

/// Installs an observer for the recording hooks on this thread while it lives.
class RecordingScope {
 public:
  explicit RecordingScope(Observer* o);
  ~RecordingScope();
  RecordingScope(const RecordingScope&) = delete;
  RecordingScope& operator=(const RecordingScope&) = delete;

 private:
  Observer* previous_;
};

/// vkCmdDispatch, told to the recording observer first. Passes dispatch through this (or the
/// helpers in compute.hpp), never vkCmdDispatch itself, so the cost model sees every dispatch.
void dispatch(VkCommandBuffer cmd, std::uint32_t x, std::uint32_t y, std::uint32_t z);

}  // namespace fg::vk
