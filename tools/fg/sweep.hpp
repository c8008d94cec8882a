#pragma once
// What `fg bench` sweeps and `fg tune` searches: axes (a pass's param and the values it takes),
// read from --sweep or from the quality knobs the passes' schemas declare, and the combinations
// they make.

#include <cstddef>
#include <string>
#include <vector>

#include "framegraph/core/diagnostics.hpp"
#include "framegraph/core/graph.hpp"
#include "framegraph/registry/registry.hpp"
#include "tools/fg/bench_session.hpp"

namespace fg::cli::bench {

/// A swept param with the values it takes.
struct Axis {
  std::string pass, param;
  std::vector<std::string> values;
  std::string name() const { return pass + "." + param; }
};

/// Splits at commas outside brackets: `0.1,[0.3, 0.5],0.2`.
std::vector<std::string> split_values(const std::string& s);
/// The graph's own value of `pass.param` (its default when not written), as param_to_string gives it.
std::string current_value(const GraphDesc& g, const Registry& reg, const std::string& pass, const std::string& param);
/// `PASS.PARAM=V1,V2,...`, `PASS.PARAM` (the values its schema sweeps) or `PASS` (each of its
/// quality knobs over its own sweep), appended to `out`. False with an error in `diags`.
bool parse_sweep(const std::string& text, const GraphDesc& g, const Registry& reg, std::vector<Axis>& out,
                 Diagnostics& diags);
/// The most measurements (combinations x camera paths) one run makes.
inline constexpr std::size_t kMaxMeasurements = 10000;

/// How many combinations `combinations` would make, counted without making them (saturating at
/// SIZE_MAX).
std::size_t count_combinations(const std::vector<Axis>& axes, bool one_at_a_time);
/// The graph as written first, then every combination of the axes' values (grid) or each value
/// of each axis alone.
std::vector<Combination> combinations(const std::vector<Axis>& axes, bool one_at_a_time);
/// The passes the axes name, in order, once each.
std::vector<std::string> swept_passes(const std::vector<Axis>& axes);

}  // namespace fg::cli::bench
