// Pictures: the files exist, have the asked size, are not blank, and bad requests are errors.
// Set ANIQUAD_IO_PICTURE_DIR to keep the pictures for a look.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "io/io_error.hpp"
#include "io/pictures.hpp"
#include "tests/io/io_fixtures.hpp"

namespace aniquad::io {
namespace {

struct PngInfo {
  int width = 0, height = 0;
  long non_white = 0, reddish = 0, greenish = 0;
};

PngInfo inspect_png(const std::string& path) {
  PngInfo info;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    info.width = cairo_image_surface_get_width(s);
    info.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* d = cairo_image_surface_get_data(s);
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x) {
        std::uint32_t px;
        std::memcpy(&px, d + y * stride + 4 * x, 4);
        const int r = (px >> 16) & 0xff, g = (px >> 8) & 0xff, b = px & 0xff;
        if (r < 250 || g < 250 || b < 250) ++info.non_white;
        if (r > 150 && g < 90 && b < 90) ++info.reddish;
        if (g > 120 && r < 80 && b < 120) ++info.greenish;
      }
  }
  cairo_surface_destroy(s);
  return info;
}

std::string out_dir(const test::TempDir& tmp) {
  const char* keep = std::getenv("ANIQUAD_IO_PICTURE_DIR");
  if (keep == nullptr) return tmp.path.string();
  std::filesystem::create_directories(keep);
  return keep;
}

// A cylinder r = 1, h = 2 in nu × nv quads, quality from 0 (seam side) to 1.
OutputMesh cylinder(int nu, int nv) {
  OutputMesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double t = 2 * M_PI * i / nu;
      m.nodes.emplace_back(std::cos(t), std::sin(t), 2.0 * j / nv);
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const auto a = static_cast<std::int64_t>(j * nu + i),
                 b = static_cast<std::int64_t>(j * nu + (i + 1) % nu);
      m.quads.push_back({a, b, b + nu, a + nu});
      m.quad_patch.push_back(1);
      m.quad_quality.push_back(std::abs(std::sin(M_PI * i / nu)));
    }
  return m;
}

TEST(IoPictures, PlanarMeshPngColouredByQuality) {
  test::TempDir tmp("pic_planar");
  OutputMesh m = test::sample_mesh(12, 8);
  for (Vec3& p : m.nodes) p.z() = 0.0;
  for (std::size_t f = 0; f < m.quad_quality.size(); ++f)
    m.quad_quality[f] = static_cast<double>(f % 12) / 11.0;
  const std::string p = out_dir(tmp) + "/planar.png";
  MeshPictureOptions o;
  o.width = 640, o.height = 480, o.title = "plate, quality by face";
  draw_mesh_quality(m, {}, p, o);
  const PngInfo info = inspect_png(p);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 480);
  EXPECT_GT(info.non_white, 640 * 480 / 4);  // the mesh fills a good part of the picture
  EXPECT_GT(info.reddish, 1000);             // quality 0 column
  EXPECT_GT(info.greenish, 1000);            // quality 1 column
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));
}

TEST(IoPictures, CurvedSurfacePngAndSvg) {
  test::TempDir tmp("pic_cyl");
  const OutputMesh m = cylinder(40, 10);
  const std::string dir = out_dir(tmp);
  draw_mesh_quality(m, {}, dir + "/cylinder.png", {.width = 800, .height = 800, .title = "cylinder"});
  const PngInfo info = inspect_png(dir + "/cylinder.png");
  EXPECT_EQ(info.width, 800);
  EXPECT_GT(info.non_white, 800 * 800 / 8);
  EXPECT_GT(info.reddish, 100);
  EXPECT_GT(info.greenish, 100);
  draw_mesh_quality(m, m.quad_quality, dir + "/cylinder.svg");
  const std::string svg = test::read_bytes(dir + "/cylinder.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"1200\""), std::string::npos);
}

TEST(IoPictures, Fig23Histograms) {
  test::TempDir tmp("pic_hist");
  const std::string dir = out_dir(tmp);
  const unsigned seed = 23;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::lognormal_distribution<double> len(0.0, 0.25);
  std::normal_distribution<double> lo(75, 8), hi(105, 8);
  std::vector<double> lengths, mins, maxs;
  for (int i = 0; i < 5000; ++i) lengths.push_back(len(rng));
  for (int i = 0; i < 2000; ++i) mins.push_back(lo(rng)), maxs.push_back(hi(rng));
  lengths.push_back(std::nan(""));
  lengths.push_back(7.5);  // outside [0, 3)
  draw_length_histogram(lengths, dir + "/lengths.png");
  draw_angle_histogram(mins, maxs, dir + "/angles.png");
  for (const char* f : {"/lengths.png", "/angles.png"}) {
    const PngInfo info = inspect_png(dir + f);
    EXPECT_EQ(info.width, 900) << f;
    EXPECT_EQ(info.height, 600) << f;
    EXPECT_GT(info.non_white, 900 * 600 / 20) << f;
  }
  EXPECT_GT(inspect_png(dir + "/angles.png").reddish, 500);  // the maximum-angle series
}

TEST(IoPictures, BackgroundTrianglesWhenThereAreNoQuads) {
  test::TempDir tmp("pic_tri");
  OutputMesh m = test::sample_mesh(6, 2);
  for (Vec3& p : m.nodes) p.z() = 0.0;
  m.quads.clear(), m.quad_patch.clear(), m.quad_quality.clear();
  std::vector<double> q(m.triangles.size());
  for (std::size_t f = 0; f < q.size(); ++f) q[f] = f % 2 == 0 ? 0.0 : 1.0;
  const std::string p = out_dir(tmp) + "/triangles.png";
  MeshPictureOptions o;
  o.width = 500, o.height = 300;
  draw_mesh_quality(m, q, p, o);
  const PngInfo info = inspect_png(p);
  EXPECT_EQ(info.width, 500);
  EXPECT_EQ(info.height, 300);
  EXPECT_GT(info.reddish, 500);
  EXPECT_GT(info.greenish, 500);
}

TEST(IoPictures, BadRequestsAreErrorsAndLeaveNoFile) {
  test::TempDir tmp("pic_bad");
  const OutputMesh m = test::sample_mesh(3, 2);
  EXPECT_THROW(draw_mesh_quality(m, {}, tmp.file("m.jpg")), IoError);
  EXPECT_THROW(draw_mesh_quality(m, {0.5, 0.5}, tmp.file("m.png")), IoError);
  EXPECT_THROW(draw_histogram({}, tmp.file("h.png"), {}), IoError);
  HistogramOptions bad;
  bad.bins = 0;
  EXPECT_THROW(draw_histogram({{"x", {1.0}}}, tmp.file("h.png"), bad), IoError);
  EXPECT_THROW(draw_length_histogram({1.0}, tmp.file("no/dir/l.png")), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path));
}

}  // namespace
}  // namespace aniquad::io
