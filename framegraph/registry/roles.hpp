#pragma once
// A graph's passes by the roles their types declare (PassRoles): which resource is the scene's
// lit colour, depth and normals, which pass has the lens, which is the reflection composite and
// which are estimators a reference replaces. The tools and the references ask this, so that no
// type or family name is written outside its family.

#include <optional>
#include <string>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/graph.hpp"
#include "framegraph/registry/registry.hpp"

namespace fg {

/// The resource pass `p` reads through input `slot` (its own frame's or `@prev`), or nullptr.
const PassAccess* read_slot(const PassDesc& p, const std::string& slot);
/// The resource pass `p` writes through output `slot`, or nullptr.
const PassAccess* write_slot(const PassDesc& p, const std::string& slot);

/// What the passes of one graph are, by role; each role's first pass in graph order.
struct GraphRoles {
  std::string scene_color;  ///< resources; empty: no pass plays the role
  std::string scene_depth;
  std::string scene_normal;
  std::string display;                  ///< the display-referred image (the last such pass's)
  const PassDesc* lens_pass = nullptr;  ///< the pass whose lens the lens reference takes
  const PassType* lens_type = nullptr;
  bool temporal = false;                      ///< some pass accumulates over frames
  const PassDesc* reflection_pass = nullptr;  ///< the reflection composite
  std::string reflection;                     ///< the resource of its reflection term
  std::string reflection_normal;              ///< the normals it fades by
  std::optional<double> fade_end;             ///< the roughness where its fade ends, when its params say
};

/// The roles of `g`'s passes, their types looked up in `reg` (unknown types play none).
GraphRoles graph_roles(const GraphDesc& g, const Registry& reg);

/// The lens of `roles.lens_pass`, its params completed by its schema's defaults; nullopt with
/// the problem in `diags` when the pass has none or its params do not bind.
std::optional<scene::ThinLens> graph_lens(const GraphRoles& roles, Diagnostics& diags);

/// Takes every estimator (PassRoles::estimate_from) out of `g`: what read its output reads its
/// input instead, `output` (the resource a caller scores) included. False with an error at the
/// pass when one reads its input as `@prev` or lacks a slot its role names. What rendered at the
/// render size then renders at the display size, as a reference does.
bool take_out_estimators(GraphDesc& g, const Registry& reg, std::string& output, Diagnostics& diags);

}  // namespace fg
