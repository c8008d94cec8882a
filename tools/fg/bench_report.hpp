#pragma once
// What `fg bench` and `fg tune` write: results.csv and results.json (one record per combination
// and camera path), one time-against-error plot per swept pass and one for the whole frame (PNG,
// Pareto front drawn and labelled), and report.html, self-contained (images inlined), with the
// sortable table and each combination's crops of output, reference and error map.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "tools/fg/bench_session.hpp"

namespace fg::cli::bench {

/// One combination with what each camera path gave (in camera order; missing ones not yet run).
struct Row {
  Combination combo;
  std::vector<Measurement> per_camera;
  bool complete(std::size_t cameras) const { return per_camera.size() == cameras; }
};

/// The error `fg tune` minimises and the plots show: the mean FLIP over the ground truths, averaged
/// over the camera paths. NaN when nothing was scored.
double row_error(const Row& r);
/// The whole frame's median GPU ms, averaged over the camera paths.
double row_frame_ms(const Row& r);
/// One pass's ms averaged over the camera paths (NaN when the pass did not run).
double row_pass_ms(const Row& r, const std::string& pass);

nlohmann::ordered_json to_json(const Combination& c, const Measurement& m);
/// Reads back what to_json wrote; false when malformed.
bool from_json(const nlohmann::json& j, Combination& c, Measurement& m);

struct ReportInput {
  std::string title;    ///< "fg bench" or "fg tune"
  std::string command;  ///< the command line, shown at the top
  std::string device, graph, scene;
  std::vector<std::string> cameras;
  Extent2D size;
  int frames = 0;
  double copy_ms = 0;
  std::vector<std::string> references;  ///< ground truth names
  std::vector<std::string> notes;
  std::vector<std::string> swept_passes;  ///< one plot each
  std::vector<Row> rows;
  std::size_t planned = 0;   ///< combinations planned (rows may be fewer while running)
  std::string highlight;     ///< a combination label to mark (fg tune's choice)
  std::string crops_dir;     ///< where the crop files are
  std::vector<std::string> summary;  ///< lines shown under the title (fg tune's verdict)
};

/// Writes results.csv, results.json, plots/ and report.html into `dir`, each atomically. False
/// with an error in `diags`.
bool write_report(const std::string& dir, const ReportInput& in, Diagnostics& diags);

}  // namespace fg::cli::bench
