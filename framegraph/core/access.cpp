#include "framegraph/core/access.hpp"

#include <array>
#include <utility>

namespace fg {
namespace {

constexpr std::array<std::string_view, 9> kAccessNames{"sampled",      "storage_read", "storage_write",
                                                       "color",        "depth_read",   "depth_write",
                                                       "transfer_src", "transfer_dst", "present"};
constexpr std::array<std::string_view, 3> kQueueNames{"graphics", "compute", "transfer"};
constexpr std::array<std::string_view, 10> kLayoutNames{"none",
                                                        "undefined",
                                                        "general",
                                                        "color_attachment",
                                                        "depth_attachment",
                                                        "depth_read_only",
                                                        "shader_read_only",
                                                        "transfer_src",
                                                        "transfer_dst",
                                                        "present_src"};

template <std::size_t N>
std::string join_bits(std::uint32_t m, const std::array<std::pair<std::uint32_t, std::string_view>, N>& names) {
  if (m == 0) return "none";
  std::string s;
  for (const auto& [bit, name] : names) {
    if (m & bit) {
      if (!s.empty()) s += '|';
      s += name;
    }
  }
  return s;
}

}  // namespace

std::string_view to_string(Access a) { return kAccessNames[static_cast<std::size_t>(a)]; }
std::string_view to_string(Queue q) { return kQueueNames[static_cast<std::size_t>(q)]; }
std::string_view to_string(Layout l) { return kLayoutNames[static_cast<std::size_t>(l)]; }

std::optional<Access> parse_access(std::string_view s) {
  for (std::size_t i = 0; i < kAccessNames.size(); ++i)
    if (kAccessNames[i] == s) return static_cast<Access>(i);
  return std::nullopt;
}
std::optional<Queue> parse_queue(std::string_view s) {
  for (std::size_t i = 0; i < kQueueNames.size(); ++i)
    if (kQueueNames[i] == s) return static_cast<Queue>(i);
  return std::nullopt;
}
std::optional<Layout> parse_layout(std::string_view s) {
  for (std::size_t i = 0; i < kLayoutNames.size(); ++i)
    if (kLayoutNames[i] == s) return static_cast<Layout>(i);
  return std::nullopt;
}

std::string access_names() {
  std::string s;
  for (auto n : kAccessNames) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

std::string stage_names(StageMask m) {
  static constexpr std::array<std::pair<std::uint32_t, std::string_view>, 8> kNames{{
      {kStageVertexShader, "vertex_shader"},
      {kStageFragmentShader, "fragment_shader"},
      {kStageEarlyFragmentTests, "early_fragment_tests"},
      {kStageLateFragmentTests, "late_fragment_tests"},
      {kStageColorAttachmentOutput, "color_attachment_output"},
      {kStageComputeShader, "compute_shader"},
      {kStageTransfer, "transfer"},
      {kStageAllCommands, "all_commands"},
  }};
  return join_bits(m, kNames);
}

std::string access_bit_names(AccessMask m) {
  static constexpr std::array<std::pair<std::uint32_t, std::string_view>, 11> kNames{{
      {kAccessShaderSampledRead, "shader_sampled_read"},
      {kAccessShaderStorageRead, "shader_storage_read"},
      {kAccessShaderStorageWrite, "shader_storage_write"},
      {kAccessColorAttachmentRead, "color_attachment_read"},
      {kAccessColorAttachmentWrite, "color_attachment_write"},
      {kAccessDepthStencilRead, "depth_stencil_read"},
      {kAccessDepthStencilWrite, "depth_stencil_write"},
      {kAccessTransferRead, "transfer_read"},
      {kAccessTransferWrite, "transfer_write"},
      {kAccessMemoryRead, "memory_read"},
      {kAccessMemoryWrite, "memory_write"},
  }};
  return join_bits(m, kNames);
}

}  // namespace fg
