#pragma once
// A pass type's schema: its slots and typed params. The schema is the single source for
// validation, `fg passes` and the docs.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framegraph/core/graph.hpp"
#include "framegraph/scene/thin_lens.hpp"

namespace fg {

enum class ParamType : std::uint8_t { boolean, integer, number, enumeration, vec2, vec3, vec4 };

/// "bool", "int", "float", "enum", "vec2", "vec3", "vec4".
std::string_view to_string(ParamType t);

/// What an enum param's key reads as: the value its implementation's EnumMap gives the choice
/// (the constant its shader tests for). Params::choice and Params::enum_index read the others.
struct Choice {};
/// What a vec2, vec3 or vec4 param's key reads as: std::array<double, N>.
template <std::size_t N>
struct Vec {};

/// A param's key: its name and, in its type, the C++ type it reads as: bool, int, float (a
/// "float" param read as a float, what shaders take), double (the same param at full precision),
/// Choice or Vec<N>. A family declares its keys once, in passes/<family>/<family>_params.hpp; its
/// schema is made from them (param_float(kBlend, ...)) and its implementation reads through them
/// (cc.params[kBlend]), so a misspelt param or one read as another type does not compile.
template <class T>
struct Param {
  std::string_view name;
};

/// One typed parameter with its default, range and doc.
struct ParamSchema {
  std::string name;
  ParamType type = ParamType::number;
  ParamValue default_value;
  std::optional<double> min;  ///< inclusive; for vectors, per component
  std::optional<double> max;
  std::vector<std::string> choices;  ///< enumerations
  std::string doc;                   ///< one line, with units
  /// A quality knob: the values a speed/accuracy sweep of this param tries, the cheap end first
  /// where there is one (quality_knob below). Empty: not a knob. `fg passes TYPE` lists them.
  std::vector<ParamValue> sweep;
};

/// One input or output slot.
/// Which of a graph's two sizes (Resolution) a slot's texture has. A fixed-extent texture (a
/// probe, a lookup table) suits every slot.
enum class SlotResolution : std::uint8_t {
  same,     ///< that of the pass's other `same` slots: a pass works at one size
  render,   ///< the render size (an upscaler's inputs)
  display,  ///< the display size (an upscaler's output and its history)
  any,      ///< either, independently of the others
};

struct SlotSchema {
  std::string name;
  SlotResolution resolution = SlotResolution::same;
  ResourceKind kind = ResourceKind::texture;
  Access access = Access::sampled;
  std::vector<Format> formats;  ///< accepted formats; empty: any
  bool optional = false;
  bool expects_prev = false;  ///< inputs: should be bound to last frame's value (`x@prev`)
  // Outputs only: what an undeclared resource bound here is created as.
  Format default_format = Format::undefined;
  float default_scale = 1.0f;      ///< of the output size, or of `extent_from`'s resource
  std::string extent_from;         ///< an input slot whose resource sets the extent
  std::uint32_t default_mips = 1;  ///< 0: full chain
  /// Outputs only: the resource has as many layers as this integer param of the pass (one layer
  /// per ray, say). resolve_slot_layers sets it; empty: layers are the resource's own business.
  std::string layers_param;
  std::uint32_t default_layers = 1;  ///< outputs: the layers an undeclared resource gets
  /// Outputs only: a transient the pass works in (intermediate images between its dispatches).
  /// A graph need not bind it: bind_scratch_slots gives each unbound one a resource of its own,
  /// `<pass>.<slot>`, so its memory is planned, aliased and synchronised like any other.
  bool scratch = false;
  /// Scratch only: the bool param that says whether the pass uses this slot at all (a median's
  /// output, say); when it is false no resource is bound, so no memory is planned for it.
  std::string scratch_when;
  std::string doc;
};

struct PassDecl;
class Params;

/// What the scene at hand offers, for deciding which passes a frame needs (model only what the
/// scene requires). Unknown facts are empty; a pass that needs a fact it lacks is needed.
struct SceneFacts {
  /// The lowest perceptual roughness of any material the scene draws.
  std::optional<double> smoothest_roughness;
};

/// What a type is to the code that renders ground truths and scores passes against them (fg run
/// --reference, fg bench, fg tune, framegraph/truth): it finds passes by role, never by type or
/// family name, so a plugin's type plays a role by declaring it. Slots are the type's own names;
/// empty: not that role.
struct PassRoles {
  /// Outputs: the scene's lit colour (what the references render), its depth and its normals.
  std::string scene_color;
  std::string scene_depth;
  std::string scene_normal;
  /// Output: the display-referred image a viewer shows (a tonemapper's).
  std::string display;
  /// An estimator of what a reference computes exactly (temporal anti-aliasing: supersampling;
  /// depth of field: the lens; the reflection composite: the mirror). A reference's graph takes
  /// the pass out: what read output `estimate_to` reads input `estimate_from` instead.
  std::string estimate_from;
  std::string estimate_to;
  /// Accumulates over frames (temporal anti-aliasing).
  bool temporal = false;
  /// A lens, from the pass's params: the lens reference renders through it.
  std::function<scene::ThinLens(const Params&)> lens;
  /// The reflection composite: the input of the reflection term, the input of the normals whose
  /// roughness fades it, and the vec2 param (roughness where the fade starts, where it ends).
  std::string reflection;
  /// Optional: an output slot that, when bound, holds the reflection term the pass used (its
  /// input blended with a fallback), premultiplied by confidence: what is scored instead.
  std::string reflection_out;
  std::string reflection_normal;
  std::string reflection_fade;
};

/// The roles in words, one each, with the slots they name (`display (color)`,
/// `estimator (color -> color)`); empty when the type plays none. `fg passes` prints them.
std::vector<std::string> role_names(const PassRoles& roles);

/// A pass type: name, slots, params, and optional extra checks across params and slots.
struct PassType {
  std::string name;    ///< registry key, e.g. `ssr.hiz`
  std::string family;  ///< swappable group, e.g. `ssr`
  std::string doc;
  Queue queue = Queue::compute;
  /// Its implementation renders a frame below the graph's largest render scale into the part of
  /// its render-size images that frame covers (RecordContext::extent), dispatching, sizing and
  /// sampling by it: a graph whose every pass on render-size images does can change its render
  /// scale between frames (GpuGraph::set_render_scale) without a rebuild.
  bool dynamic_resolution = false;
  std::vector<SlotSchema> inputs;
  std::vector<SlotSchema> outputs;
  std::vector<ParamSchema> params;
  /// Params this type once called otherwise, old name -> new: a graph naming the old one is
  /// refused with a hint naming the new (unknown_param_hint).
  std::vector<std::pair<std::string, std::string>> renamed_params;
  /// Checks that need more than one field (a method that needs an optional input, say).
  std::function<void(const PassDecl&, const PassType&, Diagnostics&)> check;
  /// Why a pass of this type is not needed with these params in this scene (it is then skipped,
  /// and so is everything only it needed: see skip_unneeded_passes); nullopt or no function:
  /// needed.
  std::function<std::optional<std::string>(const Params&, const SceneFacts&)> needed;
  PassRoles roles;

  const SlotSchema* input(const std::string& slot) const;
  const SlotSchema* output(const std::string& slot) const;
  const ParamSchema* param(const std::string& name) const;
};

/// What to tell a user who named param `name`, which `type` lacks: its new name when it was
/// renamed, else the declared params nearest to it.
std::string unknown_param_hint(const PassType& type, const std::string& name);

/// A slot bound to a resource (`depth`, or `depth@prev` / `depth@prevK`).
struct SlotBinding {
  std::string slot;
  std::string resource;
  std::uint8_t prev = 0;  ///< how many frames back (0: this frame's, 1: `@prev`, K: `@prevK`)
  SourceLoc loc;       ///< of the value
  SourceLoc slot_loc;  ///< of the key
};

/// A typed pass as the user declares it, before it becomes a core PassDesc.
struct PassDecl {
  std::string name;
  std::string type;
  std::map<std::string, ParamValue> params;
  std::map<std::string, SourceLoc> param_key_locs;
  std::vector<SlotBinding> inputs;
  std::vector<SlotBinding> outputs;
  SourceLoc loc;
  SourceLoc type_loc;

  /// The bound input, or nullptr.
  const SlotBinding* input(const std::string& slot) const;
  /// A param's value as a string (enumerations); empty when absent or not a string.
  std::string enum_param(const std::string& name) const;
  std::string enum_param(Param<Choice> key) const { return enum_param(std::string(key.name)); }
};

/// Builders for schemas, to keep pass registrations short and readable.
ParamSchema param_bool(std::string name, bool def, std::string doc);
ParamSchema param_int(std::string name, std::int64_t def, std::int64_t min, std::int64_t max, std::string doc);
ParamSchema param_float(std::string name, double def, double min, double max, std::string doc);
ParamSchema param_enum(std::string name, std::string def, std::vector<std::string> choices, std::string doc);
ParamSchema param_vec(std::string name, std::vector<double> def, double min, double max, std::string doc);
/// The same from a key, whose type must be the param's: a float param from a Param<float> or
/// Param<double>, an int from a Param<int>, and so on.
ParamSchema param_bool(Param<bool> key, bool def, std::string doc);
ParamSchema param_int(Param<int> key, std::int64_t def, std::int64_t min, std::int64_t max, std::string doc);
ParamSchema param_float(Param<float> key, double def, double min, double max, std::string doc);
ParamSchema param_float(Param<double> key, double def, double min, double max, std::string doc);
ParamSchema param_enum(Param<Choice> key, std::string def, std::vector<std::string> choices, std::string doc);
template <std::size_t N>
ParamSchema param_vec(Param<Vec<N>> key, const std::array<double, N>& def, double min, double max, std::string doc) {
  return param_vec(std::string(key.name), std::vector<double>(def.begin(), def.end()), min, max, std::move(doc));
}
/// `p` marked as a quality knob swept over `values`, each converted to p's type (integers for an
/// int param). A bool knob sweeps false and true and an enumeration its choices in order, when
/// `values` is empty.
ParamSchema quality_knob(ParamSchema p, std::vector<double> values = {});

SlotSchema in_texture(std::string name, std::vector<Format> formats, std::string doc, bool optional = false);
SlotSchema in_history(std::string name, std::vector<Format> formats, std::string doc, bool optional = false);
SlotSchema out_texture(std::string name, Access access, Format def, std::vector<Format> formats, std::string doc);
/// A scratch output (SlotSchema::scratch): a storage image of `format` at `scale` of the output
/// size (or of input `extent_from`'s resource), with `layers` layers.
SlotSchema scratch_texture(std::string name, Format format, float scale, std::uint32_t layers, std::string doc,
                           std::string extent_from = {});

}  // namespace fg
