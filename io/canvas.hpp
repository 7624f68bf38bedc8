#pragma once
// Internal to io/: a cairo drawing target for PNG or SVG (chosen by extension) written to
// `<path>.tmp` and renamed on finish(), plus the small drawing helpers the pictures share.
#include <cairo.h>

#include <array>
#include <string>
#include <vector>

namespace aniquad::io::draw {

class Canvas {
 public:
  /// Throws IoError for an extension other than .png / .svg or a bad size.
  Canvas(const std::string& path, int width, int height);
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  ~Canvas();
  [[nodiscard]] cairo_t* cr() const { return cr_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// Writes the file (tmp + rename). Throws IoError.
  void finish();

 private:
  std::string path_, tmp_;
  bool png_ = true;
  int width_, height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

using Rgb = std::array<double, 3>;

/// Red (t = 0) → yellow → green (t = 1), clamped; NaN gives grey.
[[nodiscard]] Rgb quality_colour(double t);
/// Distinct colours for histogram series.
[[nodiscard]] Rgb series_colour(int i);

enum class Align { Left, Centre, Right };
/// Text with its baseline at y (x aligned as asked), in the current font.
void text(cairo_t* cr, double x, double y, const std::string& s, double size, Align a = Align::Left,
          bool bold = false);
/// Vertical text, centred on (x, y), reading upwards.
void vtext(cairo_t* cr, double x, double y, const std::string& s, double size);

/// "Nice" tick values covering [lo, hi] (steps of 1, 2 or 5 × 10^k, about n ticks).
[[nodiscard]] std::vector<double> nice_ticks(double lo, double hi, int n = 6);
/// A tick label without trailing zeros.
[[nodiscard]] std::string tick_label(double v);

}  // namespace aniquad::io::draw
