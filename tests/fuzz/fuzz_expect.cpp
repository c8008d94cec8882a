// libFuzzer target: an expectations file (`fg plan --expect`) -> load_expect_rules_string -> every
// rule it accepts checked against a fixed plan. Nothing may crash or throw, and no rule may hold
// vacuously: one that holds names only passes the graph declares and resources the plan keeps.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "framegraph/core/builder.hpp"
#include "framegraph/yaml/expect_rules.hpp"

namespace {

// gbuffer -> lighting -> temporal (on history) -> tonemap, a culled debug view, and a cached
// probe that tonemap reads, written by a conditional pass.
fg::CompiledGraph small_plan() {
  fg::GraphBuilder b({64, 36});
  b.texture("gbuffer", fg::Format::rgba16f);
  b.texture("lit", fg::Format::rgba16f);
  b.texture("debug", fg::Format::rgba8);
  b.texture("taa", fg::Format::rgba16f).history();
  b.texture("ldr", fg::Format::rgba8);
  b.texture("probe", fg::Format::rgba16f).extent(8, 8).cached();
  b.pass("gbuffer").write("gbuffer");
  b.pass("lighting").read("gbuffer").write("lit");
  b.pass("debug_view").read("gbuffer").write("debug");
  b.pass("temporal").read("lit").read_prev("taa").write("taa");
  b.pass("probe_capture").write("probe");
  b.pass("tonemap").read("taa").read("gbuffer").read("probe").write("ldr");
  b.output("ldr");
  fg::Diagnostics d;
  auto plan = fg::compile(std::move(b).build(), {}, d);
  if (d.has_errors()) std::abort();
  return plan;
}

// Which arguments of a rule name passes (the others name resources).
bool names_a_pass(const std::string& kind, std::size_t arg) {
  if (kind == "runs_before" || kind == "culled" || kind == "live" || kind == "conditional" || kind == "every_frame")
    return true;
  return kind == "no_barrier_between" && arg < 2;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fg::CompiledGraph plan = small_plan();
  const std::string text(reinterpret_cast<const char*>(data), size);
  fg::Diagnostics d;
  const auto rules = fg::yaml::load_expect_rules_string(text, "fuzz.expect.yaml", d);
  (void)d.format();
  if (!rules) return 0;
  if (rules->empty()) std::abort();  // an empty list checks nothing: the loader refuses it
  for (const auto& rule : *rules) {
    const auto r = fg::yaml::check_rule(plan, rule);
    if (!r) {
      if (r.message.empty()) std::abort();  // a failure always says why
      continue;
    }
    for (std::size_t i = 0; i < rule.args.size(); ++i) {
      const bool known =
          names_a_pass(rule.kind, i) ? plan.pass_index(rule.args[i]) >= 0 : plan.physical_index(rule.args[i]) >= 0;
      if (!known) std::abort();  // it held naming what the plan lacks
    }
    if (rule.args.size() >= 2 && rule.args[0] == rule.args[1]) std::abort();
  }
  return 0;
}
