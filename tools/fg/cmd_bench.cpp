// `fg bench` (the speed/accuracy trade of swept params on the user's graph and scene) and
// `fg tune` (the least-error settings of the graph's quality knobs under a frame-time budget).
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "framegraph/core/compile.hpp"
#include "framegraph/io/file.hpp"
#include "framegraph/core/plan.hpp"
#include "framegraph/registry/params.hpp"
#include "framegraph/yaml/loader.hpp"
#include "tools/fg/bench_report.hpp"
#include "tools/fg/bench_session.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli {
namespace {

using bench::Combination;
using bench::Measurement;
using bench::Row;
using bench::Setting;

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) { g_stop.store(true); }

// A swept param with the values it takes.
struct Axis {
  std::string pass, param;
  std::vector<std::string> values;
  std::string name() const { return pass + "." + param; }
};

// Splits at commas outside brackets: `0.1,[0.3, 0.5],0.2`.
std::vector<std::string> split_values(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  for (auto& v : out) {
    v.erase(0, v.find_first_not_of(' '));
    v.erase(v.find_last_not_of(' ') + 1);
  }
  return out;
}

// The graph's own value of `pass.param` (its default when not written), as param_to_string gives it.
std::string current_value(const GraphDesc& g, const Registry& reg, const std::string& pass, const std::string& param) {
  for (const auto& p : g.passes) {
    if (p.name != pass) continue;
    if (const auto it = p.params.find(param); it != p.params.end()) return param_to_string(it->second);
    if (const PassType* t = reg.find(p.type))
      if (const ParamSchema* s = t->param(param)) return param_to_string(s->default_value);
  }
  return "";
}

// `PASS.PARAM=V1,V2,...`, `PASS.PARAM` (the values its schema sweeps) or `PASS` (each of its
// quality knobs over its own sweep).
bool parse_sweep(const std::string& text, const GraphDesc& g, const Registry& reg, std::vector<Axis>& out,
                 Diagnostics& diags) {
  const auto eq = text.find('=');
  const std::string head = text.substr(0, eq);
  const auto dot = head.find('.');
  const PassDesc* pass = nullptr;
  std::vector<std::string> names;
  for (const auto& p : g.passes) {
    names.push_back(p.name);
    if (p.name == head.substr(0, dot)) pass = &p;
  }
  if (head.empty() || dot == 0 || (dot != std::string::npos && dot + 1 == head.size()) ||
      (dot == std::string::npos && eq != std::string::npos)) {
    diags.error({}, "--sweep takes PASS.PARAM=V1,V2,..., PASS.PARAM or PASS, got '" + text + "'",
                "for example --sweep taa.blend=0.05,0.1,0.2");
    return false;
  }
  if (!pass) {
    diags.error({}, "--sweep names unknown pass '" + head.substr(0, dot) + "'", suggest(head.substr(0, dot), names, "passes"));
    return false;
  }
  const PassType* type = reg.find(pass->type);
  if (dot == std::string::npos) {  // every knob of the pass
    if (type)
      for (const auto& ps : type->params) {
        if (ps.sweep.empty()) continue;
        Axis a{pass->name, ps.name, {}};
        for (const auto& v : ps.sweep) a.values.push_back(param_to_string(v));
        out.push_back(std::move(a));
      }
    if (out.empty()) {
      diags.error({}, "--sweep " + text + ": pass '" + pass->name + "' (" + pass->type + ") has no quality knobs",
                  "name a param and its values: --sweep " + text + ".PARAM=V1,V2");
      return false;
    }
    return true;
  }
  Axis axis{pass->name, head.substr(dot + 1), {}};
  if (eq != std::string::npos) {
    axis.values = split_values(text.substr(eq + 1));
    std::set<std::string> distinct;
    for (const auto& v : axis.values) {
      if (v.empty()) {
        diags.error({}, "--sweep " + text + " has an empty value", "separate values with single commas");
        return false;
      }
      if (!distinct.insert(v).second) {
        diags.error({}, "--sweep " + text + " lists " + v + " twice", "list each value once");
        return false;
      }
    }
    out.push_back(std::move(axis));
    return true;
  }
  const ParamSchema* schema = type ? type->param(axis.param) : nullptr;
  if (!schema) {
    std::vector<std::string> valid;
    if (type)
      for (const auto& ps : type->params) valid.push_back(ps.name);
    diags.error({}, "pass '" + pass->name + "' has no param '" + axis.param + "'", suggest(axis.param, valid, "params"));
    return false;
  }
  for (const auto& v : schema->sweep) axis.values.push_back(param_to_string(v));
  if (axis.values.empty()) {
    diags.error({}, "--sweep " + text + ": '" + axis.param + "' is not a quality knob of pass '" + axis.pass +
                        "', so it has no sweep of its own",
                "give the values: --sweep " + text + "=V1,V2 (fg passes TYPE lists the knobs)");
    return false;
  }
  out.push_back(std::move(axis));
  return true;
}

std::string fmt_ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", ms);
  return buf;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string join_command(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.find_first_of(" \"'") != std::string::npos) a = "'" + a + "'";
    s += (i ? " " : "") + a;
  }
  return s;
}

// The measuring loop shared by bench and tune: resumable results in DIR, the report rewritten
// after each measurement, a progress line on stderr.
class Driver {
 public:
  Driver(const BenchArgs& a, const Registry& reg, std::string title) : a_(a), reg_(reg), title_(std::move(title)) {}

  // Sets up the session and the output directory; an exit code when that fails.
  std::optional<int> open(Diagnostics& diags) {
    bench::Options o;
    o.graph_path = a_.graph;
    o.scene = a_.scene;
    o.scene_options = a_.scene_options;
    o.cameras = a_.cameras;
    o.size = a_.size;
    o.frames = a_.frames;
    o.warmup = std::min(3, a_.frames / 4);
    o.instances = a_.repeat;
    o.references = a_.references.empty() ? std::vector<std::string>{"auto"} : a_.references;
    o.output = a_.output;
    o.device = a_.device;
    o.validate = a_.validate;
    o.cache_dir = a_.out + "/references";
    o.crops_dir = a_.out + "/crops";
    o.stop = &g_stop;
    bool usage = false;
    session_ = std::make_unique<bench::Session>(o, reg_, diags, usage);
    if (!session_->ok()) {
      std::cerr << diags.format();
      return usage ? kExitUsage : kExitInvalid;
    }
    std::error_code ec;
    std::filesystem::create_directories(a_.out, ec);
    if (ec || !std::filesystem::is_directory(a_.out)) {
      std::cerr << "fg: cannot create the output directory '" << a_.out << "': " << ec.message() << "\n";
      return kExitInvalid;
    }
    // Resume only a run of the same configuration.
    const std::string id_path = a_.out + "/run.txt", log = a_.out + "/results.jsonl";
    const std::string identity = title_ + "\n" + session_->identity() + "\n";
    std::string old;
    {
      std::ifstream in(id_path, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      old = ss.str();
    }
    if (!old.empty() && old != identity && !a_.fresh) {
      std::cerr << "fg: " << a_.out << " holds results of another configuration (" << id_path
                << " differs); pass --fresh to discard them, or pick another --out\n";
      return kExitUsage;
    }
    if (a_.fresh || old != identity) {
      ec.clear();
      std::filesystem::remove(log, ec);
      std::filesystem::remove_all(a_.out + "/crops", ec);
      if (!io::write_text_file(id_path, identity, diags)) {
        std::cerr << diags.format();
        return kExitInvalid;
      }
    }
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const auto j = nlohmann::json::parse(line, nullptr, false);
      Combination c;
      Measurement m;
      if (j.is_discarded() || !bench::from_json(j, c, m)) continue;  // a line cut by a kill
      done_[key(c.label(), m.camera)] = m;
    }
    if (!done_.empty()) std::cerr << "resuming: " << done_.size() << " measurement(s) already in " << log << "\n";
    log_.open(log, std::ios::app);
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    return std::nullopt;
  }

  bench::Session& session() { return *session_; }
  bool interrupted() const { return g_stop.load(); }

  // Every camera path of `c`, measured or read back; nullopt when interrupted or it fails.
  std::optional<Row> row(const Combination& c, Diagnostics& diags, bool fresh = false) {
    Row r{c, {}};
    for (std::size_t cam = 0; cam < session_->cameras().size(); ++cam) {
      const std::string k = key(c.label(), session_->cameras()[cam]);
      if (!fresh)
        if (auto it = done_.find(k); it != done_.end()) {
          r.per_camera.push_back(it->second);
          continue;
        }
      if (interrupted()) return std::nullopt;
      progress(c.label() + " (" + session_->cameras()[cam] + ")");
      const auto t0 = std::chrono::steady_clock::now();
      Diagnostics md;  // the measurement's own: its warnings repeat for every combination
      auto m = session_->measure(c, cam, fresh ? "" : "c" + std::to_string(crop_id_++), md);
      if (!m) {
        for (const auto& item : md.items())
          if (item.severity == Severity::error) diags.add(item);
        return std::nullopt;
      }
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++measured_;
      if (!fresh) {
        done_[k] = *m;
        log_ << bench::to_json(c, *m).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        log_.flush();
      }
      r.per_camera.push_back(std::move(*m));
    }
    return r;
  }

  void set_planned(std::size_t measurements) { planned_ = measurements; }
  void end_progress() {
    if (progress_shown_) std::cerr << "\n";
    progress_shown_ = false;
  }

  bench::ReportInput report_input(const std::vector<Row>& rows, std::size_t planned,
                                  const std::vector<std::string>& swept, const std::string& command) const {
    bench::ReportInput in;
    in.title = title_;
    in.command = command;
    in.device = session_->device_name();
    in.graph = a_.graph;
    in.scene = a_.scene;
    in.cameras = session_->cameras();
    in.size = session_->size();
    in.frames = a_.frames;
    in.copy_ms = session_->copy_ms();
    for (const auto& r : session_->references()) in.references.push_back(r.name());
    in.notes = session_->notes();
    in.swept_passes = swept;
    in.rows = rows;
    in.planned = planned;
    in.crops_dir = a_.out + "/crops";
    return in;
  }

 private:
  static std::string key(const std::string& label, const std::string& camera) { return label + "\n" + camera; }

  void progress(const std::string& what) {
    const std::size_t done = done_.size();
    const std::size_t total = std::max(planned_, done + 1);
    const int width = 24;
    const int filled = static_cast<int>(static_cast<double>(width) * static_cast<double>(done) / static_cast<double>(total));
    const double per = measured_ ? seconds_ / measured_ : NAN;
    const double eta = per * static_cast<double>(total - done);
    std::string label = what.size() > 48 ? what.substr(0, 47) + "~" : what;
    std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << done << "/" << total
              << " ETA " << (measured_ ? format_duration(eta) : std::string("?")) << "  " << label << "\033[K"
              << std::flush;
    progress_shown_ = true;
  }

  const BenchArgs& a_;
  const Registry& reg_;
  std::string title_;
  std::unique_ptr<bench::Session> session_;
  std::map<std::string, Measurement> done_;
  std::ofstream log_;
  std::size_t planned_ = 0;
  int crop_id_ = 0;
  int measured_ = 0;
  double seconds_ = 0;
  bool progress_shown_ = false;
};

// Axes crossed (grid) or each alone, the graph as written first.
std::vector<Combination> combinations(const std::vector<Axis>& axes, bool one_at_a_time) {
  std::vector<Combination> out{Combination{}};
  if (one_at_a_time) {
    for (const auto& a : axes)
      for (const auto& v : a.values) out.push_back({{{a.pass, a.param, v}}});
    return out;
  }
  std::vector<Combination> grid{Combination{}};
  for (const auto& a : axes) {
    std::vector<Combination> next;
    for (const auto& c : grid)
      for (const auto& v : a.values) {
        Combination n = c;
        n.settings.push_back({a.pass, a.param, v});
        next.push_back(std::move(n));
      }
    grid = std::move(next);
  }
  if (!axes.empty()) out.insert(out.end(), grid.begin(), grid.end());
  return out;
}

std::vector<std::string> swept_passes(const std::vector<Axis>& axes) {
  std::vector<std::string> out;
  for (const auto& a : axes)
    if (std::find(out.begin(), out.end(), a.pass) == out.end()) out.push_back(a.pass);
  return out;
}

int finish_interrupted(Driver& d, const std::string& out) {
  d.end_progress();
  std::cerr << "fg: interrupted; the results so far are in " << out
            << " (run the same command again to resume where it stopped)\n";
  return 130;
}

}  // namespace

int run_bench(const BenchArgs& args, const Registry& reg, int argc, char** argv) {
  Diagnostics diags;
  // The sweeps are checked against the graph before any device work or any file is written.
  auto graph = yaml::load_graph_file(args.graph, reg, diags);
  if (!graph) {
    std::cerr << diags.format() << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  std::vector<Axis> axes;
  std::set<std::string> seen;
  for (const auto& text : args.sweeps) {
    std::vector<Axis> parsed;
    if (!parse_sweep(text, *graph, reg, parsed, diags)) break;
    for (auto& a : parsed) {
      if (!seen.insert(a.name()).second) {
        diags.error({}, "--sweep names " + a.name() + " twice", "give all its values in one --sweep");
        break;
      }
      for (const auto& v : a.values) bench::check_setting(*graph, reg, {a.pass, a.param, v}, diags);
      axes.push_back(std::move(a));
    }
  }
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return kExitUsage;
  }
  Driver d(args, reg, "fg bench");
  if (auto rc = d.open(diags)) return *rc;
  auto& s = d.session();
  const auto combos = combinations(axes, args.one_at_a_time);
  if (combos.size() * s.cameras().size() > 10000) {
    std::cerr << "fg: " << combos.size() << " combinations x " << s.cameras().size()
              << " camera path(s) is more than 10000 measurements; sweep fewer values or use --one-at-a-time\n";
    return kExitUsage;
  }
  d.set_planned(combos.size() * s.cameras().size());
  const std::string command = join_command(argc, argv);
  std::vector<Row> rows;
  const auto swept = swept_passes(axes);
  for (const auto& c : combos) {
    auto r = d.row(c, diags);
    if (!r) {
      if (d.interrupted()) break;
      d.end_progress();
      std::cerr << diags.format() << "fg: combination '" << c.label() << "' failed\n";
      return kExitInvalid;
    }
    rows.push_back(std::move(*r));
    Diagnostics wd;
    if (!bench::write_report(args.out, d.report_input(rows, combos.size(), swept, command), wd)) {
      d.end_progress();
      std::cerr << wd.format();
      return kExitInvalid;
    }
  }
  if (d.interrupted()) return finish_interrupted(d, args.out);
  d.end_progress();
  if (const auto v = s.validation_errors(); v > 0) {
    std::cerr << "fg: " << v << " validation error(s)\n";
    return kExitInvalid;
  }
  std::cout << "measured " << rows.size() << " combination(s) x " << s.cameras().size() << " camera path(s) on "
            << s.device_name() << " (references: " << s.references_rendered() << " rendered, "
            << s.references_cached() << " from the cache)\n"
            << "  " << args.out << "/report.html\n  " << args.out << "/results.csv\n  " << args.out
            << "/results.json\n";
  return kExitOk;
}

namespace {

// The tuned graph: the source file's YAML with the chosen params set, a comment on each.
std::optional<std::string> tuned_yaml(const std::string& path, const std::map<std::string, std::map<std::string, std::pair<std::string, std::string>>>& changes,
                                      const std::vector<std::string>& header, Diagnostics& diags) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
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
          if (!done.count(pname)) e << YAML::Key << pname << YAML::Value << YAML::Load(v.first) << YAML::Comment(v.second);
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

}  // namespace

int run_tune(const TuneArgs& args, const Registry& reg, int argc, char** argv) {
  if (!(args.budget_ms > 0) || !std::isfinite(args.budget_ms)) {
    std::cerr << "fg: --budget-ms takes a positive number of milliseconds\n";
    return kExitUsage;
  }
  Diagnostics diags;
  // The knobs are checked against the graph before any device work or any file is written.
  auto loaded = yaml::load_graph_file(args.graph, reg, diags);
  if (!loaded) {
    std::cerr << diags.format() << args.graph << ": " << diags.error_count() << " error(s)\n";
    return kExitInvalid;
  }
  const GraphDesc& g = *loaded;
  Extent2D size{320, 180};
  if (!parse_size(args.size, size)) {
    std::cerr << "fg: --size takes WIDTHxHEIGHT, for example 320x180 (got '" << args.size << "')\n";
    return kExitUsage;
  }

  // The knobs: every quality knob of every pass the compiled graph runs, or those --knob names.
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
  for (const auto& k : args.knobs)
    if (std::none_of(axes.begin(), axes.end(), [&](const Axis& a) { return a.name() == k; }))
      diags.error({}, "--knob " + k + " is not a quality knob of a pass this graph runs",
                  "fg passes TYPE lists a type's knobs");
  if (axes.empty() && !diags.has_errors())
    diags.error({}, "the graph has no quality knobs to tune", "fg passes lists the knobs of each pass type");
  if (diags.has_errors()) {
    std::cerr << diags.format();
    return kExitUsage;
  }
  // Values the pass's checks refuse in this graph (a method that needs an input the graph does
  // not bind, say) are left out, and said so.
  std::vector<std::string> left_out;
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
  }
  Driver d(args, reg, "fg tune");
  if (auto rc = d.open(diags)) return *rc;
  auto& s = d.session();
  for (auto& a : axes) {
    const std::string cur = current_value(g, reg, a.pass, a.param);
    if (std::find(a.values.begin(), a.values.end(), cur) == a.values.end()) a.values.insert(a.values.begin(), cur);
  }

  // A configuration: one value per axis; its combination sets only what differs from the graph.
  using Config = std::vector<std::string>;
  Config current;
  for (const auto& a : axes) current.push_back(current_value(g, reg, a.pass, a.param));
  const Config written = current;
  auto combo_of = [&](const Config& c) {
    Combination out;
    for (std::size_t i = 0; i < axes.size(); ++i)
      if (c[i] != written[i]) out.settings.push_back({axes[i].pass, axes[i].param, c[i]});
    return out;
  };
  const std::string command = join_command(argc, argv);
  std::vector<Row> rows;
  std::map<std::string, std::size_t> index;  // label -> rows
  std::vector<Config> configs;
  std::set<std::string> failed;  // combinations that do not build together
  auto measured = [&](const Config& c) -> const Row* {
    const Combination combo = combo_of(c);
    if (auto it = index.find(combo.label()); it != index.end()) return &rows[it->second];
    if (failed.count(combo.label())) return nullptr;
    Diagnostics md;
    auto r = d.row(combo, md);
    if (!r) {
      if (!d.interrupted()) {
        failed.insert(combo.label());
        std::string why;
        for (const auto& item : md.items())
          if (why.empty()) why = item.message;
        left_out.push_back(combo.label() + " (" + why + ")");
      }
      return nullptr;
    }
    index[combo.label()] = rows.size();
    rows.push_back(std::move(*r));
    configs.push_back(c);
    Diagnostics wd;
    bench::write_report(args.out, d.report_input(rows, rows.size(), swept_passes(axes), command), wd);
    return &rows.back();
  };
  auto fail = [&]() {
    if (d.interrupted()) return finish_interrupted(d, args.out);
    d.end_progress();
    std::cerr << diags.format() << "fg: a measurement failed\n";
    return kExitInvalid;
  };
  const double budget = args.budget_ms;
  // The best of `candidates`: least error within the budget, else the fastest.
  auto better = [&](const Row& a, const Row& b) {
    const bool ia = bench::row_frame_ms(a) <= budget, ib = bench::row_frame_ms(b) <= budget;
    if (ia != ib) return ia;
    if (!ia) return bench::row_frame_ms(a) < bench::row_frame_ms(b);
    const double ea = bench::row_error(a), eb = bench::row_error(b);
    if (ea != eb) return ea < eb;
    return bench::row_frame_ms(a) < bench::row_frame_ms(b);
  };
  std::size_t per_round = 1;
  for (const auto& a : axes) per_round += a.values.size() - 1;
  d.set_planned(per_round * s.cameras().size());
  if (!measured(current)) {
    if (d.interrupted()) return fail();
    d.end_progress();
    std::cerr << diags.format() << "fg: the graph as written does not build: " << left_out.back() << "\n";
    return kExitInvalid;
  }
  // Coordinate descent: each knob in turn moves to its best value with the others held, until a
  // round moves none.
  for (int round = 0; round < args.rounds; ++round) {
    bool moved = false;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      Config best = current;
      for (const auto& v : axes[i].values) {
        Config c = current;
        c[i] = v;
        const Row* r = measured(c);
        if (!r) {
          if (d.interrupted()) return fail();
          continue;  // does not build with the other knobs as they are
        }
        const Row* best_row = &rows[index[combo_of(best).label()]];
        if (better(*r, *best_row)) best = c;
      }
      if (best != current) current = best, moved = true;
    }
    if (!moved) break;
    d.set_planned((rows.size() + per_round) * s.cameras().size());
  }
  // The choice: the best of everything measured.
  std::size_t choice = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (better(rows[i], rows[choice])) choice = i;
  const Row chosen = rows[choice];
  const bool possible = bench::row_frame_ms(chosen) <= budget;

  // Measured again, afresh, to say whether the budget holds.
  auto again = d.row(chosen.combo, diags, true);
  if (!again) return fail();
  d.end_progress();
  double noise = 0;
  for (const auto& m : again->per_camera) noise = std::max(noise, m.frame_noise_ms);
  const double re_ms = bench::row_frame_ms(*again);
  std::vector<std::string> summary;
  char buf[512];
  int rc = kExitOk;
  if (!possible) {
    std::snprintf(buf, sizeof buf,
                  "The budget of %.3f ms cannot be met: the fastest graph measured takes %.3f ms (re-measured %.3f "
                  "ms). It is offered as tuned.yaml.",
                  budget, bench::row_frame_ms(chosen), re_ms);
    rc = 3;
  } else if (re_ms <= budget) {
    std::snprintf(buf, sizeof buf,
                  "Meets the budget: %.3f ms re-measured against %.3f ms (noise %.3f ms), FLIP %.5f.", re_ms, budget,
                  noise, bench::row_error(chosen));
  } else if (re_ms <= budget + noise) {
    std::snprintf(buf, sizeof buf,
                  "Within the measured noise of the budget: re-measured %.3f ms against %.3f ms, noise %.3f ms "
                  "(first measured %.3f ms).",
                  re_ms, budget, noise, bench::row_frame_ms(chosen));
  } else {
    std::snprintf(buf, sizeof buf,
                  "Does not meet the budget when measured again: %.3f ms against %.3f ms, beyond the noise of %.3f "
                  "ms (first measured %.3f ms).",
                  re_ms, budget, noise, bench::row_frame_ms(chosen));
    rc = 3;
  }
  summary.push_back(buf);
  std::snprintf(buf, sizeof buf, "Chosen: %s (%zu graphs measured).", chosen.combo.label().c_str(), rows.size());
  summary.push_back(buf);
  for (const auto& l : left_out) summary.push_back("Left out: " + l + ".");

  // The tuned graph, each changed param with its measured cost and error.
  std::map<std::string, std::map<std::string, std::pair<std::string, std::string>>> changes;
  const Row& base = rows.front();
  for (const auto& st : chosen.combo.settings) {
    const double pass_ms = bench::row_pass_ms(chosen, st.pass), was_ms = bench::row_pass_ms(base, st.pass);
    std::snprintf(buf, sizeof buf, "fg tune: was %s; pass %.3f ms (was %.3f), frame %.3f ms, FLIP %.5f (was %.5f)",
                  current_value(g, reg, st.pass, st.param).c_str(), pass_ms, was_ms, bench::row_frame_ms(chosen),
                  bench::row_error(chosen), bench::row_error(base));
    changes[st.pass][st.param] = {st.value, buf};
  }
  std::vector<std::string> header = {
      "Tuned by fg tune for a budget of " + fmt_ms(budget) + " ms per frame on " + s.device_name() + ",",
      "scene " + args.scene + ", " + std::to_string(s.size().width) + "x" + std::to_string(s.size().height) +
          ", from " + args.graph + ". " + summary.front()};
  auto yaml_text = tuned_yaml(args.graph, changes, header, diags);
  if (!yaml_text) {
    std::cerr << diags.format();
    return kExitInvalid;
  }
  const std::string tuned_path = args.out + "/tuned.yaml";
  {
    Diagnostics check;
    const std::string tmp = args.out + "/.tuned.check.yaml";
    if (!io::write_text_file(tmp, *yaml_text, check) || !yaml::load_graph_file(tmp, reg, check)) {
      std::filesystem::remove(tmp);
      std::cerr << check.format() << "fg: the tuned graph does not load back; nothing was written\n";
      return kExitInvalid;
    }
    std::filesystem::rename(tmp, tuned_path);
  }
  auto in = d.report_input(rows, rows.size(), swept_passes(axes), command);
  in.highlight = chosen.combo.label();
  in.summary = summary;
  Diagnostics wd;
  if (!bench::write_report(args.out, in, wd)) {
    std::cerr << wd.format();
    return kExitInvalid;
  }
  for (const auto& l : summary) std::cout << l << "\n";
  std::cout << "  " << tuned_path << "\n  " << args.out << "/report.html\n";
  if (const auto v = s.validation_errors(); v > 0) {
    std::cerr << "fg: " << v << " validation error(s)\n";
    return kExitInvalid;
  }
  return rc;
}

}  // namespace fg::cli
