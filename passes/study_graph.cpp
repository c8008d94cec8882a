#include "passes/study_graph.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"

namespace fg::passes {

GraphDesc load_source_graph(std::string_view path, Extent2D size, Diagnostics& diags) {
  auto g = yaml::load_graph_file(std::string(FG_SOURCE_DIR) + "/" + std::string(path), builtin_registry(), diags);
  if (!g) return {};
  g->output_size = size;
  return std::move(*g);
}

GraphDesc load_study_graph(std::string_view file, Extent2D size, Diagnostics& diags) {
  return load_source_graph("graphs/studies/" + std::string(file), size, diags);
}

std::vector<std::string> study_graph_files(std::string_view prefix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FG_SOURCE_DIR) + "/graphs/studies", ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(prefix) && name.ends_with(".yaml")) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

PassDesc& study_pass(GraphDesc& g, std::string_view name) {
  const auto it = std::find_if(g.passes.begin(), g.passes.end(), [&](const PassDesc& p) { return p.name == name; });
  if (it == g.passes.end()) throw std::logic_error("the study graph has no pass '" + std::string(name) + "'");
  return *it;
}

void set_declared_param(PassDesc& pass, const Registry& reg, const std::string& param, ParamValue value) {
  const PassType* type = reg.find(pass.type);
  if (!type) return;
  if (std::any_of(type->params.begin(), type->params.end(), [&](const ParamSchema& s) { return s.name == param; }))
    pass.params[param] = std::move(value);
}

void unbind_slot(PassDesc& pass, std::string_view slot) {
  auto on_slot = [&](const PassAccess& a) { return a.slot == slot; };
  std::erase_if(pass.reads, on_slot);
  std::erase_if(pass.writes, on_slot);
}

void drop_output(GraphDesc& g, std::string_view resource) {
  const auto it = std::find(g.outputs.begin(), g.outputs.end(), resource);
  if (it == g.outputs.end()) return;
  const auto i = static_cast<std::size_t>(it - g.outputs.begin());
  g.outputs.erase(it);
  if (i < g.output_locs.size()) g.output_locs.erase(g.output_locs.begin() + static_cast<std::ptrdiff_t>(i));
}

}  // namespace fg::passes
