#pragma once
// Scatter plots for the benchmarks' speed/accuracy trades, written as PNG: one coloured dot per
// setting, axes with tick values and titles, a legend beside the plot, and optionally the Pareto
// front (the settings no other beats on both time and error) joined by a line.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "framegraph/io/image.hpp"
#include "tools/bench/plot_font.hpp"

namespace fg::bench {

struct PlotPoint {
  double x = 0;  ///< cost, lower is better (milliseconds)
  double y = 0;  ///< error, lower is better when `lower_is_better`, else higher is better
  std::string name;
  std::array<std::uint8_t, 3> colour{40, 40, 40};
};

struct PlotAxes {
  std::string x_title = "ms";
  std::string y_title = "error";
  bool lower_is_better = true;  ///< for y: error (true) or a score such as PSNR (false)
  bool pareto = true;           ///< draw the Pareto front
  int y_decimals = 3;
  int x_decimals = 1;
  /// Numbers the legend and writes each front point's number beside it, the front's entries
  /// marked in the legend; the y axis then spans the points' range instead of starting at 0.
  bool label_front = false;
};

/// The points no other point beats on both axes, by increasing x.
inline std::vector<std::size_t> pareto_front(const std::vector<PlotPoint>& pts, bool lower_is_better) {
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a].x < pts[b].x; });
  std::vector<std::size_t> front;
  double best = lower_is_better ? INFINITY : -INFINITY;
  for (std::size_t i : order) {
    const double y = pts[i].y;
    if (!std::isfinite(y)) continue;
    if (lower_is_better ? y < best : y > best) {
      front.push_back(i);
      best = y;
    }
  }
  return front;
}

/// Writes the plot to `path` (PNG); errors go to stderr (a benchmark does not stop for a plot).
inline void scatter_plot(const std::string& path, const std::vector<PlotPoint>& pts, const PlotAxes& axes) {
  std::size_t longest = 0;
  for (const auto& p : pts) longest = std::max(longest, p.name.size() + (axes.label_front ? 6 : 0));
  const std::uint32_t pw = 640, w = pw + std::max<std::uint32_t>(300, 6 * static_cast<std::uint32_t>(longest) + 24),
                      h = 400, m = 40;
  io::Image8 img{w, std::max<std::uint32_t>(h, 24 + 12 * static_cast<std::uint32_t>(pts.size()) + 12), 3, {}};
  img.pixels.assign(std::size_t{img.width} * img.height * 3, 255);
  auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= static_cast<int>(img.width) || y >= static_cast<int>(img.height)) return;
    for (int k = 0; k < 3; ++k)
      img.pixels[(static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x)) * 3 +
                 static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
  };
  auto text = [&](int x, int y, const std::string& s) {
    for (char ch : s) {
      if (const auto* g = glyph(ch))
        for (int r = 0; r < 7; ++r)
          for (int c = 0; c < 5; ++c)
            if ((*g)[static_cast<std::size_t>(r)] & (0x10 >> c)) put(x + c, y + r, {40, 40, 40});
      x += 6;
    }
  };
  double xmax = 0, xmin = INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : pts) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    xmax = std::max(xmax, p.x);
    xmin = std::min(xmin, p.x);
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  if (!(ymax >= ymin)) ymin = 0, ymax = 1;
  // Errors start at 0; scores (PSNR) at a little below the worst.
  double y0 = axes.lower_is_better && !axes.label_front ? 0.0 : ymin - 0.1 * std::max(ymax - ymin, 1e-3);
  if (axes.lower_is_better && y0 < 0) y0 = 0;
  double y1 = ymax + 0.15 * std::max(ymax - y0, 1e-6);
  // Times start at 0, or (label_front) a little below the fastest.
  const double x0 = axes.label_front && std::isfinite(xmin) ? std::max(0.0, xmin - 0.15 * std::max(xmax - xmin, 1e-6)) : 0.0;
  xmax = std::max(x0 + (xmax - x0) * 1.15, x0 + 1e-6);
  const double plot_w = pw - 1.5 * m, plot_h = h - 1.5 * m;
  auto sx = [&](double x) { return static_cast<int>(m + plot_w * (x - x0) / (xmax - x0)); };
  auto sy = [&](double y) { return static_cast<int>((h - m) - plot_h * (y - y0) / (y1 - y0)); };
  for (std::uint32_t x = m; x < pw - m / 2; ++x) put(static_cast<int>(x), static_cast<int>(h - m), {0, 0, 0});
  for (std::uint32_t y = m / 2; y < h - m; ++y) put(static_cast<int>(m), static_cast<int>(y), {0, 0, 0});
  char buf[32];
  for (int t = 1; t <= 4; ++t) {
    const double xv = x0 + (xmax - x0) * t / 4, yv = y0 + (y1 - y0) * t / 4;
    const int x = sx(xv), y = sy(yv);
    for (int k = -4; k <= 4; ++k) put(x, static_cast<int>(h - m) + k, {0, 0, 0}), put(static_cast<int>(m) + k, y, {0, 0, 0});
    std::snprintf(buf, sizeof buf, "%.*f", axes.x_decimals, xv);
    text(x - 10, static_cast<int>(h - m) + 8, buf);
    std::snprintf(buf, sizeof buf, "%.*f", axes.y_decimals, yv);
    text(2, y - 3, buf);
  }
  text(static_cast<int>(pw / 2) - 20, static_cast<int>(h) - 14, axes.x_title);
  text(static_cast<int>(m) + 6, 4, axes.y_title + (axes.lower_is_better ? " (lower is better)" : " (higher is better)"));
  const auto front = axes.pareto ? pareto_front(pts, axes.lower_is_better) : std::vector<std::size_t>{};
  if (axes.pareto) {
    for (std::size_t k = 1; k < front.size(); ++k) {
      const auto& a = pts[front[k - 1]];
      const auto& b = pts[front[k]];
      const int steps = 200;
      for (int s = 0; s <= steps; ++s) {
        const double t = static_cast<double>(s) / steps;
        put(sx(a.x + (b.x - a.x) * t), sy(a.y + (b.y - a.y) * t), {150, 150, 150});
      }
    }
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int ly = 24 + static_cast<int>(i) * 12;
    for (int dy = 0; dy < 7; ++dy)
      for (int dx = 0; dx < 7; ++dx) put(static_cast<int>(pw) + dx, ly + dy, pts[i].colour);
    const bool on_front = axes.label_front && std::find(front.begin(), front.end(), i) != front.end();
    text(static_cast<int>(pw) + 12, ly,
         axes.label_front ? (on_front ? "* " : "  ") + std::to_string(i + 1) + " " + pts[i].name : pts[i].name);
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y)) continue;
    const int cx = sx(pts[i].x), cy = sy(pts[i].y);
    for (int dy = -5; dy <= 5; ++dy)
      for (int dx = -5; dx <= 5; ++dx)
        if (dx * dx + dy * dy <= 25) put(cx + dx, cy + dy, pts[i].colour);
  }
  if (axes.label_front) {
    text(static_cast<int>(pw), 8, "* on the pareto front");
    for (std::size_t k = 0; k < front.size(); ++k) {
      const auto& p = pts[front[k]];
      text(sx(p.x) + 7, sy(p.y) - 11, std::to_string(front[k] + 1));
    }
  }
  Diagnostics d;
  if (!io::write_png(path, img, d)) std::fprintf(stderr, "%s", d.format().c_str());
}

}  // namespace fg::bench
