#pragma once
// Scatter plots for the benchmarks' speed/accuracy trades, written as PNG: one coloured dot per
// setting with its interval as a bar when it has one, each dot numbered where its number fits,
// axes with ticks at round values and titles, a legend beside the plot (in columns when long),
// the Pareto front joined by a line, and optionally a budget line and a chosen point.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "framegraph/io/image.hpp"
#include "framegraph/truth/plot_font.hpp"

namespace fg::bench {

struct PlotPoint {
  double x = 0;  ///< cost, lower is better (milliseconds)
  double y = 0;  ///< error, lower is better when `lower_is_better`, else higher is better
  std::string name;
  std::array<std::uint8_t, 3> colour{40, 40, 40};
  double x_lo = NAN, x_hi = NAN;  ///< the cost's interval, drawn as a bar when finite and not a point
};

struct PlotAxes {
  std::string x_title = "ms";
  std::string y_title = "error";
  bool lower_is_better = true;  ///< for y: error (true) or a score such as PSNR (false)
  bool pareto = true;           ///< draw the Pareto front
  int y_decimals = 3;           ///< unused: tick labels take the decimals their step needs
  int x_decimals = 1;
  /// Numbers the legend and writes each point's number beside it, the front's entries marked in
  /// the legend; the y axis then spans the points' range instead of starting at 0.
  bool label_front = false;
  /// The front to draw, by index (increasing x); empty: every point no other beats on both axes.
  std::vector<std::size_t> front;
  double budget = NAN;  ///< a vertical line at this cost, when finite
  int chosen = -1;      ///< a point to ring and mark "chosen"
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

/// Ticks at round values (1, 2 or 5 times a power of ten) over [lo, hi], about `count` of them.
inline std::vector<double> round_ticks(double lo, double hi, int count = 5) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double raw = (hi - lo) / std::max(1, count);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  const double step = (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

/// The decimals that show ticks `step` apart.
inline int tick_decimals(const std::vector<double>& ticks) {
  if (ticks.size() < 2) return 1;
  const double step = ticks[1] - ticks[0];
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
}

/// Writes the plot to `path` (PNG); errors go to stderr (a benchmark does not stop for a plot).
inline void scatter_plot(const std::string& path, const std::vector<PlotPoint>& pts, const PlotAxes& axes) {
  const int glyph_w = 6, line_h = 12;
  std::size_t longest = 0;
  for (const auto& p : pts) longest = std::max(longest, std::min<std::size_t>(p.name.size(), 60) + 8);
  const std::uint32_t pw = 640, h0 = 420, m = 48;
  const std::uint32_t rows_per_col = (h0 - 36) / line_h;
  const std::uint32_t columns =
      std::max<std::uint32_t>(1, (static_cast<std::uint32_t>(pts.size()) + rows_per_col - 1) / rows_per_col);
  const std::uint32_t col_w = static_cast<std::uint32_t>(glyph_w * static_cast<int>(longest) + 24);
  io::Image8 img{pw + columns * col_w + 8, h0, 3, {}};
  img.pixels.assign(std::size_t{img.width} * img.height * 3, 255);
  auto put = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= static_cast<int>(img.width) || y >= static_cast<int>(img.height)) return;
    for (int k = 0; k < 3; ++k)
      img.pixels[(static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x)) * 3 +
                 static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
  };
  auto text = [&](int x, int y, const std::string& s, std::array<std::uint8_t, 3> c = {40, 40, 40}) {
    for (char ch : s) {
      if (const auto* g = glyph(ch))
        for (int r = 0; r < kGlyphRows; ++r)
          for (int col = 0; col < 5; ++col)
            if ((*g)[static_cast<std::size_t>(r)] & (0x10 >> col)) put(x + col, y + r, c);
      x += glyph_w;
    }
  };
  double xmax = 0, xmin = INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : pts) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    xmax = std::max({xmax, p.x, std::isfinite(p.x_hi) ? p.x_hi : p.x});
    xmin = std::min({xmin, p.x, std::isfinite(p.x_lo) ? p.x_lo : p.x});
    ymin = std::min(ymin, p.y);
    ymax = std::max(ymax, p.y);
  }
  if (std::isfinite(axes.budget)) xmax = std::max(xmax, axes.budget), xmin = std::min(xmin, axes.budget);
  if (!(ymax >= ymin)) ymin = 0, ymax = 1;
  // Errors start at 0; scores (PSNR) at a little below the worst.
  double y0 = axes.lower_is_better && !axes.label_front ? 0.0 : ymin - 0.1 * std::max(ymax - ymin, 1e-3);
  if (axes.lower_is_better && y0 < 0) y0 = 0;
  const double y1 = ymax + 0.15 * std::max(ymax - y0, 1e-6);
  // Times start at 0, or (label_front) a little below the fastest.
  const double x0 =
      axes.label_front && std::isfinite(xmin) ? std::max(0.0, xmin - 0.15 * std::max(xmax - xmin, 1e-6)) : 0.0;
  xmax = std::max(x0 + (xmax - x0) * 1.15, x0 + 1e-6);
  const double plot_w = pw - 1.5 * m, plot_h = h0 - 1.5 * m;
  auto sx = [&](double x) { return static_cast<int>(m + plot_w * (x - x0) / (xmax - x0)); };
  auto sy = [&](double y) { return static_cast<int>((h0 - m) - plot_h * (y - y0) / (y1 - y0)); };
  for (std::uint32_t x = m; x < pw - m / 2; ++x) put(static_cast<int>(x), static_cast<int>(h0 - m), {0, 0, 0});
  for (std::uint32_t y = m / 2; y < h0 - m; ++y) put(static_cast<int>(m), static_cast<int>(y), {0, 0, 0});
  char buf[48];
  const auto xt = round_ticks(x0, xmax), yt = round_ticks(y0, y1);
  const int xd = tick_decimals(xt), yd = tick_decimals(yt);
  for (double xv : xt) {
    const int x = sx(xv);
    for (int k = 0; k <= 4; ++k) put(x, static_cast<int>(h0 - m) + k, {0, 0, 0});
    std::snprintf(buf, sizeof buf, "%.*f", xd, xv);
    text(x - static_cast<int>(std::string(buf).size()) * glyph_w / 2, static_cast<int>(h0 - m) + 8, buf);
  }
  for (double yv : yt) {
    const int y = sy(yv);
    for (int k = -4; k <= 0; ++k) put(static_cast<int>(m) + k, y, {0, 0, 0});
    std::snprintf(buf, sizeof buf, "%.*f", yd, yv);
    text(2, y - 4, buf);
  }
  text(static_cast<int>(pw / 2) - 40, static_cast<int>(h0) - 14, axes.x_title);
  text(static_cast<int>(m) + 6, 4, axes.y_title + (axes.lower_is_better ? " (lower is better)" : " (higher is better)"));
  if (std::isfinite(axes.budget)) {
    const int bx = sx(axes.budget);
    for (int y = static_cast<int>(m / 2); y < static_cast<int>(h0 - m); ++y)
      if ((y / 4) % 2 == 0) put(bx, y, {200, 30, 30});
    std::snprintf(buf, sizeof buf, "budget %.3g ms", axes.budget);
    text(bx + 4, static_cast<int>(m / 2) + 2, buf, {200, 30, 30});
  }
  const auto front = !axes.pareto         ? std::vector<std::size_t>{}
                     : axes.front.empty() ? pareto_front(pts, axes.lower_is_better)
                                          : axes.front;
  for (std::size_t k = 1; k < front.size(); ++k) {
    const auto& a = pts[front[k - 1]];
    const auto& b = pts[front[k]];
    const int steps = 200;
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      put(sx(a.x + (b.x - a.x) * t), sy(a.y + (b.y - a.y) * t), {150, 150, 150});
    }
  }
  // Dots, their intervals, then their numbers where a number fits without covering another's.
  struct Box {
    int x0, y0, x1, y1;
    bool hits(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  };
  std::vector<Box> taken;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y)) continue;
    const int cx = sx(pts[i].x), cy = sy(pts[i].y);
    if (std::isfinite(pts[i].x_lo) && std::isfinite(pts[i].x_hi) && pts[i].x_hi > pts[i].x_lo) {
      for (int x = sx(pts[i].x_lo); x <= sx(pts[i].x_hi); ++x) put(x, cy, pts[i].colour);
      for (int k = -3; k <= 3; ++k)
        put(sx(pts[i].x_lo), cy + k, pts[i].colour), put(sx(pts[i].x_hi), cy + k, pts[i].colour);
    }
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx)
        if (dx * dx + dy * dy <= 16) put(cx + dx, cy + dy, pts[i].colour);
    taken.push_back({cx - 4, cy - 4, cx + 5, cy + 5});
    if (static_cast<int>(i) == axes.chosen)
      for (int a = 0; a < 64; ++a) {
        const double t = a * 2 * 3.14159265 / 64;
        put(cx + static_cast<int>(std::lround(8 * std::cos(t))), cy + static_cast<int>(std::lround(8 * std::sin(t))),
            {200, 30, 30});
      }
  }
  if (axes.label_front) {
    const int offsets[][2] = {{7, -12}, {7, 3},    {-7, -12}, {-7, 3},    {0, -16}, {0, 8},
                              {12, -4}, {-12, -4}, {14, -18}, {-14, -18}, {14, 10}, {-14, 10}};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y)) continue;
      const std::string label = std::to_string(i + 1) + (static_cast<int>(i) == axes.chosen ? " chosen" : "");
      const int w = glyph_w * static_cast<int>(label.size()), cx = sx(pts[i].x), cy = sy(pts[i].y);
      for (const auto& o : offsets) {
        const int lx = o[0] >= 0 ? cx + o[0] : cx + o[0] - w, ly = cy + o[1];
        const Box b{lx - 1, ly - 1, lx + w + 1, ly + kGlyphRows + 1};
        if (std::any_of(taken.begin(), taken.end(), [&](const Box& t) { return t.hits(b); })) continue;
        text(lx, ly, label,
             static_cast<int>(i) == axes.chosen ? std::array<std::uint8_t, 3>{200, 30, 30}
                                                : std::array<std::uint8_t, 3>{40, 40, 40});
        taken.push_back(b);
        break;
      }
    }
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int col = static_cast<int>(i / rows_per_col), row = static_cast<int>(i % rows_per_col);
    const int lx = static_cast<int>(pw) + col * static_cast<int>(col_w), ly = 24 + row * line_h;
    for (int dy = 0; dy < 7; ++dy)
      for (int dx = 0; dx < 7; ++dx) put(lx + dx, ly + dy, pts[i].colour);
    const bool on_front = axes.label_front && std::find(front.begin(), front.end(), i) != front.end();
    std::string name = pts[i].name.size() > 60 ? pts[i].name.substr(0, 59) + "~" : pts[i].name;
    text(lx + 12, ly, axes.label_front ? (on_front ? "* " : "  ") + std::to_string(i + 1) + " " + name : name);
  }
  if (axes.label_front) text(static_cast<int>(pw), 8, "* on the pareto front");
  Diagnostics d;
  if (!io::write_png(path, img, d)) std::fprintf(stderr, "%s", d.format().c_str());
}

}  // namespace fg::bench
