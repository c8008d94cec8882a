#pragma once
// The measuring loop `fg bench` and `fg tune` share: the session, the output directory and its
// resumable log (results.jsonl), combinations measured in interleaved rounds (A B C, A B C, ...;
// the first round also scores each one), identical graphs measured once, the report rewritten as
// results come, and a progress line on stderr. SIGINT and SIGTERM stop it between runs; what was
// written stays valid and the same command resumes.

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/fg/bench_report.hpp"
#include "tools/fg/bench_session.hpp"
#include "tools/fg/commands.hpp"

namespace fg::cli::bench {

/// results.jsonl larger than this is refused on resuming (10000 measurements take some 40 MiB).
inline constexpr std::uint64_t kMaxLogBytes = std::uint64_t{1} << 30;

class Driver {
 public:
  Driver(const BenchArgs& a, const Registry& reg, std::string title, std::string sweep_text);

  /// Installs the signal handlers, sets up the session (its references rendered ahead, with a
  /// progress line) and the output directory, and reads back what an earlier run of the same
  /// configuration measured. An exit code when that fails or is interrupted.
  std::optional<int> open(Diagnostics& diags);

  Session& session() { return *session_; }
  bool interrupted() const;
  int rounds() const { return rounds_; }

  /// Measures `combos` on every camera path: each is scored and timed in the first round, timed
  /// again in each later round, the rounds interleaved across them, a copy timed before each
  /// round. Combinations that make the same graph share one row. Returns each combination's row
  /// in rows() (-1: it does not build, why in `failures()`); nullopt when interrupted. With
  /// `fresh`, nothing is read back or logged, and the rows are new ones, in fresh_rows().
  std::optional<std::vector<int>> measure(const std::vector<Combination>& combos, Diagnostics& diags,
                                          bool fresh = false);
  const std::vector<Row>& rows() const { return rows_; }
  const std::vector<Row>& fresh_rows() const { return fresh_rows_; }
  const std::map<std::string, std::string>& failures() const { return failures_; }
  /// Why results.jsonl could not be appended to; empty when every record was written.
  const std::string& io_error() const { return io_error_; }

  /// Called after each run this process makes (not after those read back): to rewrite the report.
  void on_result(std::function<void()> f) { on_result_ = std::move(f); }
  /// Runs still to come (for the progress line and its ETA); grows as tune plans more.
  void plan(std::size_t combinations) { planned_runs_ += combinations * session_->cameras().size() * rounds_; }
  /// What is left to run is `combinations` more (fg tune's next round, planned whole).
  void replan(std::size_t combinations) {
    planned_runs_ = runs_done_ + combinations * session_->cameras().size() * rounds_;
  }
  void end_progress();
  /// Writes the report of rows() (or of `extra`), the given fields on top of the session's.
  bool write(const std::vector<std::string>& swept, std::size_t planned, const std::string& command, Diagnostics& diags,
             const std::string& highlight = "", const std::vector<std::string>& summary = {},
             std::optional<double> budget = std::nullopt, const std::vector<Row>* extra = nullptr);
  /// The note on the copy's spread against the differences being ranked; empty when there is none.
  std::string noise_note() const;

 private:
  void progress(const std::string& what);
  /// The output folder: made, its run.txt compared and written, results.jsonl read back.
  std::optional<int> open_out(Diagnostics& diags);
  void log(nlohmann::ordered_json j);
  bool load_log(Diagnostics& diags);
  /// The crop files of a measurement read back (derived from its configuration, never from the
  /// log); empty when they are not all there.
  std::vector<std::string> crops_of(const std::string& label, std::size_t camera) const;

  const BenchArgs& a_;
  const Registry& reg_;
  std::string title_, sweep_;
  int rounds_ = 1;
  std::unique_ptr<Session> session_;
  std::map<std::string, Measurement> done_;  // read back from the log: label + camera -> measurement
  std::map<std::string, std::size_t> by_signature_;
  std::map<std::string, std::string> failures_;
  std::vector<Row> rows_, fresh_rows_;
  std::ofstream log_;
  std::string log_path_, run_;  // results.jsonl, and the digest of the run's identity its records carry
  std::string io_error_;        // the first failure to append to the log
  std::size_t planned_runs_ = 0, runs_done_ = 0;
  int measured_ = 0;
  double seconds_ = 0;
  bool progress_shown_ = false;
  std::function<void()> on_result_;
};

/// The signal that stopped the run (SIGINT or SIGTERM), 0 when none.
int stop_signal();
/// Exit status and message for an interrupted run: 130 (SIGINT) or 143 (SIGTERM).
int finish_interrupted(Driver& d, const std::string& out);
/// A line saying to pass --plugin when `d` has a graph's unknown type; empty otherwise.
std::string unknown_type_hint(const Diagnostics& d);
/// The command line as one string, arguments with spaces quoted.
std::string join_command(int argc, char** argv);

}  // namespace fg::cli::bench
