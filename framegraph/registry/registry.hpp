#pragma once
// The registry of pass types, and the step that turns a typed PassDecl into core accesses.

#include <memory>
#include <string>
#include <vector>

#include "framegraph/core/builder.hpp"
#include "framegraph/registry/pass_type.hpp"

namespace fg {

/// Pass types by name. Built-ins and plugins register the same way.
class Registry {
 public:
  /// Adds a type; returns false (and changes nothing) when the name is taken.
  bool add(PassType type);
  const PassType* find(const std::string& name) const;
  std::vector<std::string> names() const;
  const std::vector<PassType>& types() const { return types_; }

 private:
  std::vector<PassType> types_;
};

/// What is wrong with a pass type's schema, one line each; empty when it is well formed. The
/// rules every registered type follows, built-in or from a plugin: a name of letters, digits,
/// '.', '_' and '-'; a family and a doc; slot and param names unique and non-empty; an output
/// texture with a default format it accepts; params documented, with min <= max, a default of the
/// param's type inside its range or among its choices (unique, non-empty), and sweep values that
/// are valid values of the param.
std::vector<std::string> schema_problems(const PassType& type);

/// Why `to` cannot stand in for `from` in every graph where `from`'s slots are validly bound, one
/// line per problem; empty when it can. Slots only: params belong to each type, so a swap keeps
/// the graph's resources and bindings and replaces the pass's params. `to` must have every slot of
/// `from` with the same kind and history-ness, accept every format `from` accepts, and require
/// nothing that `from` leaves optional or lacks.
std::vector<std::string> replacement_problems(const PassType& from, const PassType& to);

/// The other registered types that can replace `type` (replacement_problems is empty), by name.
std::vector<std::string> replacements(const Registry& reg, const PassType& type);

/// Makes the pass named `pass` in `g` a pass of type `to`, as editing its `type:` in YAML would
/// when the types' slots differ: its accesses on slots `to` declares are kept and the rest are
/// dropped (a resource that only they used may then be culled). So are the params `to` declares,
/// except those left at the old type's default, which take `to`'s default instead (GpuGraph and
/// the loader fill it in). Whatever `to` requires and the pass does not bind is reported when the
/// graph is bound (bind_pass). False, naming what is missing, when `g` has no pass of that name
/// or `to` is not a type of `reg`.
bool swap_pass_type(GraphDesc& g, std::string_view pass, const Registry& reg, const std::string& to,
                    Diagnostics& diags);

/// A pass checked against its type, one way for every way a pass arrives (the YAML loader, a
/// graph built in C++ when a GpuGraph is made from it, a `--set` on the command line): its params
/// bound (bind_params: each known, converted to the param's type, in range; defaults for the
/// rest), its slots (each known and bound once, the required ones bound, history ones to
/// `@prev` unless `any_history`) and the type's own check across them. Returns the complete
/// params; every problem goes to `diags`. A graph built in C++ may hand a history slot an image
/// of its own (an engine's history, a test's input): GpuGraph binds with `any_history`.
std::map<std::string, ParamValue> bind_pass(const PassDecl& decl, const PassType& type, Diagnostics& diags,
                                            bool any_history = false);

/// Checks a typed pass against its schema (type, params, slots), fills in default params, declares
/// undeclared output resources from the slot defaults, and adds the pass to the builder. Reports
/// every problem; returns false if any was an error (the pass is then not added).
bool add_typed_pass(GraphBuilder& b, const Registry& reg, const PassDecl& decl, Diagnostics& diags);

/// Checks every typed pass's bound resources against its slots' formats and kinds. Run once the
/// whole graph is declared (resources may be declared after the passes that use them).
void check_slot_formats(const GraphDesc& g, const Registry& reg, Diagnostics& diags);

/// Checks every typed pass's bound textures against its slots' sizes (SlotSchema::resolution): a
/// pass's `same` slots all at the render size or all at the display size, `render` and `display`
/// slots at theirs. Fixed-extent textures suit every slot.
void check_slot_resolutions(const GraphDesc& g, const Registry& reg, Diagnostics& diags);

/// The size an undeclared or scratch texture of pass `p` bound to slot `s` follows: the slot's own,
/// or for a `same` slot the size of the first texture bound to another `same` slot of the pass.
Resolution slot_resolution(const GraphDesc& g, const PassType& type, const AccessList& reads, const SlotSchema& s);

/// For every output slot with a `layers_param`: the bound resource gets as many layers as the
/// pass's param says. A resource declared with one layer (the default) takes the param's value;
/// one declared with another count is an error naming both, unless `overwrite` (after a param was
/// changed on the command line).
void resolve_slot_layers(GraphDesc& g, const Registry& reg, Diagnostics& diags, bool overwrite = false);

/// The declaration a typed core pass came from, as far as it can be rebuilt (name, type, params,
/// slot bindings, location): for running a type's `check` on a graph built without the loader.
PassDecl decl_of(const PassDesc& p);

/// Gives every unbound scratch output slot of every typed pass a resource of its own, named
/// `<pass>.<slot>`, with the slot's format, extent, mips and layers (SlotSchema::scratch).
void bind_scratch_slots(GraphDesc& g, const Registry& reg);

/// The layer count a pass's output slot asks for (its layers_param's value), or 0 when the slot
/// leaves layers to the resource.
std::uint32_t slot_layers(const PassDesc& p, const SlotSchema& s, const PassType& type);

/// Converts a param value to the schema's type (an integer is a valid float, for instance), or
/// reports why it cannot. Returns nullopt on error.
std::optional<ParamValue> coerce_param(const ParamSchema& schema, const ParamValue& v, const std::string& pass,
                                       Diagnostics& diags);

/// A param value as written in text (a YAML scalar, a `--set` value): `true` or `false`, an
/// integer, a number, else the text itself (an enum's choice); `quoted` text is always the text.
/// coerce_param then makes it the param's type.
ParamValue param_from_text(std::string_view text, bool quoted = false);

/// A param value as text (`0.5`, `true`, `[1, 0, 0]`).
std::string param_to_string(const ParamValue& v);

}  // namespace fg
