#pragma once
// The built-in pass types' schemas, and the slot formats many of them share. Each family
// registers itself from its own folder (passes/<family>/CMakeLists.txt); register_builtins is
// generated from that list.

#include "framegraph/registry/registry.hpp"

namespace fg::passes {

/// Every built-in type's schema (generated: one call per family, in passes/CMakeLists.txt order).
void register_builtins(Registry& reg);
/// A registry holding every built-in type.
Registry builtin_registry();

/// Formats shared by many slots.
inline const std::vector<Format> kHdrFormats{Format::rgba16f, Format::rgba32f, Format::r11g11b10f};
inline const std::vector<Format> kDepthAttachmentFormats{Format::d32f, Format::d16, Format::d24s8, Format::d32fs8};
/// Depth a pass samples: a depth buffer, or an r32f image of one (view.convert's, from an
/// engine's depth in other conventions).
inline const std::vector<Format> kDepthFormats{Format::d32f, Format::d16, Format::d24s8, Format::d32fs8, Format::r32f};
inline const std::vector<Format> kMotionFormats{Format::rg16f, Format::rg32f, Format::rgba16f, Format::rgba32f};
inline const std::vector<Format> kNormalFormats{Format::rgba16f, Format::rgba32f, Format::rgb10a2};
inline const std::vector<Format> kAlbedoFormats{Format::rgba8, Format::rgba8_srgb, Format::rgba16f};

}  // namespace fg::passes
