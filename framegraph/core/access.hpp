#pragma once
// Abstract accesses and the synchronisation state they imply. The names mirror Vulkan's
// synchronization2 model (layouts, pipeline stages, access flags) so the backend maps them one to
// one, but nothing here includes a Vulkan header.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fg {

/// How a pass touches a resource.
enum class Access : std::uint8_t {
  sampled,        ///< read through a sampler / texelFetch
  storage_read,   ///< storage image or buffer read
  storage_write,  ///< storage image or buffer write
  color,          ///< colour attachment write
  depth_read,     ///< depth attachment, test only
  depth_write,    ///< depth attachment, test and write
  transfer_src,
  transfer_dst,
  present,
};

/// Where a pass runs; decides which shader stage a sampled or storage access belongs to.
enum class Queue : std::uint8_t { graphics, compute, transfer };

/// Image layouts (buffers always use `none`).
enum class Layout : std::uint8_t {
  none,  ///< buffers: no layout
  undefined,
  general,
  color_attachment,
  depth_attachment,
  depth_read_only,
  shader_read_only,
  transfer_src,
  transfer_dst,
  present_src,
};

/// Pipeline stage bits (a subset of VkPipelineStageFlagBits2 with the same meaning).
enum Stage : std::uint32_t {
  kStageNone = 0,
  kStageVertexShader = 1u << 0,
  kStageFragmentShader = 1u << 1,
  kStageEarlyFragmentTests = 1u << 2,
  kStageLateFragmentTests = 1u << 3,
  kStageColorAttachmentOutput = 1u << 4,
  kStageComputeShader = 1u << 5,
  kStageTransfer = 1u << 6,
  kStageAllCommands = 1u << 7,
};
using StageMask = std::uint32_t;

/// Memory access bits (a subset of VkAccessFlagBits2 with the same meaning).
enum AccessBit : std::uint32_t {
  kAccessNone = 0,
  kAccessShaderSampledRead = 1u << 0,
  kAccessShaderStorageRead = 1u << 1,
  kAccessShaderStorageWrite = 1u << 2,
  kAccessColorAttachmentRead = 1u << 3,
  kAccessColorAttachmentWrite = 1u << 4,
  kAccessDepthStencilRead = 1u << 5,
  kAccessDepthStencilWrite = 1u << 6,
  kAccessTransferRead = 1u << 7,
  kAccessTransferWrite = 1u << 8,
  kAccessMemoryRead = 1u << 9,
  kAccessMemoryWrite = 1u << 10,
};
using AccessMask = std::uint32_t;

/// The full synchronisation state an access requires.
struct AccessState {
  Layout layout = Layout::undefined;
  StageMask stages = kStageNone;
  AccessMask access = kAccessNone;
};

// Inline: the compiler asks these for every access of every pass.

/// The state an access needs on an image (`is_image`) or a buffer, from a pass on `queue`.
inline AccessState access_state(Access a, Queue queue, bool is_image) {
  const StageMask shader = queue == Queue::graphics ? (kStageVertexShader | kStageFragmentShader) : kStageComputeShader;
  const Layout none = Layout::none;
  switch (a) {
    case Access::sampled:
      return {is_image ? Layout::shader_read_only : none, shader, kAccessShaderSampledRead};
    case Access::storage_read:
      return {is_image ? Layout::general : none, shader, kAccessShaderStorageRead};
    case Access::storage_write:
      return {is_image ? Layout::general : none, shader, kAccessShaderStorageWrite};
    case Access::color:
      return {Layout::color_attachment, kStageColorAttachmentOutput,
              kAccessColorAttachmentRead | kAccessColorAttachmentWrite};
    case Access::depth_read:
      return {Layout::depth_read_only, kStageEarlyFragmentTests | kStageLateFragmentTests, kAccessDepthStencilRead};
    case Access::depth_write:
      return {Layout::depth_attachment, kStageEarlyFragmentTests | kStageLateFragmentTests,
              kAccessDepthStencilRead | kAccessDepthStencilWrite};
    case Access::transfer_src:
      return {is_image ? Layout::transfer_src : none, kStageTransfer, kAccessTransferRead};
    case Access::transfer_dst:
      return {is_image ? Layout::transfer_dst : none, kStageTransfer, kAccessTransferWrite};
    case Access::present:
      // Presentation engine reads happen outside the pipeline; the semaphore orders them.
      return {Layout::present_src, kStageNone, kAccessNone};
  }
  return {};
}
/// True when the access writes memory.
inline bool is_write(Access a) {
  return a == Access::storage_write || a == Access::color || a == Access::depth_write || a == Access::transfer_dst;
}
/// True when only a depth format can take this access.
inline bool needs_depth_format(Access a) { return a == Access::depth_read || a == Access::depth_write; }
/// True when a depth format cannot take this access.
inline bool forbids_depth_format(Access a) {
  return a == Access::storage_read || a == Access::storage_write || a == Access::color;
}

std::string_view to_string(Access a);
std::string_view to_string(Queue q);
std::string_view to_string(Layout l);
std::optional<Access> parse_access(std::string_view s);
std::optional<Queue> parse_queue(std::string_view s);
std::optional<Layout> parse_layout(std::string_view s);
/// Every access name, for hints.
std::string access_names();
/// "fragment_shader|compute_shader"; "none" when empty.
std::string stage_names(StageMask m);
/// "shader_sampled_read|shader_storage_write"; "none" when empty.
std::string access_bit_names(AccessMask m);

}  // namespace fg
