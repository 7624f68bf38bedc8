// quality_of_output(): an output mesh measured in its stored metric, planar or on its CAD.
#include "fe_bridge/quality/output_quality.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "fe_bridge/chart/cad_chart.hpp"
#include "fe_bridge/chart/planar.hpp"
#include "fe_bridge/quality/tangent_quality.hpp"
#include "mesher/cases/basic_metrics.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad {
namespace {

/// A planar patch in its best-fit plane, a curved one in its faces' tangent planes; the metric
/// of each node is its stored M3D restricted to the plane.
QualityReport without_cad(const OutputMesh& m, int patch, const std::vector<std::vector<std::int64_t>>& faces,
                          const QualityOptions& qo) {
  std::vector<Vec3> pts;
  for (const auto& f : faces)
    for (std::int64_t g : f) pts.push_back(m.nodes[static_cast<std::size_t>(g)]);
  const PlanarChart chart = fit_plane(pts);
  if (!chart.is_planar(1e-6)) return tangent_plane_quality(m, faces, qo.keep_values);
  ConstantMetric unit(Mat3::Identity());
  PlanarMetric pm(chart, unit);
  ChartedPatch cp = chart_patch(patch, m.nodes, faces, chart, pm);
  cp.mesh.for_each_node([&](NodeH n) {
    const Mat3 M3 = metric::from_voigt(m.node_metric[static_cast<std::size_t>(cp.local2global[n.idx])]);
    cp.mesh.set_metric(n, metric::surface_metric(M3, chart.e1, chart.e2));
  });
  return measure_quality(cp.mesh, qo);
}

}  // namespace

QualityReport patch_quality_on_surface(const Mesh& mesh, int patch, const MetricField& metric,
                                       std::span<const std::int64_t> node_ids, bool keep_face_values) {
  OutputMesh om;
  std::vector<std::int64_t> id(static_cast<std::size_t>(mesh.n_nodes_allocated()), -1);
  std::map<Classification, std::int64_t> cad;
  std::map<std::int64_t, std::int64_t> given;
  mesh.for_each_node([&](NodeH n) {
    const auto i = static_cast<std::size_t>(n.idx);
    const std::int64_t next = static_cast<std::int64_t>(om.nodes.size());
    std::int64_t k = next;
    if (!node_ids.empty() && i < node_ids.size() && node_ids[i] >= 0)
      k = given.emplace(node_ids[i], next).first->second;
    else if (node_ids.empty() && mesh.cls(n).kind != NodeKind::Surface)
      k = cad.emplace(mesh.cls(n), next).first->second;
    id[i] = k;
    if (k == next) {
      om.nodes.push_back(mesh.xyz(n));
      om.node_metric.push_back(metric::to_voigt(metric.at(mesh.xyz(n))));
    }
  });
  std::vector<std::vector<std::int64_t>> faces;
  mesh.for_each_face([&](FaceH f) {
    std::vector<std::int64_t> g;
    for (int j = 0; j < mesh.face_size(f); ++j)
      g.push_back(id[static_cast<std::size_t>(mesh.face_nodes(f)[j].idx)]);
    faces.push_back(std::move(g));
  });
  QualityOptions qo;
  qo.keep_values = keep_face_values;
  if (faces.empty()) return measure_quality(Mesh(), qo);
  return without_cad(om, patch, faces, qo);
}

bool measured_in_a_plane(const Mesh& mesh) {
  std::vector<Vec3> corners;  // as without_cad() fits its plane: every face's corners
  corners.reserve(4 * static_cast<std::size_t>(mesh.n_faces()));
  mesh.for_each_face([&](FaceH f) {
    for (const NodeH u : mesh.face_nodes(f))
      if (u.is_valid()) corners.push_back(mesh.xyz(u));
  });
  return corners.empty() || fit_plane(corners).is_planar(1e-6);
}

namespace {

/// Per allocated node: near, or on the CAD (the near side's nodes).
std::vector<char> near_side_nodes(const Mesh& mesh, const std::vector<char>& near) {
  std::vector<char> close(static_cast<std::size_t>(mesh.n_nodes_allocated()), 0);
  mesh.for_each_node([&](NodeH n) {
    const auto i = static_cast<std::size_t>(n.idx);
    close[i] = static_cast<char>((i < near.size() && near[i] != 0) || mesh.cls(n).kind != NodeKind::Surface);
  });
  return close;
}

bool touches(const Mesh& mesh, FaceH f, const std::vector<char>& mark) {
  for (const NodeH u : mesh.face_nodes(f))
    if (u.is_valid() && mark[static_cast<std::size_t>(u.idx)] != 0) return true;
  return false;
}

}  // namespace

std::vector<char> near_side_faces(const Mesh& mesh, const std::vector<char>& near) {
  const std::vector<char> close = near_side_nodes(mesh, near);
  std::vector<char> out(static_cast<std::size_t>(mesh.n_faces_allocated()), 0);
  mesh.for_each_face(
      [&](FaceH f) { out[static_cast<std::size_t>(f.idx)] = static_cast<char>(touches(mesh, f, close)); });
  return out;
}

std::optional<QualityReport> patch_quality_side(const Mesh& mesh, const MetricField& metric,
                                                const std::vector<char>& near, bool near_side,
                                                bool keep_face_values) {
  const auto nn = static_cast<std::size_t>(mesh.n_nodes_allocated());
  const std::vector<char> close = near_side_nodes(mesh, near);
  const std::vector<char> close_face = near_side_faces(mesh, near);
  // The faces given to the measure: every face for the far side; for the near side the faces
  // round its nodes and round their neighbours (an edge's far end needs its own normal).
  std::vector<char> given(static_cast<std::size_t>(mesh.n_faces_allocated()), 1);
  if (near_side) {
    std::vector<char> ring = close;
    mesh.for_each_face([&](FaceH f) {
      if (close_face[static_cast<std::size_t>(f.idx)] == 0) return;
      for (const NodeH u : mesh.face_nodes(f))
        if (u.is_valid()) ring[static_cast<std::size_t>(u.idx)] = 1;
    });
    mesh.for_each_face(
        [&](FaceH f) { given[static_cast<std::size_t>(f.idx)] = static_cast<char>(touches(mesh, f, ring)); });
  }
  OutputMesh om;
  std::vector<std::int64_t> id(nn, -1);
  std::map<Classification, std::int64_t> cad;
  std::vector<char> node_in;
  mesh.for_each_node([&](NodeH n) {
    const auto i = static_cast<std::size_t>(n.idx);
    const std::int64_t next = static_cast<std::int64_t>(om.nodes.size());
    const std::int64_t k =
        mesh.cls(n).kind != NodeKind::Surface ? cad.emplace(mesh.cls(n), next).first->second : next;
    id[i] = k;
    if (k == next) {
      om.nodes.push_back(mesh.xyz(n));
      om.node_metric.push_back({});  // filled below for the nodes the side uses
      node_in.push_back(static_cast<char>((close[i] != 0) == near_side));
    }
  });
  std::vector<std::vector<std::int64_t>> faces;
  TangentPart part;
  part.edge_either = near_side;
  std::vector<char> used(om.nodes.size(), 0);
  mesh.for_each_face([&](FaceH f) {
    if (given[static_cast<std::size_t>(f.idx)] == 0) return;
    std::vector<std::int64_t> g;
    for (int j = 0; j < mesh.face_size(f); ++j) {
      g.push_back(id[static_cast<std::size_t>(mesh.face_nodes(f)[j].idx)]);
      used[static_cast<std::size_t>(g.back())] = 1;
    }
    faces.push_back(std::move(g));
    part.face.push_back(static_cast<char>((close_face[static_cast<std::size_t>(f.idx)] != 0) == near_side));
  });
  std::vector<Vec3> pts;
  for (std::size_t k = 0; k < om.nodes.size(); ++k)
    if (used[k] != 0) {
      pts.push_back(om.nodes[k]);
      om.node_metric[k] = metric::to_voigt(metric.at(om.nodes[k]));
    }
  if (pts.empty() || fit_plane(pts).is_planar(1e-6)) return std::nullopt;
  part.node = std::move(node_in);
  return tangent_plane_quality(om, faces, keep_face_values, &part);
}

std::map<int, QualityReport> quality_of_output(const OutputMesh& m, const CadModel* model) {
  if (m.node_metric.size() != m.nodes.size())
    throw std::invalid_argument("the mesh file has no per-node metric");
  QualityOptions qo;
  qo.keep_values = false;
  std::map<int, QualityReport> out;
  const NodeMetric3 stored = [&](std::int64_t g, const Vec3&) {
    return metric::from_voigt(m.node_metric[static_cast<std::size_t>(g)]);
  };
  // A chart with a collapsed side (a sphere's pole, a cone's apex) has no (u,v) metric there:
  // the pole's fan would read inverted in (u,v) although it is valid on the surface.
  auto has_pole = [&](const PatchInfo& p) {
    for (const auto& loop : p.loops)
      for (const CurveUse& u : loop)
        if (model->curve(u.curve).is_degenerate) return true;
    return false;
  };
  for (const auto& [patch, faces] : faces_by_patch(m)) {
    if (model != nullptr && !has_pole(model->patch(patch))) {
      const ChartedPatch cp = chart_on_cad(model->patch(patch), m.nodes, faces, stored, false);
      out[patch] = measure_quality(cp.mesh, qo);
    } else {
      out[patch] = without_cad(m, patch, faces, qo);
    }
  }
  return out;
}

}  // namespace aniquad
