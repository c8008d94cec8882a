#include "framegraph/vk/pass.hpp"

#include <algorithm>

namespace fg::vk {

namespace {

std::string slot_names(const std::vector<SlotSchema>& slots) {
  std::string s;
  for (const auto& x : slots) s += (s.empty() ? "" : ", ") + x.name;
  return s.empty() ? "none" : s;
}

// " at FILE:LINE": where in an implementation a slot was asked for, from the source tree's top
// folder on (passes/..., tests/...) when the path has one. Empty when the compiler gave the
// default argument's own place (clang before 16 does), which would mislead.
std::string code_location(const std::source_location& at) {
  const std::string file = at.file_name();
  if (file.ends_with("framegraph/vk/pass.hpp")) return {};
  std::size_t from = std::string::npos;
  for (const char* top : {"/passes/", "/tests/", "/tools/", "/framegraph/"}) from = std::min(from, file.find(top));
  return " at " + (from == std::string::npos ? file : file.substr(from + 1)) + ":" + std::to_string(at.line());
}

}  // namespace

SlotRef CreateContext::resolve(std::string_view slot, Side side, bool required, const std::source_location& at) const {
  const bool in = side == Side::input;
  const auto& declared = in ? type.inputs : type.outputs;
  const char* dir = in ? "input" : "output";
  const std::string who = "pass '" + pass.name + "' (" + type.name + ")";
  const SlotSchema* s = in ? type.input(std::string(slot)) : type.output(std::string(slot));
  if (!s)
    throw SlotError(who + " asks for " + dir + " slot '" + std::string(slot) + "'" + code_location(at) +
                    ", which its type does not declare (" + dir + "s: " + slot_names(declared) + ")");
  const auto& bound = in ? slots.inputs : slots.outputs;
  const auto it = bound.find(slot);
  SlotRef ref{std::string(slot), side, it == bound.end() ? -1 : it->second};
  if (!ref.bound() && required)
    throw SlotError(who + " needs " + dir + " slot '" + std::string(slot) + "'" + code_location(at) +
                    ", but nothing is bound to it" +
                    (s->optional ? " (the slot is optional: read it with optional_" + std::string(dir) + ")" : ""));
  return ref;
}

SlotRef CreateContext::input(std::string_view slot, std::source_location at) const {
  return resolve(slot, Side::input, true, at);
}
SlotRef CreateContext::optional_input(std::string_view slot, std::source_location at) const {
  return resolve(slot, Side::input, false, at);
}
SlotRef CreateContext::output(std::string_view slot, std::source_location at) const {
  return resolve(slot, Side::output, true, at);
}
SlotRef CreateContext::optional_output(std::string_view slot, std::source_location at) const {
  return resolve(slot, Side::output, false, at);
}

const BoundImage& CreateContext::image(const SlotRef& slot) const {
  const BoundImage* img = res.image(slot, 0);
  if (!img)
    throw SlotError("pass '" + pass.name + "' (" + type.name + "): slot '" + slot.name + "' " +
                    (slot.bound() ? "is not a texture" : "is not bound"));
  return *img;
}

void PassLibrary::add(const std::string& type, PassFactory create, std::vector<EnumMap> enums) {
  const PassType* t = schemas_.find(type);
  if (!t) throw RegistrationError("an implementation is registered for type '" + type + "', which has no schema");
  if (impls_.count(type)) throw RegistrationError("type '" + type + "' is implemented twice");
  const auto problems = enum_map_problems(*t, enums);
  if (!problems.empty()) {
    std::string text;
    for (const auto& p : problems) text += (text.empty() ? "" : "; ") + p;
    throw RegistrationError("the implementation of " + text);
  }
  impls_[type] = {std::move(create), std::move(enums)};
}

const PassLibrary::Implementation* PassLibrary::find(const std::string& type) const {
  auto it = impls_.find(type);
  return it == impls_.end() ? nullptr : &it->second;
}

std::vector<std::string> PassLibrary::implemented() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : impls_) out.push_back(k);
  return out;
}

}  // namespace fg::vk
