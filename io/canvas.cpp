#include "io/canvas.hpp"

#include <cairo-svg.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/io_error.hpp"

namespace aniquad::io::draw {

Canvas::Canvas(const std::string& path, int width, int height)
    : path_(path), tmp_(path + ".tmp"), width_(width), height_(height) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".svg")
    throw IoError(fmt::format("{}: picture format '{}' not supported (.png or .svg)", path, ext));
  if (width < 16 || height < 16 || width > 20000 || height > 20000)
    throw IoError(fmt::format("{}: picture size {}x{} out of range", path, width, height));
  png_ = ext == ".png";
  surface_ = png_ ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)
                  : cairo_svg_surface_create(tmp_.c_str(), width, height);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw IoError(fmt::format("{}: cannot create the picture ({})", path, why));
  }
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);  // opaque white background
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) {
    cairo_surface_destroy(surface_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);  // not finished: leave nothing behind
  }
}

void Canvas::finish() {
  cairo_status_t st = cairo_status(cr_);
  cairo_destroy(cr_);
  cr_ = nullptr;
  if (st == CAIRO_STATUS_SUCCESS && png_) st = cairo_surface_write_to_png(surface_, tmp_.c_str());
  cairo_surface_finish(surface_);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  std::error_code ec;
  if (st == CAIRO_STATUS_SUCCESS) std::filesystem::rename(tmp_, path_, ec);
  if (st != CAIRO_STATUS_SUCCESS || ec) {
    std::filesystem::remove(tmp_, ec);
    throw IoError(fmt::format("{}: cannot write the picture ({})", path_,
                              st != CAIRO_STATUS_SUCCESS ? cairo_status_to_string(st) : "rename failed"));
  }
}

Rgb quality_colour(double t) {
  if (!std::isfinite(t)) return {0.6, 0.6, 0.6};
  t = std::clamp(t, 0.0, 1.0);
  static constexpr std::array<Rgb, 5> stops{
      {{0.75, 0.10, 0.10}, {0.95, 0.45, 0.15}, {0.98, 0.85, 0.30}, {0.60, 0.82, 0.35}, {0.15, 0.60, 0.30}}};
  const double s = t * 4.0;
  const auto k = std::min<std::size_t>(3, static_cast<std::size_t>(s));
  const double w = s - static_cast<double>(k);
  Rgb c;
  for (int i = 0; i < 3; ++i)
    c[static_cast<std::size_t>(i)] =
        (1 - w) * stops[k][static_cast<std::size_t>(i)] + w * stops[k + 1][static_cast<std::size_t>(i)];
  return c;
}

Rgb series_colour(int i) {
  static constexpr std::array<Rgb, 4> c{
      {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {0.58, 0.40, 0.74}}};
  return c[static_cast<std::size_t>(i) % c.size()];
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, Align a, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  const double dx = a == Align::Left ? 0.0 : a == Align::Centre ? -e.x_advance / 2 : -e.x_advance;
  cairo_move_to(cr, x + dx, y);
  cairo_show_text(cr, s.c_str());
}

void vtext(cairo_t* cr, double x, double y, const std::string& s, double size) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, s, size, Align::Centre);
  cairo_restore(cr);
}

std::vector<double> nice_ticks(double lo, double hi, int n) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string tick_label(double v) {
  std::string s = fmt::format("{:.4f}", v);
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

}  // namespace aniquad::io::draw
