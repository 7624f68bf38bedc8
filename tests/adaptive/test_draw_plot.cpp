// io::draw_loglog: writes a PNG of the right size, refuses what log axes cannot show.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/draw_plot.hpp"
#include "io/io_error.hpp"

namespace aniquad::io {
namespace {

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aniquad_plot_" + name)).string();
}

TEST(DrawPlot, WritesAPngWithTheRequestedSize) {
  const std::string path = tmp_path("ok.png");
  std::filesystem::remove(path);
  PlotSeries a{"a", {100, 1000, 10000}, {1e-2, 1e-3, 1e-4}};
  PlotSeries b{"b", {100, 1000, 10000}, {3e-2, 1e-2, 3e-3}};
  LogLogOptions o;
  o.width = 640, o.height = 480, o.title = "t", o.x_label = "nodes", o.y_label = "error";
  draw_loglog({a, b, slope_line("N^-1", -1.0, 100, 1e-2, 100, 10000)}, path, o);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 640);
  EXPECT_EQ(cairo_image_surface_get_height(s), 480);
  // Something other than the white background was drawn in the plot box.
  cairo_surface_flush(s);
  const unsigned char* d = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  long dark = 0;
  for (int y = 60; y < 400; ++y)
    for (int x = 100; x < 600; ++x)
      if (d[y * stride + 4 * x] < 128) ++dark;
  EXPECT_GT(dark, 200);
  cairo_surface_destroy(s);
  std::filesystem::remove(path);
}

TEST(DrawPlot, SlopeLineFollowsThePowerLaw) {
  const PlotSeries s = slope_line("r", -0.5, 100, 2.0, 100, 10000);
  ASSERT_EQ(s.x.size(), 2U);
  EXPECT_DOUBLE_EQ(s.y[0], 2.0);
  EXPECT_NEAR(s.y[1], 0.2, 1e-12);
  EXPECT_TRUE(s.dashed);
  EXPECT_FALSE(s.markers);
}

TEST(DrawPlot, RejectsWhatLogAxesCannotShow) {
  const std::string path = tmp_path("bad.png");
  EXPECT_THROW(draw_loglog({}, path), IoError);
  EXPECT_THROW(draw_loglog({{"empty", {}, {}}}, path), IoError);
  EXPECT_THROW(draw_loglog({{"sizes", {1, 2}, {1}}}, path), IoError);
  EXPECT_THROW(draw_loglog({{"zero", {1, 2}, {1, 0}}}, path), IoError);
  EXPECT_THROW(draw_loglog({{"nan", {1, NAN}, {1, 1}}}, path), IoError);
  EXPECT_THROW(draw_loglog({{"ok", {1, 2}, {1, 2}}}, tmp_path("bad.jpg")), IoError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace aniquad::io
