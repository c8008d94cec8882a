// `fg bench`: the speed/accuracy trade of swept params on the user's graph and scene, each
// combination timed (measured in interleaved rounds, or modelled) and scored against the ground
// truths; resumable.
#include <algorithm>
#include <iostream>
#include <set>

#include "framegraph/yaml/loader.hpp"
#include "tools/fg/bench_driver.hpp"
#include "tools/fg/commands.hpp"
#include "tools/fg/sweep.hpp"

namespace fg::cli {

int run_bench(const BenchArgs& args, const Registry& reg, int argc, char** argv) {
  Diagnostics diags;
  // The sweeps are checked against the graph before any device work or any file is written.
  auto graph = yaml::load_graph_file(args.graph, reg, diags);
  if (!graph) {
    std::cerr << diags.format() << args.graph << ": " << diags.error_count() << " error(s)\n"
              << bench::unknown_type_hint(diags);
    return kExitInvalid;
  }
  bool usage = false;
  for (const auto& s : args.sets) apply_set(s, *graph, reg, diags, usage);
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return usage ? kExitUsage : kExitInvalid;
  }
  std::vector<bench::Axis> axes;
  std::set<std::string> seen;
  std::string sweep_text;
  for (const auto& text : args.sweeps) {
    sweep_text += (sweep_text.empty() ? "" : " ") + text;
    std::vector<bench::Axis> parsed;
    if (!bench::parse_sweep(text, *graph, reg, parsed, diags)) break;
    for (auto& a : parsed) {
      if (!seen.insert(a.name()).second) {
        diags.error({}, "--sweep names " + a.name() + " twice", "give all its values in one --sweep");
        break;
      }
      for (const auto& v : a.values) bench::check_setting(*graph, reg, {a.pass, a.param, v}, diags);
      axes.push_back(std::move(a));
    }
  }
  if (args.one_at_a_time) sweep_text += " (one at a time)";
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return kExitUsage;
  }
  // Counted, not built, and refused before any folder or device is touched.
  const std::size_t count = bench::count_combinations(axes, args.one_at_a_time);
  const std::size_t cameras = std::max<std::size_t>(1, args.cameras.size());
  if (count > bench::kMaxMeasurements / cameras) {
    std::cerr << "fg: the sweep makes " << (count == SIZE_MAX ? std::string("more than 2^64") : std::to_string(count))
              << " combinations";
    if (cameras > 1) std::cerr << " x " << cameras << " camera paths";
    std::cerr << ", more than " << bench::kMaxMeasurements
              << " measurements; sweep fewer values or use --one-at-a-time\n";
    return kExitUsage;
  }
  bench::Driver d(args, reg, "fg bench", sweep_text);
  if (auto rc = d.open(diags)) return *rc;
  auto& s = d.session();
  const auto combos = bench::combinations(axes, args.one_at_a_time);
  d.plan(combos.size());
  const std::string command = bench::join_command(argc, argv);
  const auto swept = bench::swept_passes(axes);
  d.on_result([&] {
    Diagnostics wd;  // a report that cannot be written now is written (or reported) at the end
    d.write(swept, combos.size(), command, wd);
  });
  const auto result = d.measure(combos, diags);
  if (!d.io_error().empty()) {
    d.end_progress();
    std::cerr << "fg: " << d.io_error() << "\n";
    return kExitInvalid;
  }
  Diagnostics wd;
  if (!d.write(swept, combos.size(), command, wd)) {
    d.end_progress();
    std::cerr << wd.format();
    return kExitInvalid;
  }
  if (!result || d.interrupted()) return bench::finish_interrupted(d, args.out);
  d.end_progress();
  for (std::size_t i = 0; i < combos.size(); ++i)
    if ((*result)[i] < 0) {
      const auto it = d.failures().find(combos[i].label());
      std::cerr << diags.format() << "fg: combination '" << combos[i].label()
                << "' failed: " << (it == d.failures().end() ? "" : it->second) << "\n";
      return kExitInvalid;
    }
  if (const auto v = s.validation_errors(); v > 0) {
    std::cerr << "fg: " << v << " validation error(s)\n";
    return kExitInvalid;
  }
  if (const std::string n = d.noise_note(); !n.empty()) std::cout << n << "\n";
  std::cout << "measured " << d.rows().size() << " configuration(s) of " << combos.size() << " combination(s) x "
            << s.cameras().size() << " camera path(s), " << d.rounds() << " round(s), time " << s.time_name() << ", on "
            << s.device_name() << " (references: " << s.references_rendered() << " rendered, " << s.references_cached()
            << " from the cache)\n"
            << "  " << args.out << "/report.html\n  " << args.out << "/results.csv\n  " << args.out
            << "/results.json\n";
  return kExitOk;
}

}  // namespace fg::cli
