#pragma once
// results.jsonl, the log `fg bench` and `fg tune` append each measurement and each later round
// to as it comes, and read back when the same command resumes. Reading it is one pass over its
// lines, with no device: each record must carry this run's identity, a last line cut by a kill
// is dropped, and what was accepted is the text the file is cut back to before anything is
// appended. The fuzz target (tests/fuzz/fuzz_bench_log.cpp) calls parse_results_log directly.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "tools/fg/bench_session.hpp"

namespace fg::cli::bench {

/// A 64-bit FNV-1a digest, fed in pieces: run identities, cache keys, crop names.
class Digest {
 public:
  void add(const void* bytes, std::size_t n);
  void add(std::string_view s) { add(s.data(), s.size()); }
  /// 16 hex digits.
  std::string hex() const;

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

/// The digest of `bytes` as 16 hex digits.
std::string digest(std::string_view bytes);

/// The key a measurement is kept under: its combination's label and its camera path.
inline std::string log_key(const std::string& label, const std::string& camera) { return label + "\n" + camera; }

/// The stem of a measurement's crop files (`STEM_out.png`, `STEM_err.png` under crops/): derived
/// from the configuration, never read from a file, so no crafted record can name another path.
inline std::string crop_stem(const std::string& label, const std::string& camera) {
  return "c" + digest(log_key(label, camera));
}

/// What a results.jsonl gives back.
struct ResultsLog {
  std::map<std::string, Measurement> done;  ///< log_key -> the measurement with its rounds
  std::string kept;                         ///< the lines accepted, each ending in a newline
  std::size_t cut = 0;                      ///< a last line without its newline (a write cut short)
  std::size_t foreign = 0;                  ///< records of another run (another configuration's log)
  std::size_t malformed = 0;                ///< lines that are no record this run could have written
  /// Whether the file holds anything besides the accepted lines (it is then cut back to `kept`).
  bool changed(std::string_view text) const { return kept.size() != text.size(); }
};

/// Reads back a results.jsonl text in one pass. A record is accepted when its `run` is `run` (the
/// identity's digest), it parses whole, and a round follows the rounds before it. Crop names are
/// not read: crops() gives them. Measurements come back summarised.
ResultsLog parse_results_log(std::string_view text, const std::string& run);

/// A measurement record as to_json writes it; false when malformed.
bool from_json(const nlohmann::json& j, Combination& c, Measurement& m);

}  // namespace fg::cli::bench
