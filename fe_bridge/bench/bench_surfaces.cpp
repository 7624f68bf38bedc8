// run_bench_surfaces(): validity on the surface over closed-surface families and a CAD corpus,
// each run through the whole pipeline (mesh_quads) and described by the surface check.
#include <fmt/format.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/bench/bench.hpp"
#include "fe_bridge/driver/order2.hpp"
#include "fe_bridge/metric/geometry_metric.hpp"
#include "mesher/core/stopwatch.hpp"
#include "mesher/gmsh/load_geometry.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {
namespace {

namespace fs = std::filesystem;

struct Family {
  const char* name;
  const char* geo;  ///< OpenCASCADE .geo body
  double area;      ///< exact
};

const std::array<Family, 6>& families() {
  constexpr double pi = std::numbers::pi;
  static const std::array<Family, 6> f{{
      {"sphere", "Sphere(1) = {0, 0, 0, 1};", 4 * pi},
      {"ellipsoid", "Sphere(1) = {0, 0, 0, 1};\nDilate {{0, 0, 0}, {1, 0.6, 0.4}} { Volume{1}; }",
       // Knud Thomsen's formula (relative error below 1.1 %): a reference, not exact
       4 * pi * std::pow((std::pow(0.6, 1.6) + std::pow(0.4, 1.6) + std::pow(0.24, 1.6)) / 3.0, 1 / 1.6)},
      {"cone", "Cone(1) = {0, 0, 0, 0, 0, 1.5, 1, 0};", pi * (1 + std::hypot(1.0, 1.5))},
      {"torus", "Torus(1) = {0, 0, 0, 2, 0.5};", 4 * pi * pi * 2 * 0.5},
      {"hemisphere", "Sphere(1) = {0, 0, 0, 1, 0, Pi/2};", 3 * pi},
      {"capped_cylinder", "Cylinder(1) = {0, 0, 0, 0, 0, 2, 0.5};", 2 * pi * 0.5 * 2 + 2 * pi * 0.25},
  }};
  return f;
}

/// Area of the bilinear quads (4×4 Gauss points of |x_s × x_t|).
double bilinear_area(const OutputMesh& m) {
  static const std::array<double, 4> g{0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                       0.9305681557970263};
  static const std::array<double, 4> w{0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                       0.1739274225687269};
  double area = 0.0;
  for (const auto& q : m.quads) {
    const Vec3 &a = m.nodes[static_cast<std::size_t>(q[0])], &b = m.nodes[static_cast<std::size_t>(q[1])],
               &c = m.nodes[static_cast<std::size_t>(q[2])], &d = m.nodes[static_cast<std::size_t>(q[3])];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const Vec3 xs = (1 - g[j]) * (b - a) + g[j] * (c - d);
        const Vec3 xt = (1 - g[i]) * (d - a) + g[i] * (c - b);
        area += w[i] * w[j] * xs.cross(xt).norm();
      }
  }
  return area;
}

/// The area of 9-node quads (order 2).
double curved_area(const OutputMesh& m) {
  double area = 0.0;
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    std::array<Vec3, 9> x;
    for (int i = 0; i < 4; ++i) x[i] = m.nodes[static_cast<std::size_t>(m.quads[q][i])];
    for (int i = 0; i < 5; ++i) x[4 + i] = m.nodes[static_cast<std::size_t>(m.quad_high[q][i])];
    area += quad9_area(x);
  }
  return area;
}

struct Row {
  std::string label, size;
  double h = 0.0;      ///< the isotropic size asked (0: the families' own sizes or the geometry's metric)
  std::string status;  ///< valid | partial | error: …
  long patches = 0, quads = 0, triangles = 0;
  std::array<int, kDefectKinds> defects{};
  long open_edges = 0, free_edges = 0;  ///< edges in one quad; curve edges of free CAD curves
  long overused_edges = 0;              ///< edges in three quads or more, or twice one way
  double min_sj = 1.0, p5_sj = 1.0, area = 0.0, exact = 0.0, seconds = 0.0;
  [[nodiscard]] bool watertight() const { return open_edges == free_edges && overused_edges == 0; }
  /// exit 0 with something the check or the independent edge count finds wrong
  [[nodiscard]] bool silent() const {
    int n = 0;
    for (int d : defects) n += d;
    return status == "valid" && (n > 0 || !watertight() || triangles > 0);
  }
};

/// Edges of the output's quads: in one quad (open) and used badly (overused); the free CAD
/// curves' segments (curves of one patch that the patch's loops use once: not a seam).
void count_edges(const OutputMesh& m, const CadModel& model, Row& r) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::array<int, 2>> uses;
  for (const auto& q : m.quads)
    for (int i = 0; i < 4; ++i) {
      const std::int64_t a = q[static_cast<std::size_t>(i)], b = q[static_cast<std::size_t>((i + 1) % 4)];
      ++uses[{std::min(a, b), std::max(a, b)}][a < b ? 0 : 1];
    }
  for (const auto& [e, n] : uses) {
    if (n[0] + n[1] == 1) ++r.open_edges;
    if (n[0] > 1 || n[1] > 1) ++r.overused_edges;
  }
  std::map<int, int> loop_uses;
  for (const PatchInfo& p : model.patches)
    for (const auto& loop : p.loops)
      for (const CurveUse& u : loop) ++loop_uses[u.curve];
  for (std::size_t i = 0; i < m.edge_curve.size(); ++i) {
    const CurveInfo& c = model.curve(m.edge_curve[i]);
    if (c.patches.size() == 1 && loop_uses[c.tag] == 1) ++r.free_edges;
  }
}

Row run_one(const std::string& label, const std::string& size, const MeshJob& job, double exact) {
  Row r;
  r.label = label;
  r.size = size;
  r.exact = exact;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    GmshSession session;  // the model's surfaces evaluate through Gmsh while it is meshed
    const ModelAndMetric mm = load_model(job);
    const QuadMesh q = mesh_quads(mm.model, *mm.metric, job.pipeline);
    r.seconds = seconds_since(t0);
    r.status = q.report.status == MeshStatus::Done ? "valid" : "partial";
    r.patches = static_cast<long>(q.report.patches.size());
    r.quads = static_cast<long>(q.mesh.quads.size());
    r.triangles = static_cast<long>(q.mesh.triangles.size());
    std::array<long, 100> hist{};
    long faces = 0;
    for (const PatchReport& p : q.report.patches) {
      for (int k = 0; k < kDefectKinds; ++k)
        r.defects[static_cast<std::size_t>(k)] += p.surface.n_by_kind[static_cast<std::size_t>(k)];
      r.min_sj = std::min(r.min_sj, p.surface.min_sj);
      for (std::size_t i = 0; i < hist.size(); ++i)
        hist[i] += p.surface.sj_hist[i], faces += p.surface.sj_hist[i];
    }
    long below = 0;  // the 5th percentile, to the histogram's bin (0.02)
    for (std::size_t i = 0; i < hist.size(); ++i)
      if ((below += hist[i]) >= 0.05 * static_cast<double>(faces)) {
        r.p5_sj = -1.0 + static_cast<double>(i + 1) / 50.0;
        break;
      }
    count_edges(q.mesh, mm.model, r);
    r.area = q.mesh.quad_high.empty() ? bilinear_area(q.mesh) : curved_area(q.mesh);
  } catch (const std::exception& e) {
    r.status = std::string("error: ") + e.what();
    r.seconds = seconds_since(t0);
  }
  return r;
}

/// The model's bounding-box diagonal (geometry_metric.hpp's, the default sizes' reference).
double diagonal(const std::string& file) {
  GmshSession session;
  return model_diagonal(load_geometry(file));
}

std::string format_rows(const std::vector<Row>& rows) {
  std::string t = fmt::format(
      "{:<34} {:>10} {:>4} {:>7} {:>4} {:>4} {:>4} {:>4} {:>4} {:>5} {:>6} {:>6} {:>9} {:>7}  {}\n", "case",
      "size", "ptch", "quads", "fold", "dup", "nman", "coll", "dblt", "tight", "minSJ", "p5SJ", "area", "s",
      "status");
  t += std::string(130, '-') + "\n";
  int valid = 0, partial = 0, error = 0, silent = 0;
  for (const Row& r : rows) {
    valid += r.status == "valid", partial += r.status == "partial", silent += r.silent();
    if (r.status.rfind("error", 0) == 0) {
      ++error;
      t += fmt::format("{:<34} {:>10} {}\n", r.label, r.size, r.status.substr(0, 140));
      continue;
    }
    const std::string area =
        r.exact > 0 ? fmt::format("{:+.2e}", (r.area - r.exact) / r.exact) : fmt::format("{:.4g}", r.area);
    t += fmt::format(
        "{:<34} {:>10} {:>4} {:>7} {:>4} {:>4} {:>4} {:>4} {:>4} {:>5} {:>6.3f} {:>6.2f} {:>9} {:>7.2f}  "
        "{}{}\n",
        r.label, r.size, r.patches, r.quads,
        r.defects[static_cast<int>(Defect::Folded)] + r.defects[static_cast<int>(Defect::CurvedFolded)],
        r.defects[static_cast<int>(Defect::DuplicateFace)],
        r.defects[static_cast<int>(Defect::NonManifoldEdge)] +
            r.defects[static_cast<int>(Defect::SharedEdges)],
        r.defects[static_cast<int>(Defect::CollapsedEdge)], r.defects[static_cast<int>(Defect::Doublet)],
        r.watertight() ? "yes" : "NO", r.min_sj, r.p5_sj, area, r.seconds, r.status,
        r.silent() ? "  SILENT" : "");
  }
  t += fmt::format(
      "{} runs: {} valid on the surface (exit 0), {} partial (exit 2, bad quads named), {} errors (exit 1), "
      "{} "
      "silent failures\n",
      rows.size(), valid, partial, error, silent);
  t += "fold/dup/nman/coll/dblt: faces folded on the surface (with --order 2 also curved quads folded at a "
       "Gauss point) / duplicate / at a non-manifold edge or sharing "
       "two "
       "edges / with a collapsed edge / at a doublet; tight: every edge in two quads but the free CAD "
       "curves'; "
       "minSJ, p5SJ: corner scaled Jacobian on the surface (Euclidean), smallest and 5th percentile; area: "
       "relative to the exact one (families; the ellipsoid's is Thomsen's approximation) or the value\n";
  return t;
}

}  // namespace

BenchResult run_bench_surfaces(const SurfaceBenchOptions& opt,
                               const std::function<void(std::string_view)>& progress) {
  std::vector<Row> rows;
  auto add = [&](Row r) {
    if (progress)
      progress(r.h > 0 ? fmt::format("{} {} (--metric-iso {:.6g}): {} ({:.2f} s)", r.label, r.size, r.h,
                                     r.status, r.seconds)
                       : fmt::format("{} {}: {} ({:.2f} s)", r.label, r.size, r.status, r.seconds));
    rows.push_back(std::move(r));
  };
  auto job_for = [&](const std::string& file) {
    MeshJob job;
    job.geometry = file;
    if (opt.fast) use_fast_preset(job.pipeline.smt);
    job.pipeline.surface_refinements = opt.surface_refinements;
    job.pipeline.order = opt.order;
    return job;
  };
  if (opt.families) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("aniquad_bench_surfaces_{}", ::getpid());
    fs::create_directories(dir);
    for (const Family& f : families()) {
      const std::string geo = (dir / (std::string(f.name) + ".geo")).string();
      std::ofstream(geo) << "SetFactory(\"OpenCASCADE\");\n" << f.geo << "\n";
      for (const double h : {0.5, 0.25, 0.12, 0.06}) {
        MeshJob job = job_for(geo);
        job.metric.kind = MetricSpec::Kind::Isotropic;
        job.metric.h = h;
        add(run_one(f.name, fmt::format("{}", h), job, f.area));
      }
      for (const std::array<double, 6>& v :
           {std::array<double, 6>{16, 4, 64, 0, 0, 0}, std::array<double, 6>{64, 16, 256, 0, 0, 0}}) {
        MeshJob job = job_for(geo);
        job.metric.kind = MetricSpec::Kind::Constant;
        job.metric.voigt = v;
        add(run_one(f.name, fmt::format("M {:g},{:g},{:g}", v[0], v[1], v[2]), job, f.area));
      }
    }
    fs::remove_all(dir);
  }
  std::vector<std::string> files;
  for (const std::string& d : opt.corpus_dirs) {
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep")
        files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    double diag = 0.0;
    try {
      diag = diagonal(f);
    } catch (const std::exception& e) {
      Row r;
      r.label = fs::path(f).filename().string();
      r.size.assign(1, '-');  // (= "-" trips GCC 12's -Wrestrict false positive)
      r.status = std::string("error: ") + e.what();
      add(r);
      continue;
    }
    for (const double div : opt.corpus_divisions) {
      MeshJob job = job_for(f);
      job.metric.kind = MetricSpec::Kind::Isotropic;
      job.metric.h = diag / div;
      Row r = run_one(fs::path(f).filename().string(), fmt::format("d/{:g}", div), job, 0.0);
      r.h = job.metric.h;
      add(std::move(r));
    }
    if (opt.geometry_metric) {  // no metric option: the geometry's (its default tolerance)
      add(run_one(fs::path(f).filename().string(), "geometry", job_for(f), 0.0));
    }
  }
  BenchResult res;
  res.table = format_rows(rows);
  for (const Row& r : rows)
    res.json["runs"].push_back({{"case", r.label},
                                {"size", r.size},
                                {"status", r.status},
                                {"patches", r.patches},
                                {"quads", r.quads},
                                {"folded", r.defects[static_cast<int>(Defect::Folded)]},
                                {"duplicate", r.defects[static_cast<int>(Defect::DuplicateFace)]},
                                {"non_manifold", r.defects[static_cast<int>(Defect::NonManifoldEdge)]},
                                {"shares_two_edges", r.defects[static_cast<int>(Defect::SharedEdges)]},
                                {"collapsed", r.defects[static_cast<int>(Defect::CollapsedEdge)]},
                                {"doublet", r.defects[static_cast<int>(Defect::Doublet)]},
                                {"curved_folded", r.defects[static_cast<int>(Defect::CurvedFolded)]},
                                {"watertight", r.watertight()},
                                {"min_sj", r.min_sj},
                                {"p5_sj", r.p5_sj},
                                {"area", r.area},
                                {"exact_area", r.exact},
                                {"seconds", r.seconds},
                                {"silent", r.silent()}});
  return res;
}

}  // namespace aniquad
