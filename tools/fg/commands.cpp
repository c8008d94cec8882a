#include "tools/fg/commands.hpp"

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdio>
#include <iostream>

#include "framegraph/core/plan.hpp"
#include "framegraph/scene/builtin_scenes.hpp"
#include "framegraph/scene/gltf_loader.hpp"
#include "framegraph/scene/runtime.hpp"
#include "framegraph/yaml/expect_rules.hpp"
#include "framegraph/yaml/loader.hpp"

namespace fg::cli {

bool size_option(const std::string& text, Extent2D& out, const char* example) {
  if (parse_size(text, out)) return true;
  std::cerr << "fg: --size takes WIDTHxHEIGHT, each 1.." << CompileOptions{}.max_extent << ", for example " << example
            << " (got '" << text << "')\n";
  return false;
}

bool load_runtime(const std::string& scene, const std::string& scene_root, const std::vector<std::string>& options,
                  const std::string& camera, scene::Runtime& rt, Diagnostics& diags, bool& usage) {
  const bool is_file = scene.ends_with(".gltf") || scene.ends_with(".glb");
  auto sc = is_file ? scene::load_gltf(scene, diags, {scene_root}) : scene::make_builtin_scene(scene, diags);
  if (!sc) return false;
  rt.scene = std::move(*sc);
  scene::SceneOptions so;
  for (const auto& o : options) usage = !scene::parse_scene_option(o, so, diags) || usage;
  if (!diags.has_errors()) scene::apply_scene_options(rt.scene, so, diags);
  const std::string cam = camera.empty() ? rt.scene.default_camera_path : camera;
  if (auto path = scene::camera_path(cam, rt.scene, diags)) rt.path = *path;
  return !diags.has_errors();
}

CompiledGraph load_and_compile(const std::string& path, const Registry& reg, const CompileOptions& opts,
                               Diagnostics& diags, std::optional<GraphDesc>* loaded) {
  GraphDesc partial;
  auto graph = yaml::load_graph_file(path, reg, diags, {}, &partial);
  CompiledGraph plan;
  // Compile even a graph with load errors, so one run reports cycles and undefined resources too.
  if (graph || !partial.passes.empty() || !partial.resources.empty())
    plan = compile(graph ? *graph : partial, opts, diags);
  if (loaded) *loaded = std::move(graph);
  return plan;
}

int run_plan(const PlanArgs& args, const Registry& reg) {
  CompileOptions opts;
  if (!args.size.empty()) {
    Extent2D e;
    if (!size_option(args.size, e, "1280x720")) return kExitUsage;
    opts.output_size = e;
  }
  opts.alias = !args.no_alias;
  if (args.max_heap_bytes > 0) opts.max_heap_bytes = args.max_heap_bytes;
  if (args.schedule == "memory") opts.schedule = Schedule::memory;
  if (args.schedule == "declaration") opts.schedule = Schedule::declaration;

  Diagnostics diags;
  const CompiledGraph plan = load_and_compile(args.graph, reg, opts, diags);
  std::cerr << diags.format();
  if (diags.has_errors()) {
    std::cerr << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  spdlog::info("{}: {} passes, {} live, {} physical resources", args.graph, plan.graph.passes.size(), plan.order.size(),
               plan.lifetimes.phys.size());
  if (!args.expect.empty()) {
    Diagnostics rule_diags;
    const auto rules = yaml::load_expect_rules_file(args.expect, rule_diags);
    if (!rules) {
      std::cerr << rule_diags.format() << args.expect << ": " << rule_diags.error_count() << " error(s)\n";
      return kExitInvalid;
    }
    Diagnostics failed;
    for (const auto& rule : *rules)
      if (const auto r = yaml::check_rule(plan, rule); !r)
        failed.error(rule.loc, "expected " + rule.text + ": " + r.message);
    std::cerr << failed.format();
    const std::size_t held = rules->size() - static_cast<std::size_t>(failed.error_count());
    std::cout << args.graph << ": " << held << " of " << rules->size() << " expectation(s) of " << args.expect
              << " hold\n";
    return failed.has_errors() ? kExitInvalid : kExitOk;
  }
  if (args.json)
    std::cout << to_json(plan);
  else if (args.dot)
    std::cout << to_dot(plan);
  else
    std::cout << to_text(plan);
  std::cout.flush();
  return std::cout ? kExitOk : kExitInvalid;
}

namespace {

std::string formats_text(const std::vector<Format>& fs) {
  if (fs.empty()) return "any";
  std::string s;
  for (auto f : fs) {
    if (!s.empty()) s += '|';
    s += to_string(f);
  }
  return s;
}

nlohmann::json slot_json(const SlotSchema& s, bool output) {
  nlohmann::json j{{"name", s.name},
                   {"kind", s.kind == ResourceKind::texture ? "texture" : "buffer"},
                   {"access", to_string(s.access)},
                   {"formats", nlohmann::json::array()},
                   {"optional", s.optional},
                   {"doc", s.doc}};
  for (auto f : s.formats) j["formats"].push_back(to_string(f));
  if (s.expects_prev) j["expects_prev"] = true;
  if (output) {
    j["default_format"] = to_string(s.default_format);
    j["default_scale"] = s.default_scale;
    if (!s.extent_from.empty()) j["extent_from"] = s.extent_from;
    j["default_mips"] = s.default_mips == 0 ? nlohmann::json("full") : nlohmann::json(s.default_mips);
  }
  return j;
}

nlohmann::json param_json(const ParamSchema& p) {
  nlohmann::json j{
      {"name", p.name}, {"type", to_string(p.type)}, {"default", param_to_string(p.default_value)}, {"doc", p.doc}};
  if (p.min) j["min"] = *p.min;
  if (p.max) j["max"] = *p.max;
  if (!p.choices.empty()) j["choices"] = p.choices;
  if (!p.sweep.empty()) {
    j["quality_knob"] = true;
    j["sweep"] = nlohmann::json::array();
    for (const auto& v : p.sweep) j["sweep"].push_back(param_to_string(v));
  }
  return j;
}

void print_type(const PassType& t, const Registry& reg) {
  std::cout << t.name << "  (" << t.family << ", " << to_string(t.queue) << ")\n  " << t.doc << "\n";
  const auto swaps = replacements(reg, t);
  if (!swaps.empty()) {
    std::cout << "  replaceable by:";
    for (const auto& n : swaps) std::cout << " " << n;
    std::cout << "  (same slots; set the type and its params)\n";
  }
  auto slots = [](const char* title, const std::vector<SlotSchema>& v) {
    if (v.empty()) return;
    std::cout << "  " << title << ":\n";
    for (const auto& s : v) {
      std::cout << "    " << s.name << (s.optional ? "?" : "") << (s.expects_prev ? " (@prev)" : "") << "  "
                << to_string(s.access) << "  " << formats_text(s.formats);
      if (s.default_format != Format::undefined) std::cout << "  default " << to_string(s.default_format);
      std::cout << "\n      " << s.doc << "\n";
    }
  };
  if (const auto roles = role_names(t.roles); !roles.empty()) {
    std::cout << "  roles:";
    for (std::size_t i = 0; i < roles.size(); ++i) std::cout << (i ? ", " : " ") << roles[i];
    std::cout << "\n";
  }
  slots("inputs", t.inputs);
  slots("outputs", t.outputs);
  if (!t.params.empty()) {
    std::cout << "  params:\n";
    for (const auto& p : t.params) {
      std::cout << "    " << p.name << "  " << to_string(p.type) << " = " << param_to_string(p.default_value);
      if (!p.choices.empty()) {
        std::cout << "  {";
        for (std::size_t i = 0; i < p.choices.size(); ++i) std::cout << (i ? ", " : "") << p.choices[i];
        std::cout << "}";
      } else if (p.min || p.max) {
        std::cout << "  [" << (p.min ? *p.min : 0) << ", " << (p.max ? *p.max : 0) << "]";
      }
      std::cout << "\n      " << p.doc << "\n";
      if (!p.sweep.empty()) {
        std::cout << "      quality knob, swept over:";
        for (std::size_t i = 0; i < p.sweep.size(); ++i) std::cout << (i ? ", " : " ") << param_to_string(p.sweep[i]);
        std::cout << "\n";
      }
    }
  }
}

}  // namespace

int run_passes(const PassesArgs& args, const Registry& reg) {
  std::vector<const PassType*> shown;
  if (!args.type.empty()) {
    const PassType* t = reg.find(args.type);
    if (!t) {
      std::cerr << "fg: unknown pass type '" << args.type << "'\n  hint: " << suggest(args.type, reg.names(), "types")
                << "\n";
      return kExitInvalid;
    }
    shown.push_back(t);
  } else {
    for (const auto& t : reg.types()) shown.push_back(&t);
  }
  if (args.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto* t : shown) {
      nlohmann::json j{{"name", t->name}, {"family", t->family}, {"doc", t->doc}, {"queue", to_string(t->queue)}};
      j["inputs"] = nlohmann::json::array();
      for (const auto& s : t->inputs) j["inputs"].push_back(slot_json(s, false));
      j["outputs"] = nlohmann::json::array();
      for (const auto& s : t->outputs) j["outputs"].push_back(slot_json(s, true));
      j["params"] = nlohmann::json::array();
      for (const auto& p : t->params) j["params"].push_back(param_json(p));
      j["replaceable_by"] = replacements(reg, *t);
      j["roles"] = role_names(t->roles);
      out.push_back(j);
    }
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kExitOk;
  }
  for (std::size_t i = 0; i < shown.size(); ++i) {
    if (i) std::cout << "\n";
    print_type(*shown[i], reg);
  }
  return kExitOk;
}

}  // namespace fg::cli
