#include "tools/fg/bench_driver.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "framegraph/core/read.hpp"
#include "framegraph/io/file.hpp"
#include "tools/fg/bench_files.hpp"
#include "tools/fg/bench_log.hpp"

namespace fg::cli::bench {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int s) {
  g_signal.store(s);
  g_stop.store(true);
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

std::string bar(std::size_t done, std::size_t total) {
  const int width = 24;
  const int filled = total ? static_cast<int>(static_cast<double>(width) * static_cast<double>(std::min(done, total)) /
                                              static_cast<double>(total))
                           : 0;
  return '[' + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(width - filled), '.') + "]";
}

std::string first_error(const Diagnostics& d) {
  for (const auto& item : d.items())
    if (item.severity == Severity::error) return item.message;
  return "it failed";
}

}  // namespace

int stop_signal() { return g_signal.load(); }

std::string unknown_type_hint(const Diagnostics& d) {
  for (const auto& item : d.items())
    if (item.severity == Severity::error && item.message.find("has unknown type") != std::string::npos)
      return "fg: a type the graph names is not built in: if a plugin provides it, load it with --plugin LIB.so "
             "(or --allow-plugins to load the graph's own plugins: list)\n";
  return "";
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

int finish_interrupted(Driver& d, const std::string& out) {
  d.end_progress();
  std::cerr << "fg: interrupted; the results so far are in " << out
            << " (run the same command again to resume where it stopped)\n";
  return stop_signal() == SIGTERM ? 143 : 130;
}

Driver::Driver(const BenchArgs& a, const Registry& reg, std::string title, std::string sweep_text)
    : a_(a), reg_(reg), title_(std::move(title)), sweep_(std::move(sweep_text)) {}

bool Driver::interrupted() const { return g_stop.load(); }

std::optional<int> Driver::open(Diagnostics& diags) {
  // Before anything long runs: the references are rendered next.
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  Options o;
  o.graph_path = a_.graph;
  o.scene = a_.scene;
  o.scene_options = a_.scene_options;
  o.cameras = a_.cameras;
  o.camera_speed = a_.camera_speed;
  o.size = a_.size;
  o.frames = a_.frames;
  o.warmup = std::min(3, a_.frames / 4);
  o.time = a_.time == "model" ? TimeSource::model : TimeSource::measured;
  o.gpu = a_.gpu;
  o.references = a_.references.empty() ? std::vector<std::string>{"auto"} : a_.references;
  o.output = a_.output;
  o.sets = a_.sets;
  o.device = a_.device;
  o.validate = a_.validate;
  o.plugins = a_.plugins;
  o.cache_dir = a_.out + "/references";
  o.crops_dir = a_.out + "/crops";
  o.stop = &g_stop;
  o.on_reference = [this](const std::string& what, int done, int total) {
    if (what.empty()) {
      end_progress();
      return;
    }
    std::cerr << "\rreferences " << bar(static_cast<std::size_t>(done), static_cast<std::size_t>(total)) << " " << done
              << "/" << total << "  " << what << "\033[K" << std::flush;
    progress_shown_ = true;
  };
  rounds_ = o.time == TimeSource::model ? 1 : std::max(1, a_.repeat);
  // The folder is checked before the device is opened or anything is written.
  bool usage = false;
  if (!check_out_dir(a_.out, out_files(title_ == kTuneTitle), out_dirs(), a_.force, diags, usage)) {
    std::cerr << diags.format();
    return usage ? kExitUsage : kExitInvalid;
  }
  session_ = std::make_unique<Session>(o, reg_, diags, usage);
  if (!session_->ok()) {
    std::cerr << diags.format();
    return usage ? kExitUsage : kExitInvalid;
  }
  if (const auto rc = open_out(diags)) return rc;
  if (!session_->prepare_references(diags)) {
    if (interrupted()) return finish_interrupted(*this, a_.out);
    end_progress();
    std::cerr << diags.format() << "fg: a reference failed\n";
    return kExitInvalid;
  }
  // The first graph run on a fresh device is slower (shader compiles, first touches of memory,
  // caches): measured times start after one run of the graph as written, which is dropped.
  if (!session_->model()) {
    Diagnostics scratch;
    session_->time_copy();
    session_->time_round(Combination{}, 0, scratch);
    if (interrupted()) return finish_interrupted(*this, a_.out);
  }
  return std::nullopt;
}

std::optional<int> Driver::open_out(Diagnostics& diags) {
  std::error_code ec;
  std::filesystem::create_directories(a_.out, ec);
  if (ec || !std::filesystem::is_directory(a_.out, ec)) {
    std::cerr << "fg: cannot create the output directory '" << a_.out << "': " << ec.message() << "\n";
    return kExitInvalid;
  }
  // Resume only a run of the same configuration; a run of another sweep over it reuses what they
  // share, and says so.
  const std::string id_path = a_.out + "/run.txt";
  log_path_ = a_.out + "/results.jsonl";
  const std::string identity = title_ + "\n" + session_->identity() + "\nrounds " + std::to_string(rounds_) + "\n";
  run_ = digest(identity);
  std::string old;
  if (regular_file_problem(id_path).empty()) {
    Diagnostics rd;
    old = read_bounded(id_path, {1u << 20, "run.txt of fg bench", ""}, rd).value_or("");
  }
  const std::string old_identity = old.substr(0, old.find("sweep "));
  const std::string old_sweep = old.size() > old_identity.size() ? old.substr(old_identity.size() + 6) : "";
  if (!old.empty() && old_identity != identity && !a_.fresh) {
    std::cerr << "fg: " << a_.out << " holds results of another configuration (" << id_path
              << " differs); pass --fresh to discard them, or pick another --out\n";
    return kExitUsage;
  }
  if (a_.fresh || old_identity != identity) {  // only fg's own files go
    ec.clear();
    if (std::filesystem::is_regular_file(log_path_, ec) && !std::filesystem::remove(log_path_, ec) && ec) {
      std::cerr << "fg: cannot remove " << log_path_ << ": " << ec.message() << "\n";
      return kExitInvalid;
    }
    if (!remove_crops(a_.out + "/crops", diags)) {
      std::cerr << diags.format();
      return kExitInvalid;
    }
  }
  if (!io::write_text_file(id_path, identity + "sweep " + sweep_ + "\n", diags) || !load_log(diags)) {
    std::cerr << diags.format();
    return kExitInvalid;
  }
  if (!done_.empty()) {
    std::cerr << "resuming: " << done_.size() << " measurement(s) already in " << log_path_;
    if (!old_sweep.empty() && old_sweep != sweep_ + "\n")
      std::cerr << " (from a run with another sweep: " << old_sweep.substr(0, old_sweep.size() - 1)
                << "; the combinations this sweep shares with it are not measured again)";
    std::cerr << "\n";
  }
  log_.open(log_path_, std::ios::app | std::ios::binary);
  if (!log_) {
    std::cerr << "fg: cannot append to " << log_path_ << "\n";
    return kExitInvalid;
  }
  return std::nullopt;
}

bool Driver::load_log(Diagnostics& diags) {
  std::error_code ec;
  if (!std::filesystem::exists(log_path_, ec)) return true;
  const auto text = read_bounded(log_path_, {kMaxLogBytes, "results log", "start afresh with --fresh"}, diags);
  if (!text) return false;
  ResultsLog log = parse_results_log(*text, run_);
  if (log.changed(*text)) {
    // Cut back to the records accepted, so nothing is appended onto a half-written line.
    if (!io::write_text_file(log_path_, log.kept, diags)) return false;
    std::string dropped;
    if (log.cut) dropped += ", a last line cut short";
    if (log.foreign) dropped += ", " + std::to_string(log.foreign) + " record(s) of another configuration";
    if (log.malformed) dropped += ", " + std::to_string(log.malformed) + " malformed line(s)";
    std::cerr << "fg: " << log_path_ << ": dropped" << dropped.substr(1) << "; kept " << log.done.size()
              << " measurement(s)\n";
  }
  done_ = std::move(log.done);
  return true;
}

void Driver::log(nlohmann::ordered_json j) {
  j["run"] = run_;
  log_ << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  log_.flush();
  if (!log_ && io_error_.empty()) io_error_ = "cannot append to " + log_path_;
}

std::optional<std::vector<int>> Driver::measure(const std::vector<Combination>& combos, Diagnostics& diags,
                                                bool fresh) {
  Session& s = *session_;
  if (fresh) fresh_rows_.clear();
  std::vector<Row>& rows = fresh ? fresh_rows_ : rows_;
  std::vector<int> index(combos.size(), -1);
  std::vector<std::size_t> targets;
  for (std::size_t i = 0; i < combos.size(); ++i) {
    if (interrupted()) return std::nullopt;
    const std::string label = combos[i].label();
    Diagnostics sd;
    const auto sig = s.signature(combos[i], sd);
    if (!sig) {
      failures_[label] = first_error(sd);
      continue;
    }
    std::size_t r = rows.size();
    if (const auto it = by_signature_.find(*sig); !fresh && it != by_signature_.end()) {
      r = it->second;
      // Planned as a combination of its own: it is measured as the row it shares.
      const std::size_t runs = s.cameras().size() * static_cast<std::size_t>(rounds_);
      planned_runs_ = planned_runs_ > runs ? planned_runs_ - runs : 0;
      auto& aliases = rows[r].aliases;
      if (rows[r].combo.label() != label && std::find(aliases.begin(), aliases.end(), label) == aliases.end())
        aliases.push_back(label);
    } else {
      rows.push_back(Row{combos[i], {}, {}});
      if (!fresh) by_signature_[*sig] = r;
    }
    index[i] = static_cast<int>(r);
    if (std::find(targets.begin(), targets.end(), r) == targets.end()) targets.push_back(r);
  }
  std::vector<bool> failed(rows.size(), false);
  const auto& cams = s.cameras();
  // Round 1: each combination run through its frames, scored and timed.
  bool copied = false;
  for (std::size_t r : targets)
    for (std::size_t cam = rows[r].per_camera.size(); cam < cams.size() && !failed[r]; ++cam) {
      Row& row = rows[r];
      if (interrupted()) return std::nullopt;
      if (!fresh)
        if (const auto it = done_.find(log_key(row.combo.label(), cams[cam])); it != done_.end()) {
          row.per_camera.push_back(it->second);
          row.per_camera.back().crops = crops_of(row.combo.label(), cam);
          runs_done_ += it->second.rounds.size();
          continue;
        }
      if (!copied && !s.model()) s.time_copy(), copied = true;
      progress(row.combo.label() + " (" + cams[cam] + ") round 1/" + std::to_string(rounds_));
      const auto t0 = std::chrono::steady_clock::now();
      Diagnostics md;  // the measurement's own: its warnings repeat for every combination
      auto m = s.measure(row.combo, cam, fresh ? "" : crop_stem(row.combo.label(), cams[cam]), md);
      if (!m) {
        if (interrupted()) return std::nullopt;
        failures_[row.combo.label()] = first_error(md);
        for (const auto& item : md.items())
          if (item.severity == Severity::error) diags.add(item);
        failed[r] = true;
        continue;
      }
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++measured_, ++runs_done_;
      if (!fresh) log(to_json(row.combo, *m));
      row.per_camera.push_back(std::move(*m));
      if (!fresh && on_result_) on_result_();
    }
  // The later rounds: the same combinations timed again in the same order, a copy before each.
  for (int k = 1; k < rounds_; ++k) {
    copied = false;
    const int measured_before = measured_;
    for (std::size_t r : targets)
      for (std::size_t cam = 0; cam < rows[r].per_camera.size() && !failed[r]; ++cam) {
        Measurement& m = rows[r].per_camera[cam];
        if (static_cast<int>(m.rounds.size()) > k) continue;
        if (interrupted()) return std::nullopt;
        if (!copied) s.time_copy(), copied = true;
        progress(rows[r].combo.label() + " (" + cams[cam] + ") round " + std::to_string(k + 1) + "/" +
                 std::to_string(rounds_));
        const auto t0 = std::chrono::steady_clock::now();
        Diagnostics md;
        auto round = s.time_round(rows[r].combo, cam, md);
        if (!round) {
          if (interrupted()) return std::nullopt;
          failures_[rows[r].combo.label()] = first_error(md);
          failed[r] = true;
          continue;
        }
        seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++measured_, ++runs_done_;
        if (!fresh) log(round_json(rows[r].combo, m.camera, m.rounds.size(), *round));
        m.rounds.push_back(std::move(*round));
        m.summarise();
      }
    if (!fresh && on_result_ && measured_ > measured_before) on_result_();
  }
  for (std::size_t i = 0; i < combos.size(); ++i)
    if (index[i] >= 0 && failed[static_cast<std::size_t>(index[i])]) index[i] = -1;
  return index;
}

std::vector<std::string> Driver::crops_of(const std::string& label, std::size_t camera) const {
  const std::string stem = crop_stem(label, session_->cameras()[camera]);
  const std::string dir = a_.out + "/crops/";
  std::vector<std::string> names = {stem + "_out.png", "ref_" + std::to_string(camera) + ".png", stem + "_err.png"};
  for (const auto& n : names)
    if (!regular_file_problem(dir + n).empty()) return {};
  return names;
}

void Driver::progress(const std::string& what) {
  const std::size_t total = std::max(planned_runs_, runs_done_ + 1);
  const double per = measured_ ? seconds_ / measured_ : NAN;
  const double eta = per * static_cast<double>(total - runs_done_);
  const std::string label = what.size() > 56 ? what.substr(0, 55) + "~" : what;
  std::cerr << "\r" << bar(runs_done_, total) << " " << runs_done_ << "/" << total << " ETA "
            << (measured_ ? format_duration(eta) : std::string("?")) << "  " << label << "\033[K" << std::flush;
  progress_shown_ = true;
}

void Driver::end_progress() {
  if (progress_shown_) std::cerr << "\n";
  progress_shown_ = false;
}

std::string Driver::noise_note() const {
  if (session_->model()) return "";
  const double spread = copy_spread(rows_);
  if (spread <= 0) return "";
  const auto [within, total] = differences_within(rows_, spread);
  if (within == 0) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "The copy's time moved by %.0f %% between rounds; %zu of the %zu differences between configurations "
                "adjacent in time are smaller than that, so their order is within this machine's noise.",
                100.0 * spread, within, total);
  return buf;
}

bool Driver::write(const std::vector<std::string>& swept, std::size_t planned, const std::string& command,
                   Diagnostics& diags, const std::string& highlight, const std::vector<std::string>& summary,
                   std::optional<double> budget, const std::vector<Row>* extra) {
  ReportInput in;
  in.title = title_;
  in.command = command;
  in.device = session_->device_name();
  in.time = session_->time_name();
  in.graph = a_.graph;
  in.scene = a_.scene;
  in.cameras = session_->cameras();
  in.size = session_->size();
  in.frames = a_.frames;
  in.rounds = rounds_;
  in.copy_ms = session_->copy_ms();
  for (const auto& r : session_->references()) in.references.push_back(r.name());
  in.notes = session_->notes();
  if (const std::string n = noise_note(); !n.empty()) in.notes.push_back(n);
  in.swept_passes = swept;
  in.rows = extra ? *extra : rows_;
  in.planned = planned;
  in.crops_dir = a_.out + "/crops";
  in.highlight = highlight;
  in.summary = summary;
  in.budget_ms = budget;
  spdlog::info("writing the report: {} row(s)", in.rows.size());
  return write_report(a_.out, in, diags);
}

}  // namespace fg::cli::bench
