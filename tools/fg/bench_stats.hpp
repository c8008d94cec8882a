#pragma once
// Summaries of repeated timings: the median, and a 95 % interval for it by the percentile
// bootstrap (resamples drawn by a fixed generator, so the same samples always give the same
// interval).

#include <algorithm>
#include <cstdint>
#include <vector>

namespace fg::cli::bench {

inline double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Interval {
  double lo = 0, hi = 0;
};

/// The 2.5th and 97.5th percentiles of the medians of `resamples` resamples of `v` (with
/// replacement, each as long as `v`). One sample gives an interval of that sample alone.
inline Interval median_interval(const std::vector<double>& v, int resamples = 2000) {
  if (v.empty()) return {};
  if (v.size() == 1) return {v[0], v[0]};
  std::uint64_t state = 0x9e3779b97f4a7c15ull;  // splitmix64, fixed seed
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  std::vector<double> medians, draw(v.size());
  medians.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    for (auto& d : draw) d = v[next() % v.size()];
    medians.push_back(median_of(draw));
  }
  std::sort(medians.begin(), medians.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(medians.size() - 1) + 0.5);
    return medians[std::min(i, medians.size() - 1)];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace fg::cli::bench
