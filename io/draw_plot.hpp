#pragma once
// A log–log line plot (cairo, PNG or SVG by the file extension): several series of (x, y)
// points on common decade axes with a legend. What convergence studies look like: error vs
// number of nodes, with reference slopes drawn as dashed lines.
#include <string>
#include <vector>

namespace aniquad::io {

struct PlotSeries {
  std::string label;      ///< legend entry
  std::vector<double> x;  ///< > 0
  std::vector<double> y;  ///< > 0, as many as x
  bool markers = true;    ///< a dot at every point
  bool dashed = false;    ///< dashed line (reference slopes)
  int colour = -1;        ///< draw::series_colour index; < 0: the series' position
};

struct LogLogOptions {
  int width = 900;  ///< pixels (PNG) or points (SVG)
  int height = 650;
  std::string title;
  std::string x_label;
  std::string y_label;
};

/// Draws every series as a polyline in log–log axes spanning whole decades around all
/// points, with decade ticks (labelled 10^k) and minor ticks at 2..9 × 10^k, light grid
/// lines, and a legend (top right). Writes `<path>.tmp` and renames. Throws IoError on no
/// series, a series with no points, x/y of different sizes, a value that is not finite and
/// > 0 (naming the series and the point), a bad extension or a cairo failure.
void draw_loglog(const std::vector<PlotSeries>& series, const std::string& path,
                 const LogLogOptions& opts = {});

/// A reference line y = y0 · (x / x0)^slope over [x_lo, x_hi], dashed, no markers.
[[nodiscard]] PlotSeries slope_line(const std::string& label, double slope, double x0, double y0, double x_lo,
                                    double x_hi);

}  // namespace aniquad::io
