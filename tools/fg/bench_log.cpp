// Reading results.jsonl back (see bench_log.hpp), and what a measurement's rounds summarise to.
#include "tools/fg/bench_log.hpp"

#include <cmath>
#include <cstdio>

#include "tools/fg/bench_stats.hpp"

namespace fg::cli::bench {
namespace {

// A line longer than this, or nested deeper, is no record fg wrote; refusing it before parsing
// keeps a crafted file from costing more than its length.
constexpr std::size_t kMaxLineBytes = std::size_t{4} << 20;
constexpr int kMaxDepth = 16;

double num_of(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }
double num_or(const nlohmann::json& j, const char* key) { return j.contains(key) ? num_of(j.at(key)) : NAN; }

bool shallow(std::string_view line) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

// A later round of `m` from its record; false when it does not follow the rounds already read.
bool read_round(const nlohmann::json& j, Measurement& m) {
  const auto& index = j.at("round");
  if (!index.is_number_unsigned() || index.get<std::uint64_t>() != m.rounds.size()) return false;
  const auto& ms = j.at("passes_ms");
  if (!ms.is_array() || ms.size() != m.passes.size()) return false;
  Round r;
  for (const auto& x : ms) r.pass_ms.push_back(num_of(x));
  r.copy_ms = num_or(j, "copy_ms");
  m.rounds.push_back(std::move(r));
  return true;
}

// Whether the record on `line` was accepted into `log`.
bool accept(const std::string_view line, const std::string& run, ResultsLog& log) {
  if (line.size() > kMaxLineBytes || !shallow(line)) return false;
  const auto j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  try {
    const auto r = j.find("run");
    if (r == j.end() || !r->is_string() || r->get<std::string>() != run) {
      ++log.foreign;
      return false;
    }
    const std::string record = j.at("record").get<std::string>();
    if (record == "measurement") {
      Combination c;
      Measurement m;
      if (!from_json(j, c, m)) return false;
      return log.done.emplace(log_key(c.label(), m.camera), std::move(m)).second;  // a repeat is dropped
    }
    if (record == "round") {
      const auto it = log.done.find(log_key(j.at("combination").get<std::string>(), j.at("camera").get<std::string>()));
      return it != log.done.end() && read_round(j, it->second);
    }
  } catch (const nlohmann::json::exception&) {
  }
  return false;
}

}  // namespace

std::string Combination::label() const {
  if (settings.empty()) return "as written";
  std::string s;
  for (const auto& x : settings) {
    if (!s.empty()) s += ' ';
    s += x.text();
  }
  return s;
}

void Digest::add(const void* bytes, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(bytes);
  for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 1099511628211ull;
}

std::string Digest::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

std::string digest(std::string_view bytes) {
  Digest d;
  d.add(bytes);
  return d.hex();
}

ResultsLog parse_results_log(std::string_view text, const std::string& run) {
  ResultsLog log;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) {  // no newline: a write cut short; its bytes are dropped
      ++log.cut;
      break;
    }
    const std::string_view line = text.substr(at, end - at);
    at = end + 1;
    if (line.empty()) continue;
    const std::size_t foreign = log.foreign;
    if (accept(line, run, log)) {
      log.kept.append(line).push_back('\n');
    } else if (log.foreign == foreign) {
      ++log.malformed;
    }
  }
  for (auto& [key, m] : log.done) m.summarise();
  return log;
}

bool from_json(const nlohmann::json& j, Combination& c, Measurement& m) {
  try {
    c = {};
    m = {};
    for (const auto& s : j.at("settings"))
      c.settings.push_back(
          {s.at("pass").get<std::string>(), s.at("param").get<std::string>(), s.at("value").get<std::string>()});
    if (j.at("combination").get<std::string>() != c.label()) return false;
    m.camera = j.at("camera").get<std::string>();
    m.time = j.at("time").get<std::string>();
    m.memory_bytes = j.at("memory_bytes").get<std::uint64_t>();
    for (const auto& p : j.at("passes"))
      m.passes.push_back({p.at("pass").get<std::string>(), p.at("type").get<std::string>()});
    for (const auto& r : j.at("rounds")) {
      Round round;
      for (const auto& x : r.at("passes_ms")) round.pass_ms.push_back(num_of(x));
      round.copy_ms = num_of(r.at("copy_ms"));
      if (round.pass_ms.size() != m.passes.size()) return false;
      m.rounds.push_back(std::move(round));
    }
    for (const auto& s : j.at("scores")) {
      m.scores.push_back({s.at("reference").get<std::string>(), s.at("resource").get<std::string>(),
                          num_of(s.at("psnr_db")), num_of(s.at("ssim")), num_of(s.at("flip")),
                          num_of(s.at("temporal_error")), num_of(s.at("pixel_share")), num_or(s, "coverage"),
                          num_or(s, "covered_psnr_db"), num_or(s, "covered_flip")});
      for (const auto& [key, member] : kWholeFloorFields) m.scores.back().*member = num_or(s, key);
    }
    return !m.rounds.empty();
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

void Measurement::summarise() {
  const std::size_t n = passes.size();
  std::vector<double> frames, copies;
  for (const auto& r : rounds) {
    double sum = 0;
    for (std::size_t i = 0; i < n && i < r.pass_ms.size(); ++i) sum += r.pass_ms[i];
    frames.push_back(sum);
    copies.push_back(r.copy_ms);
  }
  copy_ms = median_of(copies);
  frame_ms = median_of(frames);
  const Interval fi = median_interval(frames);
  frame_lo = fi.lo;
  frame_hi = fi.hi;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> v;
    for (const auto& r : rounds)
      if (i < r.pass_ms.size()) v.push_back(r.pass_ms[i]);
    auto& p = passes[i];
    p.ms = median_of(v);
    const Interval pi = median_interval(v);
    p.lo = pi.lo;
    p.hi = pi.hi;
    p.copy_ratio = copy_ms > 0 ? p.ms / copy_ms : NAN;
  }
}

}  // namespace fg::cli::bench
