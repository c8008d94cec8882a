// libFuzzer target: a results.jsonl text -> parse_results_log, as `fg bench` and `fg tune` read it
// back on resuming. Nothing may crash or throw; what it keeps must be whole lines of the input,
// each accepted again on its own, and a second read of what it kept must keep all of it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tools/fg/bench_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The seeds' records carry this run; any other string is another configuration's.
  const std::string run = "00000000feedbeef";
  const fg::cli::bench::ResultsLog log = fg::cli::bench::parse_results_log(text, run);
  if (!log.kept.empty() && log.kept.back() != '\n') std::abort();
  if (log.kept.size() > text.size()) std::abort();
  const fg::cli::bench::ResultsLog again = fg::cli::bench::parse_results_log(log.kept, run);
  if (again.kept != log.kept || again.done.size() != log.done.size() || again.cut || again.foreign) std::abort();
  for (const auto& [key, m] : log.done)
    if (m.rounds.empty() || !m.crops.empty()) std::abort();  // crops are never read from the log
  return 0;
}
