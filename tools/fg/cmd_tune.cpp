// `fg tune`: the least-error settings of the graph's quality knobs whose frame fits a GPU time
// budget, by coordinate descent over the knobs, each knob's values measured together in
// interleaved rounds; writes tuned.yaml and the report. Exit 3 when the budget is not met.
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "framegraph/core/compile.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/core/read.hpp"
#include "framegraph/io/file.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/yaml/loader.hpp"
#include "tools/fg/bench_driver.hpp"
#include "tools/fg/bench_tuned_yaml.hpp"
#include "tools/fg/commands.hpp"
#include "tools/fg/sweep.hpp"

namespace fg::cli {
namespace {

using bench::Axis;
using bench::Combination;
using bench::Row;

std::string fmt_ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", ms);
  return buf;
}

// The tuned graph re-emitted from the source's YAML tree, the chosen params set with a comment
// on each: for layouts bench::tuned_yaml cannot edit in place (the source's comments are lost).
std::optional<std::string> emitted_yaml(const std::string& path, const bench::ParamChanges& changes,
                                        const std::vector<std::string>& header, Diagnostics& diags) {
  YAML::Node root;
  try {
    const auto text = read_bounded(path, {yaml::LoadLimits{}.max_file_bytes, "pipeline file", ""}, diags);
    if (!text) return std::nullopt;
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    diags.error({path, 0, 0}, std::string("cannot re-read the graph: ") + e.what(), "");
    return std::nullopt;
  }
  YAML::Emitter e;
  for (const auto& h : header) e << YAML::Comment(h) << YAML::Newline;
  e << YAML::BeginMap;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    e << YAML::Key << key << YAML::Value;
    if (key != "passes" || !kv.second.IsSequence()) {
      e << kv.second;
      continue;
    }
    e << YAML::BeginSeq;
    for (const auto& pass : kv.second) {
      const std::string name = pass["name"] ? pass["name"].as<std::string>() : "";
      const auto ch = changes.find(name);
      if (ch == changes.end()) {
        e << pass;
        continue;
      }
      e << YAML::Block << YAML::BeginMap;
      bool wrote_params = false;
      auto emit_params = [&](const YAML::Node* params) {
        e << YAML::Key << "params" << YAML::Value << YAML::Block << YAML::BeginMap;
        std::set<std::string> done;
        if (params)
          for (const auto& pk : *params) {
            const std::string pname = pk.first.as<std::string>();
            e << YAML::Key << pname << YAML::Value;
            if (const auto it = ch->second.find(pname); it != ch->second.end()) {
              e << YAML::Load(it->second.first) << YAML::Comment(it->second.second);
              done.insert(pname);
            } else {
              e << pk.second;
            }
          }
        for (const auto& [pname, v] : ch->second)
          if (!done.count(pname))
            e << YAML::Key << pname << YAML::Value << YAML::Load(v.first) << YAML::Comment(v.second);
        e << YAML::EndMap;
        wrote_params = true;
      };
      for (const auto& pk : pass) {
        const std::string k = pk.first.as<std::string>();
        if (k == "params") {
          emit_params(&pk.second);
          continue;
        }
        e << YAML::Key << k << YAML::Value << pk.second;
        if (k == "type" && !pass["params"]) emit_params(nullptr);
      }
      if (!wrote_params) emit_params(nullptr);
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  if (!e.good()) {
    diags.error({path, 0, 0}, std::string("cannot write the tuned graph: ") + e.GetLastError(), "");
    return std::nullopt;
  }
  return std::string(e.c_str()) + "\n";
}

// The knobs to tune: every quality knob of every pass the compiled graph runs, or those --knob
// names; values the pass's checks refuse in this graph are left out, and said so.
std::vector<Axis> tune_axes(const TuneArgs& args, const GraphDesc& g, const Registry& reg, Extent2D size,
                            std::vector<std::string>& left_out, Diagnostics& diags) {
  std::vector<std::string> running;
  {
    CompileOptions co;
    co.output_size = size;
    Diagnostics scratch;
    const CompiledGraph plan = compile(g, co, scratch);
    for (int p : plan.order) running.push_back(plan.graph.passes[static_cast<std::size_t>(p)].name);
  }
  std::vector<Axis> axes;
  for (const auto& p : g.passes) {
    if (std::find(running.begin(), running.end(), p.name) == running.end()) continue;
    const PassType* t = reg.find(p.type);
    if (!t) continue;
    for (const auto& ps : t->params) {
      if (ps.sweep.empty()) continue;
      Axis a{p.name, ps.name, {}};
      for (const auto& v : ps.sweep) a.values.push_back(param_to_string(v));
      if (!args.knobs.empty() && std::find(args.knobs.begin(), args.knobs.end(), a.name()) == args.knobs.end())
        continue;
      axes.push_back(std::move(a));
    }
  }
  // The render scale is a knob of a graph that renders below its display size (an upscaler's).
  const std::string scale_knob = std::string(kGraphKnobs) + "." + kRenderScaleKnob;
  if (has_render_size(g) && is_graph_knob(g, kGraphKnobs) &&
      (args.knobs.empty() || std::find(args.knobs.begin(), args.knobs.end(), scale_knob) != args.knobs.end()))
    axes.push_back({kGraphKnobs, kRenderScaleKnob, kRenderScaleSweep});
  for (const auto& k : args.knobs)
    if (std::none_of(axes.begin(), axes.end(), [&](const Axis& a) { return a.name() == k; }))
      diags.error({}, "--knob " + k + " is not a quality knob of a pass this graph runs",
                  "fg passes TYPE lists a type's knobs");
  if (axes.empty() && !diags.has_errors())
    diags.error({}, "the graph has no quality knobs to tune", "fg passes lists the knobs of each pass type");
  for (auto& a : axes) {
    std::vector<std::string> kept;
    for (const auto& v : a.values) {
      Diagnostics vd;
      if (bench::check_setting(g, reg, {a.pass, a.param, v}, vd)) {
        kept.push_back(v);
        continue;
      }
      std::string why;
      for (const auto& item : vd.items())
        if (item.severity == Severity::error && why.empty()) why = item.message;
      left_out.push_back(a.name() + "=" + v + " (" + why + ")");
    }
    a.values = std::move(kept);
    const std::string cur = bench::current_value(g, reg, a.pass, a.param);
    if (std::find(a.values.begin(), a.values.end(), cur) == a.values.end()) a.values.insert(a.values.begin(), cur);
  }
  return axes;
}

// How a measured configuration stands against the budget: 0 its whole interval is within it, 1
// only its median is (within the noise), 2 it is over.
int standing(const Row& r, double budget) {
  const bench::Interval i = bench::row_frame_interval(r);
  if (std::isfinite(i.hi) && i.hi <= budget) return 0;
  return bench::row_frame_ms(r) <= budget ? 1 : 2;
}

// The better of two configurations: the one that stands better against the budget; among those
// within it the one with less error, then the faster; among those over it the faster.
bool better(const Row& a, const Row& b, double budget) {
  const int sa = standing(a, budget), sb = standing(b, budget);
  if (sa != sb) return sa < sb;
  if (sa == 2) return bench::row_frame_ms(a) < bench::row_frame_ms(b);
  const double ea = bench::row_error(a), eb = bench::row_error(b);
  if (ea != eb) return ea < eb;
  return bench::row_frame_ms(a) < bench::row_frame_ms(b);
}

std::string interval_ms(const Row& r) {
  const bench::Interval i = bench::row_frame_interval(r);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4g ms (95 %% interval %.4g to %.4g)", bench::row_frame_ms(r), i.lo, i.hi);
  return buf;
}

// A configuration: one value per axis.
using Config = std::vector<std::string>;

// The configurations measured so far, each under its combination's label; a combination sets
// only what differs from the graph as written.
class Measurements {
 public:
  Measurements(bench::Driver& d, const std::vector<Axis>& axes, Config written, std::vector<std::string>& left_out,
               Diagnostics& diags)
      : d_(d), axes_(axes), written_(std::move(written)), left_out_(left_out), diags_(diags) {}

  // Measures the configurations together; false when interrupted. Those that fail go to
  // `left_out`, with why.
  bool measure(const std::vector<Config>& configs) {
    std::vector<Combination> combos;
    for (const auto& c : configs)
      if (!row_of_.count(combo_of(c).label())) combos.push_back(combo_of(c));
    if (combos.empty()) return true;
    const auto idx = d_.measure(combos, diags_);
    if (!idx) return false;
    for (std::size_t i = 0; i < combos.size(); ++i) {
      row_of_[combos[i].label()] = (*idx)[i];
      if ((*idx)[i] < 0) {
        const auto it = d_.failures().find(combos[i].label());
        left_out_.push_back(combos[i].label() + " (" + (it == d_.failures().end() ? "" : it->second) + ")");
      }
    }
    return true;
  }
  // A measured configuration's row; null when it is not measured or did not build.
  const Row* row(const Config& c) const {
    const auto it = row_of_.find(combo_of(c).label());
    return it == row_of_.end() || it->second < 0 ? nullptr : &d_.rows()[static_cast<std::size_t>(it->second)];
  }

 private:
  Combination combo_of(const Config& c) const {
    Combination out;
    for (std::size_t i = 0; i < axes_.size(); ++i)
      if (c[i] != written_[i]) out.settings.push_back({axes_[i].pass, axes_[i].param, c[i]});
    return out;
  }

  bench::Driver& d_;
  const std::vector<Axis>& axes_;
  const Config written_;
  std::vector<std::string>& left_out_;
  Diagnostics& diags_;
  std::map<std::string, int> row_of_;  // label -> row
};

// Coordinate descent from `current`: each knob in turn moves to its best value with the others
// held (its values measured together), until a round moves none. False when interrupted.
bool descend(Measurements& m, const std::vector<Axis>& axes, Config& current, bench::Driver& d, int rounds,
             double budget) {
  std::size_t per_round = 0;  // configurations a round can add at most: each knob's other values
  for (const auto& a : axes) per_round += a.values.size() - 1;
  for (int round = 0; round < rounds; ++round) {
    d.replan(per_round);  // the progress line's total and ETA: this round, planned whole
    bool moved = false;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      std::vector<Config> candidates;
      for (const auto& v : axes[i].values) {
        Config c = current;
        c[i] = v;
        candidates.push_back(c);
      }
      if (!m.measure(candidates)) return false;
      Config best = current;
      for (const auto& c : candidates)
        if (const Row* r = m.row(c); r && better(*r, *m.row(best), budget)) best = c;
      if (best != current) current = best, moved = true;
    }
    if (!moved) break;
  }
  return true;
}

// What the choice comes to against the budget: the summary's first line, and the exit code
// (3: the budget is not met).
struct Verdict {
  std::string line;
  int rc = kExitOk;
};

// The verdict on `chosen`; measured again, afresh, on a device that is not modelled. An exit code
// when the command ends here instead (interrupted, or the choice failing when measured again).
std::optional<int> judge(const Row& chosen, double budget, bench::Driver& d, Diagnostics& diags, const std::string& out,
                         Verdict& v) {
  auto& s = d.session();
  char buf[640];
  if (standing(chosen, budget) == 2) {
    std::snprintf(
        buf, sizeof buf,
        "The budget of %.4g ms cannot be met: the fastest graph measured takes %s. It is offered as tuned.yaml.",
        budget, interval_ms(chosen).c_str());
    v.rc = 3;
  } else if (s.model()) {
    // The model gives the same time every run: no need to measure again.
    std::snprintf(buf, sizeof buf, "Meets the budget: %.4g ms modelled on %s against %.4g ms, FLIP %.5f.",
                  bench::row_frame_ms(chosen), s.device_name().c_str(), budget, bench::row_error(chosen));
  } else {
    const auto again = d.measure({chosen.combo}, diags, true);
    if (!again) return bench::finish_interrupted(d, out);
    if (d.fresh_rows().empty() || (*again)[0] < 0) {
      d.end_progress();
      std::cerr << diags.format() << "fg: the chosen graph failed when measured again\n";
      return kExitInvalid;
    }
    const Row& re = d.fresh_rows().front();
    const bench::Interval i = bench::row_frame_interval(re);
    if (i.hi <= budget) {
      std::snprintf(buf, sizeof buf, "Meets the budget: re-measured %s, all under %.4g ms; FLIP %.5f.",
                    interval_ms(re).c_str(), budget, bench::row_error(chosen));
    } else if (i.lo <= budget) {
      std::snprintf(buf, sizeof buf,
                    "Within the measured noise of the budget: re-measured %s straddles %.4g ms (first measured %s).",
                    interval_ms(re).c_str(), budget, interval_ms(chosen).c_str());
    } else {
      std::snprintf(buf, sizeof buf,
                    "Does not meet the budget when measured again: %s against %.4g ms (first measured %s).",
                    interval_ms(re).c_str(), budget, interval_ms(chosen).c_str());
      v.rc = 3;
    }
  }
  v.line = buf;
  return std::nullopt;
}

using bench::ParamChanges;

// Per pass, per param: the chosen value and the comment tuned.yaml gives it (its cost and error).
ParamChanges tuned_changes(const Row& chosen, const Row& base, const GraphDesc& g, const Registry& reg) {
  ParamChanges changes;
  char buf[640];
  for (const auto& st : chosen.combo.settings) {
    if (is_graph_knob(g, st.pass)) {  // the graph's own knob moves the frame, no one pass
      std::snprintf(buf, sizeof buf, "fg tune: %s was %s; frame %.4f ms (was %.4f), FLIP %.5f (was %.5f)",
                    st.param.c_str(), bench::current_value(g, reg, st.pass, st.param).c_str(),
                    bench::row_frame_ms(chosen), bench::row_frame_ms(base), bench::row_error(chosen),
                    bench::row_error(base));
    } else {
      const double pass_ms = bench::row_pass_ms(chosen, st.pass), was_ms = bench::row_pass_ms(base, st.pass);
      std::snprintf(buf, sizeof buf,
                    "fg tune: %s was %s; pass %.4f ms (was %.4f), frame %.4f ms, FLIP %.5f (was %.5f)",
                    st.param.c_str(), bench::current_value(g, reg, st.pass, st.param).c_str(), pass_ms, was_ms,
                    bench::row_frame_ms(chosen), bench::row_error(chosen), bench::row_error(base));
    }
    changes[st.pass][st.param] = {st.value, buf};
  }
  return changes;
}

// Writes tuned.yaml only once it loads back: checked in memory, then written atomically.
bool write_tuned(const std::string& yaml_text, const std::string& tuned_path, const Registry& reg) {
  Diagnostics check;
  if (!yaml::load_graph_string(yaml_text, tuned_path, reg, check)) {
    std::cerr << check.format() << "fg: the tuned graph does not load back; nothing was written\n";
    return false;
  }
  if (!io::write_text_file(tuned_path, yaml_text, check)) {
    std::cerr << check.format();
    return false;
  }
  return true;
}

}  // namespace

int run_tune(const TuneArgs& args, const Registry& reg, int argc, char** argv) {
  if (!(args.budget_ms > 0) || !std::isfinite(args.budget_ms)) {
    std::cerr << "fg: --budget-ms takes a positive, finite number of milliseconds, got " << args.budget_ms << "\n";
    return kExitUsage;
  }
  Diagnostics diags;
  // The knobs are checked against the graph before any device work or any file is written.
  auto loaded = yaml::load_graph_file(args.graph, reg, diags);
  if (!loaded) {
    std::cerr << diags.format() << args.graph << ": " << diags.error_count() << " error(s)\n"
              << bench::unknown_type_hint(diags);
    return kExitInvalid;
  }
  GraphDesc g = *loaded;
  bool usage = false;
  for (const auto& s : args.sets) apply_set(s, g, reg, diags, usage);
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return usage ? kExitUsage : kExitInvalid;
  }
  Extent2D size{320, 180};
  if (!size_option(args.size, size, "320x180")) return kExitUsage;
  std::vector<std::string> left_out;
  auto axes = tune_axes(args, g, reg, size, left_out, diags);
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return kExitUsage;
  }
  std::string knobs;
  for (const auto& a : axes) knobs += (knobs.empty() ? "" : " ") + a.name();
  bench::Driver d(args, reg, "fg tune", knobs);
  if (auto rc = d.open(diags)) return *rc;
  auto& s = d.session();

  Config current;
  for (const auto& a : axes) current.push_back(bench::current_value(g, reg, a.pass, a.param));
  Measurements measured(d, axes, current, left_out, diags);
  const std::string command = bench::join_command(argc, argv);
  const auto swept = bench::swept_passes(axes);
  const double budget = args.budget_ms;
  d.on_result([&] {
    Diagnostics wd;
    d.write(swept, d.rows().size(), command, wd, "", {}, budget);
  });
  d.plan(1);
  if (!measured.measure({current})) return bench::finish_interrupted(d, args.out);
  if (!measured.row(current)) {
    d.end_progress();
    std::cerr << diags.format() << "fg: the graph as written does not build: " << left_out.back() << "\n";
    return kExitInvalid;
  }
  if (!descend(measured, axes, current, d, args.rounds, budget)) return bench::finish_interrupted(d, args.out);
  if (!d.io_error().empty()) {
    d.end_progress();
    std::cerr << "fg: " << d.io_error() << "\n";
    return kExitInvalid;
  }
  // The choice: the best of everything measured.
  std::size_t choice = 0;
  for (std::size_t i = 1; i < d.rows().size(); ++i)
    if (better(d.rows()[i], d.rows()[choice], budget)) choice = i;
  const Row chosen = d.rows()[choice];

  Verdict verdict;
  if (const auto stop = judge(chosen, budget, d, diags, args.out, verdict)) return *stop;
  d.end_progress();
  std::vector<std::string> summary{verdict.line};
  char buf[640];
  std::snprintf(buf, sizeof buf, "Chosen: %s (%zu graphs measured, %d round(s) each, time %s).", chosen.title().c_str(),
                d.rows().size(), d.rounds(), s.time_name().c_str());
  summary.push_back(buf);
  if (const std::string n = d.noise_note(); !n.empty()) summary.push_back(n);
  for (const auto& l : left_out) summary.push_back("Left out: " + l + ".");

  // The tuned graph, each changed param with its cost and error.
  const ParamChanges changes = tuned_changes(chosen, d.rows().front(), g, reg);
  std::vector<std::string> header = {
      "Tuned by fg tune for a budget of " + fmt_ms(budget) + " ms per frame on " + s.device_name() + ",",
      "scene " + args.scene + ", " + std::to_string(s.size().width) + "x" + std::to_string(s.size().height) +
          ", from " + args.graph + ". " + summary.front()};
  Diagnostics td;
  auto yaml_text = bench::tuned_yaml(args.graph, changes, header, reg, td);
  if (!yaml_text) {
    spdlog::warn("{}the tuned graph is re-emitted without the source's comments", td.format());
    yaml_text = emitted_yaml(args.graph, changes, header, diags);
  }
  if (!yaml_text) {
    std::cerr << diags.format();
    return kExitInvalid;
  }
  const std::string tuned_path = args.out + "/tuned.yaml";
  if (!write_tuned(*yaml_text, tuned_path, reg)) return kExitInvalid;
  Diagnostics wd;
  if (!d.write(swept, d.rows().size(), command, wd, chosen.combo.label(), summary, budget)) {
    std::cerr << wd.format();
    return kExitInvalid;
  }
  for (const auto& l : summary) std::cout << l << "\n";
  std::cout << "  " << tuned_path << "\n  " << args.out << "/report.html\n";
  if (const auto v = s.validation_errors(); v > 0) {
    std::cerr << "fg: " << v << " validation error(s)\n";
    return kExitInvalid;
  }
  return verdict.rc;
}

}  // namespace fg::cli
