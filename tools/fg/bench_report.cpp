#include "tools/fg/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "framegraph/io/file.hpp"
#include "tools/bench/plot.hpp"

namespace fg::cli::bench {
namespace {

double mean_finite(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : NAN;
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double num_of(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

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
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return "";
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

}  // namespace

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

double row_pass_ms(const Row& r, const std::string& pass) {
  std::vector<double> v;
  for (const auto& m : r.per_camera)
    for (const auto& p : m.passes)
      if (p.pass == pass) v.push_back(p.ms);
  return mean_finite(v);
}

nlohmann::ordered_json to_json(const Combination& c, const Measurement& m) {
  nlohmann::ordered_json j;
  j["combination"] = c.label();
  nlohmann::ordered_json settings = nlohmann::ordered_json::array();
  for (const auto& s : c.settings) settings.push_back({{"pass", s.pass}, {"param", s.param}, {"value", s.value}});
  j["settings"] = settings;
  j["camera"] = m.camera;
  j["frame_ms"] = num(m.frame_ms);
  j["frame_noise_ms"] = num(m.frame_noise_ms);
  j["memory_bytes"] = m.memory_bytes;
  j["copy_ms"] = num(m.copy_ms);
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  for (const auto& p : m.passes)
    passes.push_back({{"pass", p.pass}, {"type", p.type}, {"ms", num(p.ms)}, {"copy_ratio", num(p.copy_ratio)}});
  j["passes"] = passes;
  nlohmann::ordered_json scores = nlohmann::ordered_json::array();
  for (const auto& s : m.scores)
    scores.push_back({{"reference", s.reference},
                      {"resource", s.resource},
                      {"psnr_db", num(s.psnr)},
                      {"ssim", num(s.ssim)},
                      {"flip", num(s.flip)},
                      {"temporal_error", num(s.temporal)},
                      {"pixel_share", num(s.pixel_share)}});
  j["scores"] = scores;
  j["crops"] = m.crops;
  return j;
}

bool from_json(const nlohmann::json& j, Combination& c, Measurement& m) {
  try {
    c = {};
    m = {};
    for (const auto& s : j.at("settings"))
      c.settings.push_back({s.at("pass").get<std::string>(), s.at("param").get<std::string>(),
                            s.at("value").get<std::string>()});
    m.camera = j.at("camera").get<std::string>();
    m.frame_ms = num_of(j.at("frame_ms"));
    m.frame_noise_ms = num_of(j.at("frame_noise_ms"));
    m.memory_bytes = j.at("memory_bytes").get<std::uint64_t>();
    m.copy_ms = num_of(j.at("copy_ms"));
    for (const auto& p : j.at("passes"))
      m.passes.push_back({p.at("pass").get<std::string>(), p.at("type").get<std::string>(), num_of(p.at("ms")),
                          num_of(p.at("copy_ratio"))});
    for (const auto& s : j.at("scores"))
      m.scores.push_back({s.at("reference").get<std::string>(), s.at("resource").get<std::string>(),
                          num_of(s.at("psnr_db")), num_of(s.at("ssim")), num_of(s.at("flip")),
                          num_of(s.at("temporal_error")), num_of(s.at("pixel_share"))});
    m.crops = j.at("crops").get<std::vector<std::string>>();
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

bool write_report(const std::string& dir, const ReportInput& in, Diagnostics& diags) {
  std::vector<const Row*> rows;
  for (const auto& r : in.rows)
    if (!r.per_camera.empty()) rows.push_back(&r);

  // The passes that ran, in schedule order of the first measurement.
  std::vector<std::string> pass_names;
  for (const auto* r : rows)
    for (const auto& p : r->per_camera.front().passes)
      if (std::find(pass_names.begin(), pass_names.end(), p.pass) == pass_names.end()) pass_names.push_back(p.pass);

  // results.csv: one line per combination and camera path.
  std::ostringstream csv;
  csv << "combination,camera,frame_ms,frame_copy_ratio,memory_bytes";
  for (const auto& p : pass_names) csv << "," << csv_field(p + "_ms") << "," << csv_field(p + "_copy_ratio");
  for (const auto& ref : in.references)
    for (const char* k : {"psnr_db", "ssim", "flip", "temporal_error", "pixel_share"}) csv << "," << csv_field(ref + "_" + k);
  csv << "\n";
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto* r : rows)
    for (const auto& m : r->per_camera) {
      csv << csv_field(r->combo.label()) << "," << csv_field(m.camera) << "," << fmt(m.frame_ms, 4) << ","
          << fmt(m.copy_ms > 0 ? m.frame_ms / m.copy_ms : NAN, 3) << "," << m.memory_bytes;
      for (const auto& p : pass_names) {
        const auto it = std::find_if(m.passes.begin(), m.passes.end(), [&](const PassTime& t) { return t.pass == p; });
        csv << "," << (it == m.passes.end() ? "" : fmt(it->ms, 4)) << ","
            << (it == m.passes.end() ? "" : fmt(it->copy_ratio, 3));
      }
      for (const auto& ref : in.references) {
        const auto it =
            std::find_if(m.scores.begin(), m.scores.end(), [&](const Score& s) { return s.reference == ref; });
        if (it == m.scores.end()) {
          csv << ",,,,,";
          continue;
        }
        csv << "," << fmt(it->psnr, 3) << "," << fmt(it->ssim, 5) << "," << fmt(it->flip, 6) << ","
            << fmt(it->temporal, 6) << "," << fmt(it->pixel_share, 4);
      }
      csv << "\n";
      results.push_back(to_json(r->combo, m));
    }
  nlohmann::ordered_json doc;
  doc["tool"] = in.title;
  doc["command"] = in.command;
  doc["device"] = in.device;
  doc["graph"] = in.graph;
  doc["scene"] = in.scene;
  doc["cameras"] = in.cameras;
  doc["size"] = {in.size.width, in.size.height};
  doc["frames"] = in.frames;
  doc["copy_ms"] = num(in.copy_ms);
  doc["copy"] = "a compute copy of an rgba16f image of the output's size, timed as the passes are";
  doc["references"] = in.references;
  doc["notes"] = in.notes;
  doc["combinations_planned"] = in.planned;
  doc["combinations_done"] = std::count_if(in.rows.begin(), in.rows.end(),
                                           [&](const Row& r) { return r.complete(in.cameras.size()); });
  if (!in.highlight.empty()) doc["chosen"] = in.highlight;
  if (!in.summary.empty()) doc["summary"] = in.summary;
  doc["results"] = results;
  if (!io::write_text_file(dir + "/results.csv", csv.str(), diags) ||
      !io::write_text_file(dir + "/results.json",
                             doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", diags))
    return false;

  // Plots: the whole frame, then each swept pass; x its GPU ms, y the error fg tune minimises.
  std::error_code ec;
  std::filesystem::create_directories(dir + "/plots", ec);
  struct PlotFile {
    std::string file, title;
  };
  std::vector<PlotFile> plots;
  std::vector<std::string> subjects{""};
  for (const auto& p : in.swept_passes) subjects.push_back(p);
  for (const auto& subject : subjects) {
    std::vector<fg::bench::PlotPoint> pts;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double x = subject.empty() ? row_frame_ms(*rows[i]) : row_pass_ms(*rows[i], subject);
      pts.push_back({x, row_error(*rows[i]), rows[i]->combo.label(), colour(i)});
    }
    if (pts.empty()) continue;
    fg::bench::PlotAxes axes;
    axes.x_title = subject.empty() ? "whole frame, gpu ms" : "pass " + subject + ", gpu ms";
    axes.y_title = "flip, mean over ground truths";
    axes.lower_is_better = true;
    axes.label_front = true;
    axes.y_decimals = 4;
    double xmax = 0;
    for (const auto& p : pts)
      if (std::isfinite(p.x)) xmax = std::max(xmax, p.x);
    axes.x_decimals = xmax < 1 ? 3 : xmax < 10 ? 2 : 1;
    const std::string file = "plots/" + (subject.empty() ? std::string("frame") : "pass_" + file_stem(subject)) + ".png";
    fg::bench::scatter_plot(dir + "/" + file, pts, axes);
    plots.push_back({file, subject.empty() ? "Whole frame" : "Pass " + subject});
  }

  // report.html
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
  h << "<p class=\"meta\">device " << html_escape(in.device) << "; scene " << html_escape(in.scene) << "; camera";
  for (const auto& c : in.cameras) h << " " << html_escape(c);
  h << "; " << in.size.width << "x" << in.size.height << "; " << in.frames
    << " frames per measurement; same-bytes copy " << fmt(in.copy_ms, 3) << " ms; ground truth";
  for (const auto& r : in.references) h << " " << html_escape(r);
  h << "; " << rows.size() << " of " << in.planned << " combinations measured.</p>\n";
  for (const auto& s : in.summary) h << "<p><b>" << html_escape(s) << "</b></p>\n";
  if (!in.notes.empty()) {
    h << "<ul>\n";
    for (const auto& n : in.notes) h << "<li>" << html_escape(n) << "</li>\n";
    h << "</ul>\n";
  }
  h << "<h2>Time against error</h2>\n<p>GPU time is the median over the timed frames (timestamps, passes "
       "serialised); error is the mean FLIP against the ground truths, averaged over the camera paths. The grey "
       "line joins the Pareto front: the settings no other beats on both; their numbers are the table's.</p>\n<div class=\"plots\">\n";
  for (const auto& p : plots) h << inline_png(dir + "/" + p.file, p.title + " (" + p.file + ")", "plot") << "\n";
  h << "</div>\n<h2>Results</h2>\n<p>Click a heading to sort. Crops (first camera path, last frame): output, "
       "ground truth, FLIP error map.</p>\n";
  h << "<table id=\"results\"><thead><tr><th data-type=\"number\">#</th>"
       "<th class=\"l\" data-type=\"text\">combination</th>"
       "<th>frame ms</th><th>frame / copy</th>";
  for (const auto& p : in.swept_passes) h << "<th>" << html_escape(p) << " ms</th>";
  h << "<th>memory MiB</th>";
  for (const auto& r : in.references)
    h << "<th>" << html_escape(r) << " PSNR dB</th><th>" << html_escape(r) << " SSIM</th><th>" << html_escape(r)
      << " FLIP</th><th>" << html_escape(r) << " temporal</th>";
  h << "<th class=\"l\" data-type=\"none\">crops</th></tr></thead>\n<tbody>\n";
  for (std::size_t ri = 0; ri < rows.size(); ++ri) {
    const Row* r = rows[ri];
    const std::string label = r->combo.label();
    h << "<tr class=\"row" << (label == in.highlight ? " chosen" : "") << "\"><td>" << ri + 1 << "</td><td class=\"l\">"
      << html_escape(label)
      << (label == in.highlight ? " (chosen)" : "") << "</td>";
    const double frame = row_frame_ms(*r);
    std::vector<double> ratios;  // against the copy of the run that measured each
    for (const auto& m : r->per_camera) ratios.push_back(m.copy_ms > 0 ? m.frame_ms / m.copy_ms : NAN);
    h << "<td>" << fmt(frame, 3) << "</td><td>" << fmt(mean_finite(ratios), 2) << "</td>";
    for (const auto& p : in.swept_passes) h << "<td>" << fmt(row_pass_ms(*r, p), 3) << "</td>";
    std::vector<double> mem;
    for (const auto& m : r->per_camera) mem.push_back(static_cast<double>(m.memory_bytes) / (1024.0 * 1024.0));
    h << "<td>" << fmt(mean_finite(mem), 2) << "</td>";
    for (const auto& ref : in.references) {
      std::vector<double> psnr, ssim, flip, temporal;
      for (const auto& m : r->per_camera)
        for (const auto& s : m.scores)
          if (s.reference == ref)
            psnr.push_back(s.psnr), ssim.push_back(s.ssim), flip.push_back(s.flip), temporal.push_back(s.temporal);
      h << "<td>" << fmt(mean_finite(psnr), 2) << "</td><td>" << fmt(mean_finite(ssim), 4) << "</td><td>"
        << fmt(mean_finite(flip), 5) << "</td><td>" << fmt(mean_finite(temporal), 5) << "</td>";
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
  return io::write_text_file(dir + "/report.html", h.str(), diags);
}

}  // namespace fg::cli::bench
