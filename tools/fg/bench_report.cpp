#include "tools/fg/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "framegraph/core/read.hpp"
#include "framegraph/io/file.hpp"
#include "framegraph/truth/plot.hpp"

namespace fg::cli::bench {
namespace {

// A plot or crop larger than this is not inlined (fg's own are a few KiB).
constexpr std::uint64_t kMaxInlinedBytes = std::uint64_t{64} << 20;

double mean_finite(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : NAN;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += k[(v >> 18) & 63], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[(v >> 18) & 63], out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// An <img> with the PNG at `path` inlined; empty when the file cannot be read.
std::string inline_png(const std::string& path, const std::string& alt, const std::string& cls = "") {
  Diagnostics scratch;  // a missing crop or plot is left out of the report, not an error
  const auto read = read_bounded(path, {kMaxInlinedBytes, "PNG to inline", ""}, scratch);
  if (!read || read->empty()) return "";
  const std::string& bytes = *read;
  return "<img" + (cls.empty() ? std::string() : " class=\"" + cls + "\"") + " alt=\"" + html_escape(alt) +
         "\" title=\"" + html_escape(alt) + "\" src=\"data:image/png;base64," + base64(bytes) + "\">";
}

std::array<std::uint8_t, 3> colour(std::size_t i) {
  static const std::array<std::uint8_t, 3> k[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                                  {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                                  {188, 189, 34},  {23, 190, 207}};
  return k[i % (sizeof k / sizeof k[0])];
}

std::string file_stem(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return o;
}

std::string interval_text(const Interval& i, int decimals) {
  if (!std::isfinite(i.lo) || !std::isfinite(i.hi)) return "";
  if (i.lo == i.hi) return fmt(i.lo, decimals);
  return fmt(i.lo, decimals) + "-" + fmt(i.hi, decimals);
}

}  // namespace

std::string Row::title() const {
  std::string t = combo.label();
  for (const auto& a : aliases) t += " (= " + a + ")";
  return t;
}

double row_error(const Row& r) {
  std::vector<double> per;
  for (const auto& m : r.per_camera) {
    std::vector<double> f;
    for (const auto& s : m.scores) f.push_back(s.flip);
    per.push_back(mean_finite(f));
  }
  return mean_finite(per);
}

double row_frame_ms(const Row& r) {
  std::vector<double> v;
  for (const auto& m : r.per_camera) v.push_back(m.frame_ms);
  return mean_finite(v);
}

Interval row_frame_interval(const Row& r) {
  std::vector<double> lo, hi;
  for (const auto& m : r.per_camera) lo.push_back(m.frame_lo), hi.push_back(m.frame_hi);
  return {mean_finite(lo), mean_finite(hi)};
}

double row_pass_ms(const Row& r, const std::string& pass) {
  std::vector<double> v;
  for (const auto& m : r.per_camera)
    for (const auto& p : m.passes)
      if (p.pass == pass) v.push_back(p.ms);
  return mean_finite(v);
}

Interval row_pass_interval(const Row& r, const std::string& pass) {
  std::vector<double> lo, hi;
  for (const auto& m : r.per_camera)
    for (const auto& p : m.passes)
      if (p.pass == pass) lo.push_back(p.lo), hi.push_back(p.hi);
  return {mean_finite(lo), mean_finite(hi)};
}

std::vector<std::size_t> robust_front(const std::vector<const Row*>& rows, const std::function<double(const Row&)>& ms,
                                      const std::function<Interval(const Row&)>& interval) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double e = row_error(*rows[i]);
    if (!std::isfinite(e) || !std::isfinite(ms(*rows[i]))) continue;
    const Interval a = interval(*rows[i]);
    bool beaten = false;
    for (std::size_t j = 0; j < rows.size() && !beaten; ++j) {
      if (j == i) continue;
      const double ej = row_error(*rows[j]);
      if (!std::isfinite(ej) || ej > e || !std::isfinite(ms(*rows[j]))) continue;
      // Row j is at least as accurate: i stays only if it is faster beyond both intervals (an
      // exact tie in error goes to the first of the two).
      const Interval b = interval(*rows[j]);
      const bool faster = a.lo == a.hi && b.lo == b.hi ? ms(*rows[i]) < ms(*rows[j]) : a.hi < b.lo;
      if (!faster && !(ej == e && j > i && !(ms(*rows[j]) < ms(*rows[i])))) beaten = true;
    }
    if (!beaten) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) { return ms(*rows[a]) < ms(*rows[b]); });
  return front;
}

double copy_spread(const std::vector<Row>& rows) {
  std::vector<double> copies;
  for (const auto& r : rows)
    for (const auto& m : r.per_camera)
      for (const auto& round : m.rounds)
        if (round.copy_ms > 0) copies.push_back(round.copy_ms);
  std::sort(copies.begin(), copies.end());
  copies.erase(std::unique(copies.begin(), copies.end()), copies.end());
  if (copies.size() < 2) return 0;
  const double med = median_of(copies);
  return med > 0 ? (copies.back() - copies.front()) / med : 0;
}

std::pair<std::size_t, std::size_t> differences_within(const std::vector<Row>& rows, double spread) {
  std::vector<double> t;
  for (const auto& r : rows)
    if (!r.per_camera.empty() && std::isfinite(row_frame_ms(r))) t.push_back(row_frame_ms(r));
  std::sort(t.begin(), t.end());
  std::size_t within = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i - 1] > 0 && (t[i] - t[i - 1]) / t[i - 1] < spread) ++within;
  return {within, t.size() > 1 ? t.size() - 1 : 0};
}

nlohmann::ordered_json to_json(const Combination& c, const Measurement& m) {
  nlohmann::ordered_json j;
  j["record"] = "measurement";
  j["combination"] = c.label();
  nlohmann::ordered_json settings = nlohmann::ordered_json::array();
  for (const auto& s : c.settings) settings.push_back({{"pass", s.pass}, {"param", s.param}, {"value", s.value}});
  j["settings"] = settings;
  j["camera"] = m.camera;
  j["time"] = m.time;
  j["frame_ms"] = num(m.frame_ms);
  j["frame_ms_interval"] = {num(m.frame_lo), num(m.frame_hi)};
  j["memory_bytes"] = m.memory_bytes;
  j["copy_ms"] = num(m.copy_ms);
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  for (const auto& p : m.passes)
    passes.push_back({{"pass", p.pass},
                      {"type", p.type},
                      {"ms", num(p.ms)},
                      {"ms_interval", {num(p.lo), num(p.hi)}},
                      {"copy_ratio", num(p.copy_ratio)}});
  j["passes"] = passes;
  nlohmann::ordered_json rounds = nlohmann::ordered_json::array();
  for (const auto& r : m.rounds) {
    nlohmann::ordered_json ms = nlohmann::ordered_json::array();
    for (double x : r.pass_ms) ms.push_back(nlohmann::ordered_json(num(x)));
    rounds.push_back({{"passes_ms", ms}, {"copy_ms", num(r.copy_ms)}});
  }
  j["rounds"] = rounds;
  nlohmann::ordered_json scores = nlohmann::ordered_json::array();
  for (const auto& s : m.scores) {
    nlohmann::ordered_json sj{{"reference", s.reference},
                              {"resource", s.resource},
                              {"psnr_db", num(s.psnr)},
                              {"ssim", num(s.ssim)},
                              {"flip", num(s.flip)},
                              {"temporal_error", num(s.temporal)},
                              {"pixel_share", num(s.pixel_share)}};
    if (s.reference == "mirror") {
      sj["coverage"] = num(s.coverage);
      sj["covered_psnr_db"] = num(s.covered_psnr);
      sj["covered_flip"] = num(s.covered_flip);
      for (const auto& [key, member] : kWholeFloorFields) sj[key] = num(s.*member);
    }
    scores.push_back(sj);
  }
  j["scores"] = scores;
  j["crops"] = m.crops;
  return j;
}

nlohmann::ordered_json round_json(const Combination& c, const std::string& camera, std::size_t index, const Round& r) {
  nlohmann::ordered_json ms = nlohmann::ordered_json::array();
  for (double x : r.pass_ms) ms.push_back(nlohmann::ordered_json(num(x)));
  return {{"record", "round"}, {"combination", c.label()}, {"camera", camera},
          {"round", index},    {"passes_ms", ms},          {"copy_ms", num(r.copy_ms)}};
}

namespace {

// The passes that ran, in schedule order of the first measurement.
std::vector<std::string> pass_names(const std::vector<const Row*>& rows) {
  std::vector<std::string> names;
  for (const auto* r : rows)
    for (const auto& p : r->per_camera.front().passes)
      if (std::find(names.begin(), names.end(), p.pass) == names.end()) names.push_back(p.pass);
  return names;
}

std::string results_csv(const ReportInput& in, const std::vector<const Row*>& rows) {
  const auto names = pass_names(rows);
  std::ostringstream csv;
  csv << "combination,camera,time,rounds,frame_ms,frame_ms_lo,frame_ms_hi,frame_copy_ratio,memory_bytes";
  for (const auto& p : names) csv << "," << csv_field(p + "_ms") << "," << csv_field(p + "_copy_ratio");
  for (const auto& ref : in.references) {
    for (const char* k : {"psnr_db", "ssim", "flip", "temporal_error", "pixel_share"}) csv << "," << csv_field(ref + "_" + k);
    if (ref == "mirror") {
      for (const char* k : {"coverage", "covered_psnr_db", "covered_flip"}) csv << "," << csv_field(ref + "_" + k);
      for (const auto& f : kWholeFloorFields) csv << "," << csv_field(ref + "_" + f.first);
    }
  }
  csv << "\n";
  for (const auto* r : rows)
    for (const auto& m : r->per_camera) {
      csv << csv_field(r->title()) << "," << csv_field(m.camera) << "," << csv_field(m.time) << "," << m.rounds.size()
          << "," << fmt(m.frame_ms, 4) << "," << fmt(m.frame_lo, 4) << "," << fmt(m.frame_hi, 4) << ","
          << fmt(m.copy_ms > 0 ? m.frame_ms / m.copy_ms : NAN, 3) << "," << m.memory_bytes;
      for (const auto& p : names) {
        const auto it = std::find_if(m.passes.begin(), m.passes.end(), [&](const PassTime& t) { return t.pass == p; });
        csv << "," << (it == m.passes.end() ? "" : fmt(it->ms, 4)) << ","
            << (it == m.passes.end() ? "" : fmt(it->copy_ratio, 3));
      }
      for (const auto& ref : in.references) {
        const auto it =
            std::find_if(m.scores.begin(), m.scores.end(), [&](const Score& s) { return s.reference == ref; });
        const bool mirror = ref == "mirror";
        if (it == m.scores.end()) {
          csv << (mirror ? ",,,,,,,,,,,,,," : ",,,,,");
          continue;
        }
        csv << "," << fmt(it->psnr, 3) << "," << fmt(it->ssim, 5) << "," << fmt(it->flip, 6) << ","
            << fmt(it->temporal, 6) << "," << fmt(it->pixel_share, 4);
        if (mirror) {
          csv << "," << fmt(it->coverage, 4) << "," << fmt(it->covered_psnr, 3) << "," << fmt(it->covered_flip, 6);
          for (const auto& f : kWholeFloorFields) csv << "," << fmt((*it).*f.second, 6);
        }
      }
      csv << "\n";
    }
  return csv.str();
}

std::string results_json(const ReportInput& in, const std::vector<const Row*>& rows,
                         const std::vector<std::size_t>& front) {
  nlohmann::ordered_json doc;
  doc["tool"] = in.title;
  doc["command"] = in.command;
  doc["device"] = in.device;
  doc["time"] = in.time;
  doc["graph"] = in.graph;
  doc["scene"] = in.scene;
  doc["cameras"] = in.cameras;
  doc["size"] = {in.size.width, in.size.height};
  doc["frames"] = in.frames;
  doc["rounds"] = in.rounds;
  doc["copy_ms"] = num(in.copy_ms);
  doc["copy"] = in.time == "measured"
                    ? "a compute copy of an rgba16f image of the output's size, timed as the passes are"
                    : "the copy shader moving an rgba16f image of the output's size, modelled";
  doc["interval"] = "95 %: percentile bootstrap of the median over the rounds (2000 resamples, fixed seed)";
  doc["references"] = in.references;
  doc["notes"] = in.notes;
  doc["combinations_planned"] = in.planned;
  doc["combinations_done"] =
      std::count_if(in.rows.begin(), in.rows.end(), [&](const Row& r) { return r.complete(in.cameras.size()); });
  if (!in.highlight.empty()) doc["chosen"] = in.highlight;
  if (in.budget_ms) doc["budget_ms"] = *in.budget_ms;
  if (!in.summary.empty()) doc["summary"] = in.summary;
  nlohmann::ordered_json f = nlohmann::ordered_json::array();
  for (std::size_t i : front) f.push_back(rows[i]->combo.label());
  doc["pareto_front"] = f;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto* r : rows)
    for (const auto& m : r->per_camera) {
      auto j = to_json(r->combo, m);
      j.erase("record");
      if (!r->aliases.empty()) j["same_graph_as"] = r->aliases;
      results.push_back(j);
    }
  doc["results"] = results;
  return doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

struct PlotFile {
  std::string file, title;
};

// The whole frame, then each swept pass; x its GPU ms (with its interval), y the error fg tune minimises.
std::optional<std::vector<PlotFile>> write_plots(const std::string& dir, const ReportInput& in,
                                                const std::vector<const Row*>& rows, Diagnostics& diags) {
  std::error_code ec;
  std::filesystem::create_directories(dir + "/plots", ec);
  if (ec || !std::filesystem::is_directory(dir + "/plots", ec)) {
    diags.error({dir + "/plots", 0, 0}, "cannot make the plots folder" + (ec ? ": " + ec.message() : std::string()),
                "move what is there away, or pick another --out");
    return std::nullopt;
  }
  std::vector<PlotFile> plots;
  std::vector<std::string> subjects{""};
  for (const auto& p : in.swept_passes) subjects.push_back(p);
  for (const auto& subject : subjects) {
    auto ms = [&](const Row& r) { return subject.empty() ? row_frame_ms(r) : row_pass_ms(r, subject); };
    auto iv = [&](const Row& r) { return subject.empty() ? row_frame_interval(r) : row_pass_interval(r, subject); };
    std::vector<fg::bench::PlotPoint> pts;
    int chosen = -1;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Interval v = iv(*rows[i]);
      pts.push_back({ms(*rows[i]), row_error(*rows[i]), rows[i]->title(), colour(i), v.lo, v.hi});
      if (!in.highlight.empty() && rows[i]->combo.label() == in.highlight) chosen = static_cast<int>(i);
    }
    if (pts.empty()) continue;
    fg::bench::PlotAxes axes;
    axes.x_title = (subject.empty() ? std::string("whole frame") : "pass " + subject) + ", gpu ms (" + in.time + ")";
    axes.y_title = "flip, mean over ground truths";
    axes.lower_is_better = true;
    axes.label_front = true;
    axes.front = robust_front(rows, ms, iv);
    axes.chosen = chosen;
    if (subject.empty() && in.budget_ms) axes.budget = *in.budget_ms;
    const std::string file = "plots/" + (subject.empty() ? std::string("frame") : "pass_" + file_stem(subject)) + ".png";
    fg::bench::scatter_plot(dir + "/" + file, pts, axes);
    if (const std::string why = regular_file_problem(dir + "/" + file); !why.empty()) {
      diags.error({dir + "/" + file, 0, 0}, "cannot write the plot: " + why, "move what is there away");
      return std::nullopt;
    }
    plots.push_back({file, subject.empty() ? "Whole frame" : "Pass " + subject});
  }
  return plots;
}

std::string report_html(const ReportInput& in, const std::vector<const Row*>& rows, const std::vector<PlotFile>& plots,
                        const std::vector<std::size_t>& front, const std::string& dir) {
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(in.title) << ": "
    << html_escape(in.graph) << "</title>\n<style>\n"
    << "body{font-family:system-ui,sans-serif;margin:24px;color:#222}table{border-collapse:collapse;font-size:13px}"
       "th,td{border:1px solid #ccc;padding:3px 6px;text-align:right}th{background:#eee;cursor:pointer;"
       "user-select:none}td.l,th.l{text-align:left}tr.chosen td{background:#fff3c4}td.crops{white-space:nowrap}img.crop{image-rendering:"
       "pixelated;width:128px;margin-right:2px}.plots img{margin:4px;border:1px solid #ddd}code{background:#f4f4f4;"
       "padding:1px 4px}.meta{color:#555}\n</style></head><body>\n";
  h << "<h1>" << html_escape(in.title) << ": " << html_escape(in.graph) << "</h1>\n";
  h << "<p class=\"meta\"><code>" << html_escape(in.command) << "</code></p>\n";
  h << "<p class=\"meta\">device " << html_escape(in.device) << "; time " << html_escape(in.time) << "; scene "
    << html_escape(in.scene) << "; camera";
  for (const auto& c : in.cameras) h << " " << html_escape(c);
  h << "; " << in.size.width << "x" << in.size.height << "; " << in.frames << " frames per run, " << in.rounds
    << " round(s); same-bytes copy " << fmt(in.copy_ms, 4) << " ms; ground truth";
  for (const auto& r : in.references) h << " " << html_escape(r);
  h << "; " << rows.size() << " of " << in.planned << " combinations measured.</p>\n";
  for (const auto& s : in.summary) h << "<p><b>" << html_escape(s) << "</b></p>\n";
  if (!in.notes.empty()) {
    h << "<ul>\n";
    for (const auto& n : in.notes) h << "<li>" << html_escape(n) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2>Time against error</h2>\n<p>GPU time is the median over the rounds of each round's median over its timed "
       "frames (measured: timestamps, passes serialised, rounds interleaved across the combinations; model: the cost "
       "model's), with a 95 % interval (percentile bootstrap of the median over the rounds) as a bar; error is the "
       "mean FLIP against the ground truths, averaged over the camera paths. The grey line joins the Pareto front: a "
       "setting is on it only when it is faster, beyond both intervals, than every setting at least as accurate. "
       "Numbers are the table's.</p>\n<div class=\"plots\">\n";
  for (const auto& p : plots) h << inline_png(dir + "/" + p.file, p.title + " (" + p.file + ")", "plot") << "\n";
  h << "</div>\n<h2>Results</h2>\n<p>Click a heading to sort. Crops (first camera path, last frame): output, "
       "ground truth, FLIP error map.</p>\n";
  h << "<table id=\"results\"><thead><tr><th data-type=\"number\">#</th>"
       "<th class=\"l\" data-type=\"text\">combination</th>"
       "<th>frame ms</th><th class=\"l\" data-type=\"text\">95 % interval</th><th>frame / copy</th><th>front</th>";
  for (const auto& p : in.swept_passes) h << "<th>" << html_escape(p) << " ms</th>";
  h << "<th>memory MiB</th>";
  for (const auto& r : in.references) {
    // The mirror's first scores are over its present mask; the whole floor's follow them.
    const std::string over = r == "mirror" ? " (present mask)" : "";
    h << "<th>" << html_escape(r) << " PSNR dB" << over << "</th><th>" << html_escape(r) << " SSIM</th><th>"
      << html_escape(r) << " FLIP" << over << "</th><th>" << html_escape(r) << " temporal</th>";
    if (r == "mirror")
      h << "<th>mirror coverage (present mask)</th><th>covered PSNR dB</th><th>covered FLIP</th>"
           "<th>whole floor PSNR dB</th><th>whole floor FLIP</th><th>whole floor coverage</th>";
  }
  h << "<th class=\"l\" data-type=\"none\">crops</th></tr></thead>\n<tbody>\n";
  for (std::size_t ri = 0; ri < rows.size(); ++ri) {
    const Row* r = rows[ri];
    const std::string label = r->combo.label();
    h << "<tr class=\"row" << (label == in.highlight ? " chosen" : "") << "\"><td>" << ri + 1 << "</td><td class=\"l\">"
      << html_escape(r->title()) << (label == in.highlight ? " (chosen)" : "") << "</td>";
    std::vector<double> ratios;  // against the copy of the run that measured each
    for (const auto& m : r->per_camera) ratios.push_back(m.copy_ms > 0 ? m.frame_ms / m.copy_ms : NAN);
    h << "<td>" << fmt(row_frame_ms(*r), 3) << "</td><td class=\"l\">" << interval_text(row_frame_interval(*r), 3)
      << "</td><td>" << fmt(mean_finite(ratios), 2) << "</td><td>"
      << (std::find(front.begin(), front.end(), ri) != front.end() ? "*" : "") << "</td>";
    for (const auto& p : in.swept_passes) h << "<td>" << fmt(row_pass_ms(*r, p), 3) << "</td>";
    std::vector<double> mem;
    for (const auto& m : r->per_camera) mem.push_back(static_cast<double>(m.memory_bytes) / (1024.0 * 1024.0));
    h << "<td>" << fmt(mean_finite(mem), 2) << "</td>";
    for (const auto& ref : in.references) {
      std::vector<double> psnr, ssim, flip, temporal, cov, cpsnr, cflip, fpsnr, fflip, fcov;
      for (const auto& m : r->per_camera)
        for (const auto& s : m.scores)
          if (s.reference == ref) {
            psnr.push_back(s.psnr), ssim.push_back(s.ssim), flip.push_back(s.flip), temporal.push_back(s.temporal);
            cov.push_back(s.coverage), cpsnr.push_back(s.covered_psnr), cflip.push_back(s.covered_flip);
            fpsnr.push_back(s.floor_psnr), fflip.push_back(s.floor_flip), fcov.push_back(s.floor_coverage);
          }
      h << "<td>" << fmt(mean_finite(psnr), 2) << "</td><td>" << fmt(mean_finite(ssim), 4) << "</td><td>"
        << fmt(mean_finite(flip), 5) << "</td><td>" << fmt(mean_finite(temporal), 5) << "</td>";
      if (ref == "mirror")
        h << "<td>" << fmt(mean_finite(cov), 3) << "</td><td>" << fmt(mean_finite(cpsnr), 2) << "</td><td>"
          << fmt(mean_finite(cflip), 5) << "</td><td>" << fmt(mean_finite(fpsnr), 2) << "</td><td>"
          << fmt(mean_finite(fflip), 5) << "</td><td>" << fmt(mean_finite(fcov), 3) << "</td>";
    }
    h << "<td class=\"l crops\">";
    const auto& crops = r->per_camera.front().crops;
    static const char* kWhat[] = {"output", "ground truth", "error map"};
    for (std::size_t k = 0; k < crops.size() && k < 3; ++k)
      h << inline_png(in.crops_dir + "/" + crops[k], label + ": " + kWhat[k], "crop");
    h << "</td></tr>\n";
  }
  h << "</tbody></table>\n";
  h << "<script>\n"
       "document.querySelectorAll('#results th').forEach(function(th, col) {\n"
       "  if (th.dataset.type === 'none') return;\n"
       "  th.addEventListener('click', function() {\n"
       "    var body = document.querySelector('#results tbody');\n"
       "    var rows = Array.from(body.rows), asc = th.dataset.dir !== 'asc';\n"
       "    th.dataset.dir = asc ? 'asc' : 'desc';\n"
       "    var text = th.dataset.type === 'text';\n"
       "    rows.sort(function(a, b) {\n"
       "      var x = a.cells[col].textContent, y = b.cells[col].textContent;\n"
       "      if (text) return asc ? x.localeCompare(y) : y.localeCompare(x);\n"
       "      var u = x === '' ? Infinity : parseFloat(x), v = y === '' ? Infinity : parseFloat(y);\n"
       "      return asc ? u - v : v - u;\n"
       "    });\n"
       "    rows.forEach(function(r) { body.appendChild(r); });\n"
       "  });\n"
       "});\n"
       "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace

bool write_report(const std::string& dir, const ReportInput& in, Diagnostics& diags) {
  std::vector<const Row*> rows;
  for (const auto& r : in.rows)
    if (!r.per_camera.empty()) rows.push_back(&r);
  const auto front = robust_front(rows, row_frame_ms, row_frame_interval);
  if (!io::write_text_file(dir + "/results.csv", results_csv(in, rows), diags) ||
      !io::write_text_file(dir + "/results.json", results_json(in, rows, front), diags))
    return false;
  const auto plots = write_plots(dir, in, rows, diags);
  return plots && io::write_text_file(dir + "/report.html", report_html(in, rows, *plots, front, dir), diags);
}

}  // namespace fg::cli::bench
