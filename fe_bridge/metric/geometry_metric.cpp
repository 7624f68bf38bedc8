#include "fe_bridge/metric/geometry_metric.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "adapt/curvature_metric.hpp"
#include "adapt/gradation.hpp"
#include "adapt/mesh_graph.hpp"
#include "adapt/point_metric_field.hpp"
#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/assemble.hpp"
#include "fe_bridge/driver/patch_work.hpp"
#include "mesher/background/background.hpp"
#include "mesher/cases/basic_metrics.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad {
namespace {

constexpr double kMaxAnisotropy = 30.0;

class IntersectionField final : public MetricField {
 public:
  IntersectionField(MetricFieldPtr a, MetricFieldPtr b) : a_(std::move(a)), b_(std::move(b)) {}
  [[nodiscard]] Mat3 at(const Vec3& x) const override { return metric::intersect(a_->at(x), b_->at(x)); }
  [[nodiscard]] std::string describe() const override { return a_->describe() + " ∩ " + b_->describe(); }

 private:
  MetricFieldPtr a_, b_;
};

/// The CAD curves a boundary node lies on (a CAD point: every curve from or to it).
std::vector<int> curves_at(const CadModel& model, const Classification& c) {
  std::vector<int> out;
  if (c.kind == NodeKind::Curve) out.push_back(c.tag);
  if (c.kind == NodeKind::Vertex)
    for (const CurveInfo& ci : model.curves)
      if (ci.start_point == c.tag || ci.end_point == c.tag) out.push_back(ci.tag);
  return out;
}

/// Thin features: a boundary node of a patch whose nearest boundary node across the patch (on
/// a curve that neither shares nor touches one of its own: not round a corner) is w away gets
/// sizes of at most w in that direction, so no quad spans the face's width (a strip narrower
/// than the curvature's size gets elements across it; along it the curvature's sizes stay).
/// O(boundary nodes²) per patch.
void thin_features(const CadModel& model, const Mesh& m, const std::vector<std::int64_t>& id, double h_max,
                   std::vector<Mat3>& M) {
  struct B {
    NodeH n;
    std::vector<int> curves, touching;  // its curves; the curves sharing a CAD point with them
  };
  std::vector<B> bs;
  m.for_each_node([&](NodeH n) {
    if (m.cls(n).kind == NodeKind::Surface) return;
    B b{n, curves_at(model, m.cls(n)), {}};
    for (const int c : b.curves) {
      const CurveInfo& ci = model.curve(c);
      for (const int pt : {ci.start_point, ci.end_point})
        if (pt >= 0)
          for (const int t : curves_at(model, {NodeKind::Vertex, pt, 0.0})) b.touching.push_back(t);
      b.touching.push_back(c);
    }
    bs.push_back(std::move(b));
  });
  for (const B& b : bs) {
    double best = h_max;
    Vec3 dir = Vec3::Zero();
    for (const B& c : bs) {
      bool near = false;  // c on a curve of b's or of a curve touching them
      for (const int t : c.curves)
        near = near || std::find(b.touching.begin(), b.touching.end(), t) != b.touching.end();
      if (near) continue;
      const Vec3 d = m.xyz(c.n) - m.xyz(b.n);
      if (d.norm() < best) best = d.norm(), dir = d;
    }
    if (!(best < h_max) || !(best > 0.0)) continue;
    const Vec3 u = dir.normalized();
    const Mat3 cap =
        u * u.transpose() / (best * best) + (Mat3::Identity() - u * u.transpose()) / (h_max * h_max);
    const auto k = static_cast<std::size_t>(id[static_cast<std::size_t>(b.n.idx)]);
    M[k] = metric::intersect(M[k], cap);
  }
}

/// The curvature metric at the nodes of a triangulation of every patch made at `sample`'s
/// sizes: nodes shared by patches (on curves, at CAD points) take the intersection.
std::shared_ptr<adapt::PointMetricField> sampled(const CadModel& model, const MetricField& sample,
                                                 const adapt::CurvatureMetricOptions& co, double beta,
                                                 const std::string& name) {
  const BackgroundOptions bo;
  const CurveSet curves = discretise_curves(model, sample, bo);
  const BoundaryNumbering numbering(model, curves.curves);
  FeMesh fe;
  fe.nodes = numbering.coordinates();
  std::vector<Mat3> M(fe.nodes.size(), Mat3::Zero());
  std::vector<bool> set(fe.nodes.size(), false);
  for (const PatchInfo& p : model.patches) {
    const Mesh m = mesh_patch(model, p.tag, curves, sample, bo);
    std::vector<std::int64_t> id(static_cast<std::size_t>(m.n_nodes_allocated()), -1);
    m.for_each_node([&](NodeH n) {
      std::int64_t g = -1;
      if (m.cls(n).kind == NodeKind::Surface) {
        g = static_cast<std::int64_t>(fe.nodes.size());
        fe.nodes.push_back(m.xyz(n));
        M.emplace_back(Mat3::Zero());
        set.push_back(false);
      } else {
        g = numbering.id(m.cls(n));
      }
      id[static_cast<std::size_t>(n.idx)] = g;
      const Mat3 Mn =
          adapt::curvature_metric(adapt::principal_curvatures(*p.surface, m.uv(n), p.uv_min, p.uv_max), co);
      const auto k = static_cast<std::size_t>(g);
      M[k] = set[k] ? metric::intersect(M[k], Mn) : Mn;
      set[k] = true;
    });
    thin_features(model, m, id, co.h_max, M);
    m.for_each_face([&](FaceH f) {
      const auto fn = m.face_nodes(f);
      const Vec3 a = (m.xyz(fn[1]) - m.xyz(fn[0])).cross(m.xyz(fn[2]) - m.xyz(fn[0]));
      if (!(a.norm() > 0.0)) return;  // a sliver flat in 3D: no edge for the gradation
      fe.add_cell({id[static_cast<std::size_t>(fn[0].idx)], id[static_cast<std::size_t>(fn[1].idx)],
                   id[static_cast<std::size_t>(fn[2].idx)]});
      fe.cell_tags.push_back(p.tag);
    });
  }
  for (std::size_t i = 0; i < M.size(); ++i)  // a CAD point on no meshed patch
    if (!set[i]) M[i] = Mat3::Identity() / (co.h_max * co.h_max);
  if (beta > 0.0 && fe.n_cells() > 0) {
    const adapt::MeshGraph g = adapt::build_graph(fe);
    adapt::GradationOptions go;
    go.beta = beta;
    (void)adapt::gradate(fe, g, M, go);
  }
  // At most kMaxAnisotropy between the sizes at a node: the curvature of a thin cylinder and a
  // thin face's width ask for more, which the background's (u,v) point location did not
  // survive (OCC's MODERN_Chair_1).
  for (Mat3& Mi : M) {
    const Eigen::SelfAdjointEigenSolver<Mat3> es(Mi);
    const Vec3 lam =
        es.eigenvalues().cwiseMax(es.eigenvalues().maxCoeff() / (kMaxAnisotropy * kMaxAnisotropy));
    Mi = es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
  }
  return std::make_shared<adapt::PointMetricField>(std::move(fe.nodes), std::move(M), name);
}

}  // namespace

double model_diagonal(const CadModel& model) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const PointInfo& p : model.points) lo = lo.cwiseMin(p.xyz), hi = hi.cwiseMax(p.xyz);
  for (const CurveInfo& c : model.curves) {
    const auto [t0, t1] = c.geom->range();
    for (int k = 0; k <= 8; ++k) {
      const double t = t0 + (t1 - t0) * k / 8.0;
      Vec3 x;
      c.geom->evaluate({&t, 1}, {&x, 1}, {});
      lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    }
  }
  for (const PatchInfo& p : model.patches) {  // a surface bulges past its curves (a sphere's seam)
    std::vector<Vec2> uv;
    for (int i = 0; i <= 6; ++i)
      for (int j = 0; j <= 6; ++j)
        uv.push_back(p.uv_min +
                     Vec2(i / 6.0 * (p.uv_max - p.uv_min).x(), j / 6.0 * (p.uv_max - p.uv_min).y()));
    std::vector<Vec3> x(uv.size());
    p.surface->evaluate(uv, x, {}, {});
    for (const Vec3& q : x) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  }
  return lo.x() <= hi.x() ? (hi - lo).norm() : 0.0;
}

MetricFieldPtr geometry_metric(const CadModel& model, const GeometryMetricOptions& opt) {
  const double diag = model_diagonal(model);
  if (!(diag > 0.0))
    throw std::invalid_argument(model.source + ": the model has no extent for a geometry metric");
  adapt::CurvatureMetricOptions co;
  co.hausd = opt.hausd > 0.0 ? opt.hausd : 1e-3 * diag;
  co.h_max = opt.h_max > 0.0 ? opt.h_max : diag / 20.0;
  co.h_min = opt.h_min > 0.0 ? opt.h_min : std::min(co.hausd, co.h_max);
  for (const auto& [name, v] :
       {std::pair{"--hausd", opt.hausd}, {"--hmin", opt.h_min}, {"--hmax", opt.h_max}})
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(
          fmt::format("geometry metric: {} must be finite and ≥ 0 (value {})", name, v));
  const std::string name =
      fmt::format("geometry: hausd {:.4g}, h in [{:.4g}, {:.4g}]", co.hausd, co.h_min, co.h_max);
  MetricFieldPtr field = std::make_shared<IsotropicMetric>(co.h_max);
  const double limit = opt.max_quads > 0.0 ? opt.max_quads : default_max_quads();
  for (int k = 0; k <= std::max(opt.refinements, 0); ++k) {
    if (k > 0) {  // the samples follow the sizes found: refuse sizes no machine holds first
      const JobSize js = estimate_job_size(model, *field);
      if (!(js.quads <= limit) || !(js.curve_segments <= limit))
        throw std::invalid_argument(fmt::format(
            "{}: the geometry metric (--hausd {:.3g}, --hmin {:.3g}) asks for about {:.3g} quads, more than "
            "--max-quads {:.3g}: give a larger --hausd or --hmin",
            model.source, co.hausd, co.h_min, js.quads, limit));
    }
    field = sampled(model, *field, co, opt.gradation, name);
  }
  return field;
}

MetricFieldPtr intersect_fields(MetricFieldPtr a, MetricFieldPtr b) {
  return std::make_shared<IntersectionField>(std::move(a), std::move(b));
}

}  // namespace aniquad
