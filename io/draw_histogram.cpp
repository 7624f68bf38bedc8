// draw_histogram and the two Fig. 23 pictures: per-bin fractions of each series as
// translucent bars with an outline, common axes, ticks, labels and a legend.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/canvas.hpp"
#include "io/io_error.hpp"
#include "io/pictures.hpp"

namespace aniquad::io {

namespace {
struct Binned {
  std::vector<double> percent;  // per bin, of the finite values
  std::size_t n_finite = 0, n_outside = 0;
};

Binned bin(const std::vector<double>& v, const HistogramOptions& o) {
  Binned b;
  b.percent.assign(static_cast<std::size_t>(o.bins), 0.0);
  const double w = (o.hi - o.lo) / o.bins;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    ++b.n_finite;
    const double k = std::floor((x - o.lo) / w);
    if (x < o.lo || x >= o.hi || k < 0 || k >= o.bins) {
      ++b.n_outside;
      continue;
    }
    b.percent[static_cast<std::size_t>(k)] += 1.0;
  }
  for (double& p : b.percent) p = b.n_finite > 0 ? 100.0 * p / static_cast<double>(b.n_finite) : 0.0;
  return b;
}

void axes(cairo_t* cr, double x0, double y0, double x1, double y1, const HistogramOptions& o, double ymax) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  cairo_stroke(cr);
  for (double t : draw::nice_ticks(o.lo, o.hi, 8)) {
    const double x = x0 + (t - o.lo) / (o.hi - o.lo) * (x1 - x0);
    cairo_move_to(cr, x, y1);
    cairo_line_to(cr, x, y1 + 5);
    cairo_stroke(cr);
    draw::text(cr, x, y1 + 20, draw::tick_label(t), 12, draw::Align::Centre);
  }
  for (double t : draw::nice_ticks(0.0, ymax, 6)) {
    const double y = y1 - t / ymax * (y1 - y0);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.12);  // light grid line
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x0 - 5, y);
    cairo_line_to(cr, x0, y);
    cairo_stroke(cr);
    draw::text(cr, x0 - 8, y + 4, draw::tick_label(t), 12, draw::Align::Right);
  }
  draw::text(cr, 0.5 * (x0 + x1), y1 + 42, o.x_label, 14, draw::Align::Centre);
  draw::vtext(cr, x0 - 50, 0.5 * (y0 + y1), o.y_label, 14);
}
}  // namespace

void draw_histogram(const std::vector<HistogramSeries>& series, const std::string& path,
                    const HistogramOptions& o) {
  if (o.bins < 1 || !(o.hi > o.lo))
    throw IoError(fmt::format("{}: bad binning ({} bins on [{}, {}))", path, o.bins, o.lo, o.hi));
  if (series.empty()) throw IoError(fmt::format("{}: no histogram series", path));
  std::vector<Binned> b;
  double ymax = 0.0;
  for (const auto& s : series) {
    b.push_back(bin(s.values, o));
    ymax = std::max(ymax, *std::max_element(b.back().percent.begin(), b.back().percent.end()));
  }
  ymax = ymax > 0 ? 1.1 * ymax : 1.0;

  draw::Canvas canvas(path, o.width, o.height);
  cairo_t* cr = canvas.cr();
  const double x0 = 80, x1 = o.width - 30.0, y0 = o.title.empty() ? 25 : 50, y1 = o.height - 60.0;
  const double bw = (x1 - x0) / o.bins;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const draw::Rgb c = draw::series_colour(static_cast<int>(s));
    for (int k = 0; k < o.bins; ++k) {
      const double h = b[s].percent[static_cast<std::size_t>(k)] / ymax * (y1 - y0);
      if (h <= 0) continue;
      cairo_rectangle(cr, x0 + k * bw, y1 - h, bw, h);
      cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.35);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_set_line_width(cr, 1.2);
      cairo_stroke(cr);
    }
  }
  axes(cr, x0, y0, x1, y1, o, ymax);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  for (double m : o.markers) {
    if (m < o.lo || m > o.hi) continue;
    const double x = x0 + (m - o.lo) / (o.hi - o.lo) * (x1 - x0);
    cairo_move_to(cr, x, y0);
    cairo_line_to(cr, x, y1);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);
  if (!o.title.empty()) draw::text(cr, o.width / 2.0, 30, o.title, 17, draw::Align::Centre, true);
  double ly = y0 + 22;  // legend, top right
  for (std::size_t s = 0; s < series.size(); ++s, ly += 20) {
    const draw::Rgb c = draw::series_colour(static_cast<int>(s));
    cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.6);
    cairo_rectangle(cr, x1 - 300, ly - 11, 14, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::string label = fmt::format("{} (n = {})", series[s].label, b[s].n_finite);
    if (b[s].n_outside > 0) label += fmt::format(", {} outside", b[s].n_outside);
    draw::text(cr, x1 - 280, ly, label, 13);
  }
  canvas.finish();
}

void draw_length_histogram(const std::vector<double>& edge_lengths, const std::string& path,
                           const std::string& title) {
  HistogramOptions o;
  o.title = title;
  o.x_label = "metric edge length";
  o.y_label = "fraction of edges [%]";
  o.markers = {1.0};
  draw_histogram({{"edges", edge_lengths}}, path, o);
}

void draw_angle_histogram(const std::vector<double>& min_angles, const std::vector<double>& max_angles,
                          const std::string& path, const std::string& title) {
  HistogramOptions o;
  o.title = title;
  o.x_label = "metric angle [degrees]";
  o.y_label = "fraction of quads [%]";
  o.lo = 0.0, o.hi = 180.0, o.bins = 36;
  o.markers = {90.0};
  draw_histogram({{"minimum angle", min_angles}, {"maximum angle", max_angles}}, path, o);
}

}  // namespace aniquad::io
