// libFuzzer target: YAML text -> load -> validate and compile -> every plan writer. Nothing may
// crash or throw; what the loader accepts every writer must print.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framegraph/core/plan.hpp"
#include "framegraph/yaml/loader.hpp"
#include "passes/builtin.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fg::Registry reg = fg::passes::builtin_registry();
  const std::string text(reinterpret_cast<const char*>(data), size);
  fg::Diagnostics d;
  fg::GraphDesc partial;
  const auto graph = fg::yaml::load_graph_string(text, "fuzz.yaml", reg, d, {}, &partial);
  const fg::CompiledGraph plan = fg::compile(graph ? *graph : partial, fg::CompileOptions{}, d);
  (void)d.format();
  if (!d.has_errors()) {
    (void)fg::to_text(plan);
    (void)fg::to_json(plan);
    (void)fg::to_dot(plan);
  }
  return 0;
}
