// draw_loglog: polylines on decade axes with a legend (convergence plots).
#include "io/draw_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/canvas.hpp"
#include "io/io_error.hpp"

namespace aniquad::io {

namespace {

struct Frame {
  double x0, y0, x1, y1;   // plot box in pixels
  int ex0, ex1, ey0, ey1;  // decade exponents spanned
  [[nodiscard]] double px(double x) const { return x0 + (std::log10(x) - ex0) / (ex1 - ex0) * (x1 - x0); }
  [[nodiscard]] double py(double y) const { return y1 - (std::log10(y) - ey0) / (ey1 - ey0) * (y1 - y0); }
};

/// "10" followed by the exponent in Unicode superscripts (DejaVu Sans has them).
std::string decade_label(int e) {
  static const char* sup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = "10";
  if (e < 0) s += "⁻";
  const std::string digits = std::to_string(std::abs(e));
  for (char d : digits) s += sup[d - '0'];
  return s;
}

void check(const std::vector<PlotSeries>& series, const std::string& path) {
  if (series.empty()) throw IoError(fmt::format("{}: no plot series", path));
  for (const PlotSeries& s : series) {
    if (s.x.empty()) throw IoError(fmt::format("{}: series '{}' has no points", path, s.label));
    if (s.x.size() != s.y.size())
      throw IoError(
          fmt::format("{}: series '{}' has {} x and {} y values", path, s.label, s.x.size(), s.y.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (!(std::isfinite(s.x[i]) && s.x[i] > 0 && std::isfinite(s.y[i]) && s.y[i] > 0))
        throw IoError(fmt::format("{}: series '{}' point {} is ({}, {}), log axes need finite values > 0",
                                  path, s.label, i, s.x[i], s.y[i]));
  }
}

/// Whole decades around all points (at least one decade per axis).
void span(const std::vector<PlotSeries>& series, Frame& f) {
  double xl = INFINITY, xh = 0, yl = INFINITY, yh = 0;
  for (const PlotSeries& s : series) {
    xl = std::min(xl, *std::min_element(s.x.begin(), s.x.end()));
    xh = std::max(xh, *std::max_element(s.x.begin(), s.x.end()));
    yl = std::min(yl, *std::min_element(s.y.begin(), s.y.end()));
    yh = std::max(yh, *std::max_element(s.y.begin(), s.y.end()));
  }
  f.ex0 = static_cast<int>(std::floor(std::log10(xl) + 1e-9));
  f.ex1 = std::max(f.ex0 + 1, static_cast<int>(std::ceil(std::log10(xh) - 1e-9)));
  f.ey0 = static_cast<int>(std::floor(std::log10(yl) + 1e-9));
  f.ey1 = std::max(f.ey0 + 1, static_cast<int>(std::ceil(std::log10(yh) - 1e-9)));
}

void tick(cairo_t* cr, double xa, double ya, double xb, double yb) {
  cairo_move_to(cr, xa, ya);
  cairo_line_to(cr, xb, yb);
  cairo_stroke(cr);
}

void axes(cairo_t* cr, const Frame& f, const LogLogOptions& o) {
  cairo_set_line_width(cr, 1);
  for (int e = f.ex0; e <= f.ex1; ++e)
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (e == f.ex1 && m > 1) break;
      const double x = f.px(v);
      cairo_set_source_rgba(cr, 0, 0, 0, m == 1 ? 0.18 : 0.06);
      tick(cr, x, f.y0, x, f.y1);
      cairo_set_source_rgb(cr, 0, 0, 0);
      tick(cr, x, f.y1, x, f.y1 + (m == 1 ? 6 : 3));
      if (m == 1) draw::text(cr, x, f.y1 + 22, decade_label(e), 13, draw::Align::Centre);
    }
  for (int e = f.ey0; e <= f.ey1; ++e)
    for (int m = 1; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      if (e == f.ey1 && m > 1) break;
      const double y = f.py(v);
      cairo_set_source_rgba(cr, 0, 0, 0, m == 1 ? 0.18 : 0.06);
      tick(cr, f.x0, y, f.x1, y);
      cairo_set_source_rgb(cr, 0, 0, 0);
      tick(cr, f.x0 - (m == 1 ? 6 : 3), y, f.x0, y);
      if (m == 1) draw::text(cr, f.x0 - 9, y + 5, decade_label(e), 13, draw::Align::Right);
    }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, f.x0, f.y0, f.x1 - f.x0, f.y1 - f.y0);
  cairo_stroke(cr);
  draw::text(cr, 0.5 * (f.x0 + f.x1), f.y1 + 46, o.x_label, 14, draw::Align::Centre);
  draw::vtext(cr, f.x0 - 58, 0.5 * (f.y0 + f.y1), o.y_label, 14);
}

draw::Rgb colour_of(const PlotSeries& s, std::size_t i) {
  return draw::series_colour(s.colour >= 0 ? s.colour : static_cast<int>(i));
}

void set_style(cairo_t* cr, const PlotSeries& s, const draw::Rgb& c) {
  static const double dash[] = {7.0, 5.0};
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_set_line_width(cr, s.dashed ? 1.3 : 2.0);
  cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
}

void curves(cairo_t* cr, const Frame& f, const std::vector<PlotSeries>& series) {
  cairo_save(cr);
  cairo_rectangle(cr, f.x0, f.y0, f.x1 - f.x0, f.y1 - f.y0);
  cairo_clip(cr);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const PlotSeries& s = series[i];
    set_style(cr, s, colour_of(s, i));
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (k == 0)
        cairo_move_to(cr, f.px(s.x[k]), f.py(s.y[k]));
      else
        cairo_line_to(cr, f.px(s.x[k]), f.py(s.y[k]));
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    if (!s.markers) continue;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      cairo_arc(cr, f.px(s.x[k]), f.py(s.y[k]), 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
}

void legend(cairo_t* cr, const Frame& f, const std::vector<PlotSeries>& series) {
  double w = 0;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  for (const PlotSeries& s : series) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.label.c_str(), &e);
    w = std::max(w, e.x_advance);
  }
  const double bx = f.x1 - w - 58, by = f.y0 + 10, bh = 20.0 * static_cast<double>(series.size()) + 8;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, bx, by, w + 48, bh);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.4);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < series.size(); ++i) {
    const PlotSeries& s = series[i];
    const double y = by + 18 + 20.0 * static_cast<double>(i);
    set_style(cr, s, colour_of(s, i));
    tick(cr, bx + 8, y - 5, bx + 34, y - 5);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    if (s.markers) {
      cairo_arc(cr, bx + 21, y - 5, 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw::text(cr, bx + 40, y, s.label, 13);
  }
}

}  // namespace

void draw_loglog(const std::vector<PlotSeries>& series, const std::string& path, const LogLogOptions& o) {
  check(series, path);
  Frame f{90, o.title.empty() ? 25.0 : 50.0, o.width - 30.0, o.height - 70.0, 0, 0, 0, 0};
  span(series, f);
  draw::Canvas canvas(path, o.width, o.height);
  cairo_t* cr = canvas.cr();
  axes(cr, f, o);
  curves(cr, f, series);
  legend(cr, f, series);
  if (!o.title.empty()) draw::text(cr, o.width / 2.0, 30, o.title, 17, draw::Align::Centre, true);
  canvas.finish();
}

PlotSeries slope_line(const std::string& label, double slope, double x0, double y0, double x_lo,
                      double x_hi) {
  PlotSeries s;
  s.label = label;
  s.markers = false;
  s.dashed = true;
  for (double x : {x_lo, x_hi}) {
    s.x.push_back(x);
    s.y.push_back(y0 * std::pow(x / x0, slope));
  }
  return s;
}

}  // namespace aniquad::io
