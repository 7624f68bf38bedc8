#include "io/quality_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/io_error.hpp"

namespace aniquad::io {

namespace {
nlohmann::json num(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json stats(const Stats& s) {
  return {{"n", s.n}, {"min", num(s.min)}, {"mean", num(s.mean())}, {"max", num(s.max)}};
}

nlohmann::json hist(const Histogram& h) {
  return {
      {"lo", h.lo}, {"hi", h.hi}, {"counts", h.counts}, {"underflow", h.underflow}, {"overflow", h.overflow}};
}

nlohmann::json nullable_values(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(num(x));
  return a;
}

std::vector<PatchQuality> sorted(std::vector<PatchQuality> p) {
  std::stable_sort(p.begin(), p.end(),
                   [](const PatchQuality& a, const PatchQuality& b) { return a.patch < b.patch; });
  return p;
}

QualityReport total_of(const std::vector<PatchQuality>& patches) {
  QualityReport t;
  for (const auto& p : patches) combine(t, p.report);
  return t;
}

std::string pct(double f) {
  return std::isfinite(f) ? fmt::format("{:.1f}%", 100.0 * f) : "-";
}
std::string fix(double x) {
  return std::isfinite(x) ? fmt::format("{:.3f}", x) : "-";
}

std::string row(const std::string& name, const QualityReport& r) {
  return fmt::format("{:>7} {:>8} {:>8} {:>6} {:>5} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7} {:>7}\n", name,
                     r.n_nodes, r.n_quads, r.n_triangles, r.n_inverted, pct(r.fraction_length_in_sqrt2()),
                     pct(r.fraction_length_in_2()), pct(r.fraction_quads_45_135()),
                     pct(r.fraction_quads_60_120()), fix(r.min_scaled_jacobian()),
                     fix(r.mean_scaled_jacobian()), pct(r.fraction_irregular_interior()));
}
}  // namespace

nlohmann::json quality_json(const QualityReport& r, bool with_values) {
  nlohmann::json j = {{"counts",
                       {{"nodes", r.n_nodes},
                        {"quads", r.n_quads},
                        {"triangles", r.n_triangles},
                        {"edges", r.n_edges},
                        {"inverted", r.n_inverted},
                        {"interior_nodes", r.n_interior_nodes},
                        {"irregular_interior_nodes", r.n_irregular_interior}}},
                      {"metric_edge_length",
                       {{"stats", stats(r.length)},
                        {"fraction_in_sqrt2", num(r.fraction_length_in_sqrt2())},
                        {"fraction_in_2", num(r.fraction_length_in_2())},
                        {"histogram", hist(r.length_hist)}}},
                      {"metric_angle_deg",
                       {{"corners", stats(r.angle)},
                        {"quad_min", stats(r.quad_min_angle)},
                        {"quad_max", stats(r.quad_max_angle)},
                        {"fraction_quads_45_135", num(r.fraction_quads_45_135())},
                        {"fraction_quads_60_120", num(r.fraction_quads_60_120())},
                        {"min_histogram", hist(r.min_angle_hist)},
                        {"max_histogram", hist(r.max_angle_hist)}}},
                      {"scaled_jacobian",
                       {{"quads", stats(r.sj_quads)},
                        {"triangles", stats(r.sj_triangles)},
                        {"min", num(r.min_scaled_jacobian())},
                        {"mean", num(r.mean_scaled_jacobian())}}},
                      {"triangle_aspect",
                       {{"ratio", stats(r.tri_aspect)},
                        {"anisotropy", stats(r.tri_anisotropy)},
                        {"ratio_over_anisotropy", stats(r.tri_aspect_over_anisotropy)}}},
                      {"fraction_inverted", num(r.fraction_inverted())},
                      {"fraction_irregular_interior", num(r.fraction_irregular_interior())}};
  if (with_values)
    j["values"] = {{"edge_lengths", nullable_values(r.edge_lengths)},
                   {"face_min_angle", nullable_values(r.face_min_angle)},
                   {"face_max_angle", nullable_values(r.face_max_angle)},
                   {"face_scaled_jacobian", nullable_values(r.face_scaled_jacobian)},
                   {"face_aspect", nullable_values(r.face_aspect)}};
  return j;
}

nlohmann::json quality_json(const std::vector<PatchQuality>& patches, bool with_values) {
  const std::vector<PatchQuality> ps = sorted(patches);
  nlohmann::json j = {{"patches", nlohmann::json::array()}};
  for (const auto& p : ps) {
    nlohmann::json e = quality_json(p.report, with_values);
    e["patch"] = p.patch;
    j["patches"].push_back(std::move(e));
  }
  j["total"] = quality_json(total_of(ps), with_values);
  return j;
}

std::string quality_table(const std::vector<PatchQuality>& patches) {
  const std::vector<PatchQuality> ps = sorted(patches);
  std::string s = fmt::format("{:>7} {:>8} {:>8} {:>6} {:>5} {:>9} {:>9} {:>9} {:>9} {:>7} {:>7} {:>7}\n",
                              "patch", "nodes", "quads", "tris", "inv", "L.71-1.41", "L.5-2", "ang45-135",
                              "ang60-120", "minSJ", "meanSJ", "irreg");
  s += std::string(s.size() - 1, '-') + "\n";
  for (const auto& p : ps) s += row(std::to_string(p.patch), p.report);
  if (ps.size() != 1) s += row("total", total_of(ps));
  return s;
}

void write_quality_json(const std::vector<PatchQuality>& patches, const std::string& path, bool with_values) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << quality_json(patches, with_values).dump(2) << '\n';
    out.close();  // the buffered tail is written here: a full disk shows only after it
    if (out.fail()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw IoError(fmt::format("{}: cannot write the quality report", path));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(fmt::format("{}: cannot rename {} into place", path, tmp));
  }
}

}  // namespace aniquad::io
