#pragma once
// What `fg bench` and `fg tune` write: results.csv and results.json (one record per combination
// and camera path), one time-against-error plot per swept pass and one for the whole frame (PNG,
// intervals drawn, the Pareto front joined and numbered as in the table), and report.html,
// self-contained (images inlined), with the sortable table and each combination's crops of
// output, reference and error map.

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tools/fg/bench_session.hpp"
#include "tools/fg/bench_stats.hpp"

namespace fg::cli::bench {

/// One configuration with what each camera path gave (in camera order; missing ones not yet
/// run). Combinations that make the same graph are one row: the first label, the others aliases.
struct Row {
  Combination combo;
  std::vector<std::string> aliases;
  std::vector<Measurement> per_camera;
  bool complete(std::size_t cameras) const { return per_camera.size() == cameras; }
  /// The combination's label, with its aliases: `as written (= taa.blend=0.1)`.
  std::string title() const;
};

/// The error `fg tune` minimises and the plots show: the mean FLIP over the ground truths, averaged
/// over the camera paths. NaN when nothing was scored.
double row_error(const Row& r);
/// The whole frame's median GPU ms, averaged over the camera paths.
double row_frame_ms(const Row& r);
/// Its 95 % interval: the camera paths' bounds, averaged.
Interval row_frame_interval(const Row& r);
/// One pass's ms averaged over the camera paths (NaN when the pass did not run).
double row_pass_ms(const Row& r, const std::string& pass);
Interval row_pass_interval(const Row& r, const std::string& pass);

/// The rows on the Pareto front of time against error, by increasing time: a row is on it only
/// when it is faster, beyond both intervals, than every row at least as accurate (for model
/// times, whose intervals are points, plainly faster). `ms` and `interval` give a row's time.
std::vector<std::size_t> robust_front(const std::vector<const Row*>& rows, const std::function<double(const Row&)>& ms,
                                      const std::function<Interval(const Row&)>& interval);

/// How far the copy's time moved between rounds, relative to its median ((max - min) / median
/// over every measurement's rounds); 0 with fewer than two rounds.
double copy_spread(const std::vector<Row>& rows);
/// The relative differences of frame time between rows adjacent in time that are smaller than
/// `spread` (the rankings the machine's noise can reverse), and how many differences there were.
std::pair<std::size_t, std::size_t> differences_within(const std::vector<Row>& rows, double spread);

nlohmann::ordered_json to_json(const Combination& c, const Measurement& m);
/// One more round of a measurement, as results.jsonl holds it.
nlohmann::ordered_json round_json(const Combination& c, const std::string& camera, std::size_t index, const Round& r);

struct ReportInput {
  std::string title;    ///< "fg bench" or "fg tune"
  std::string command;  ///< the command line, shown at the top
  std::string device, graph, scene;
  std::string time;  ///< "measured" or "model GPU"
  std::vector<std::string> cameras;
  Extent2D size;
  int frames = 0;
  int rounds = 1;
  double copy_ms = 0;
  std::vector<std::string> references;  ///< ground truth names
  std::vector<std::string> notes;
  std::vector<std::string> swept_passes;  ///< one plot each
  std::vector<Row> rows;
  std::size_t planned = 0;   ///< combinations planned (rows may be fewer while running)
  std::string highlight;     ///< a combination label to mark (fg tune's choice)
  std::optional<double> budget_ms;  ///< fg tune's budget, drawn on the frame's plot
  std::string crops_dir;     ///< where the crop files are
  std::vector<std::string> summary;  ///< lines shown under the title (fg tune's verdict)
};

/// Writes results.csv, results.json, plots/ and report.html into `dir`, each atomically. False
/// with an error in `diags`.
bool write_report(const std::string& dir, const ReportInput& in, Diagnostics& diags);

}  // namespace fg::cli::bench
