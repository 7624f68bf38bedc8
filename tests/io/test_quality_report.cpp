// The quality report: JSON per patch and in total, the terminal table, the file.
#include <gtest/gtest.h>

#include "io/io_error.hpp"
#include "io/quality_report.hpp"
#include "tests/io/io_fixtures.hpp"
#include "tests/support/tiny_meshes.hpp"

namespace aniquad::io {
namespace {

// Patch 1: 2x2 unit-metric squares (all lengths 1, angles 90°). Patch 2: 2x1 cells stretched
// so u-edges have length 1 and v-edges length 4.
std::vector<PatchQuality> two_patches() {
  Mesh a = aniquad::test::quad_grid(2, 2);
  for (int i = 0; i < static_cast<int>(a.n_nodes_allocated()); ++i)
    a.set_metric(NodeH(i), 4.0 * Mat2::Identity());
  Mesh b = aniquad::test::quad_grid(2, 1);
  for (int i = 0; i < static_cast<int>(b.n_nodes_allocated()); ++i)
    b.set_metric(NodeH(i), Eigen::Vector2d(4.0, 16.0).asDiagonal());
  return {{2, measure_quality(b)}, {1, measure_quality(a)}};
}

TEST(IoQualityReport, JsonPerPatchAndTotal) {
  const nlohmann::json j = quality_json(two_patches());
  ASSERT_EQ(j["patches"].size(), 2u);
  const auto& p1 = j["patches"][0];  // sorted by tag
  const auto& p2 = j["patches"][1];
  EXPECT_EQ(p1["patch"], 1);
  EXPECT_EQ(p2["patch"], 2);
  EXPECT_EQ(p1["counts"]["quads"], 4);
  EXPECT_EQ(p1["counts"]["nodes"], 9);
  EXPECT_EQ(p1["counts"]["irregular_interior_nodes"], 0);
  EXPECT_DOUBLE_EQ(p1["metric_edge_length"]["fraction_in_sqrt2"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p1["metric_edge_length"]["stats"]["mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p1["metric_angle_deg"]["quad_min"]["min"].get<double>(), 90.0);
  EXPECT_DOUBLE_EQ(p1["scaled_jacobian"]["min"].get<double>(), 1.0);
  EXPECT_EQ(p2["counts"]["edges"], 7);
  EXPECT_DOUBLE_EQ(p2["metric_edge_length"]["fraction_in_sqrt2"].get<double>(), 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(p2["metric_edge_length"]["stats"]["max"].get<double>(), 4.0);
  const auto& t = j["total"];
  EXPECT_EQ(t["counts"]["quads"], 6);
  EXPECT_EQ(t["counts"]["edges"], 19);
  EXPECT_DOUBLE_EQ(t["metric_edge_length"]["fraction_in_sqrt2"].get<double>(), 16.0 / 19.0);
  const auto& h = t["metric_edge_length"]["histogram"];
  std::int64_t sum = h["underflow"].get<std::int64_t>() + h["overflow"].get<std::int64_t>();
  for (const auto& c : h["counts"]) sum += c.get<std::int64_t>();
  EXPECT_EQ(sum, 19);
  EXPECT_FALSE(p1.contains("values"));
}

TEST(IoQualityReport, EmptyStatisticsBecomeNull) {
  const nlohmann::json j = quality_json(QualityReport{});
  EXPECT_TRUE(j["metric_edge_length"]["stats"]["min"].is_null());
  EXPECT_TRUE(j["fraction_inverted"].is_null());
  EXPECT_NO_THROW((void)j.dump());
}

TEST(IoQualityReport, RawValuesOnRequest) {
  const nlohmann::json j = quality_json(two_patches(), true);
  EXPECT_EQ(j["patches"][0]["values"]["edge_lengths"].size(), 12u);
  EXPECT_EQ(j["total"]["values"]["face_min_angle"].size(), 6u);
}

TEST(IoQualityReport, TableHasARowPerPatchAndTotal) {
  const std::string s = quality_table(two_patches());
  SCOPED_TRACE(s);
  std::vector<std::string> lines;
  for (std::size_t p = 0, q; (q = s.find('\n', p)) != std::string::npos; p = q + 1)
    lines.push_back(s.substr(p, q - p));
  ASSERT_EQ(lines.size(), 5u);  // header, rule, patch 1, patch 2, total
  EXPECT_NE(lines[0].find("patch"), std::string::npos);
  EXPECT_EQ(lines[1], std::string(lines[0].size(), '-'));
  EXPECT_EQ(lines[2].rfind("      1        9        4", 0), 0u) << lines[2];
  EXPECT_NE(lines[2].find("100.0%"), std::string::npos);
  EXPECT_NE(lines[3].find("57.1%"), std::string::npos);  // 4 of 7 lengths in [1/√2, √2]
  EXPECT_EQ(lines[4].rfind("  total", 0), 0u);
  EXPECT_NE(lines[4].find("84.2%"), std::string::npos);  // 16 of 19
  for (const auto& l : lines) EXPECT_EQ(l.size(), lines[0].size()) << l;
}

TEST(IoQualityReport, WritesJsonFile) {
  test::TempDir dir("qjson");
  const auto ps = two_patches();
  write_quality_json(ps, dir.file("q.json"));
  EXPECT_EQ(nlohmann::json::parse(test::read_bytes(dir.file("q.json"))), quality_json(ps));
  EXPECT_FALSE(test::has_tmp_files(dir));
  EXPECT_THROW(write_quality_json(ps, dir.file("no/dir/q.json")), IoError);
}

}  // namespace
}  // namespace aniquad::io
