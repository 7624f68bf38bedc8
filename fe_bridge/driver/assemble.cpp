#include "fe_bridge/driver/assemble.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "fe_bridge/driver/order2.hpp"
#include "fe_bridge/quality/output_quality.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/core/quality.hpp"

namespace aniquad {

BoundaryNumbering::BoundaryNumbering(const CadModel& model, std::span<const CurveDiscretisation> curves)
    : model_(model) {
  for (const auto& p : model.points) point_tags_.push_back(p.tag);
  n_ = static_cast<std::int64_t>(point_tags_.size());
  for (const auto& ci : model.curves) {
    auto it = std::find_if(curves.begin(), curves.end(),
                           [&](const CurveDiscretisation& c) { return c.curve == ci.tag; });
    if (it == curves.end())
      throw std::logic_error("curve " + std::to_string(ci.tag) + " has no discretisation");
    if (it->t.size() < 2)
      throw std::logic_error("curve " + std::to_string(ci.tag) + " has " + std::to_string(it->t.size()) +
                             " nodes (at least 2 expected)");
    Entry e{ci.tag, n_, it->t, ci.start_point, ci.end_point};
    // A closed curve without CAD points keeps its end nodes as curve nodes: t[0] is its own
    // node and t[n] is the same point again.
    const auto n_interior = static_cast<std::int64_t>(it->t.size()) - 2 + (ci.start_point < 0 ? 1 : 0);
    n_ += n_interior;
    curves_.push_back(std::move(e));
  }
}

std::int64_t BoundaryNumbering::point_id(int tag) const {
  auto it = std::find(point_tags_.begin(), point_tags_.end(), tag);
  if (it == point_tags_.end()) throw std::logic_error("node on unknown CAD point " + std::to_string(tag));
  return it - point_tags_.begin();
}

std::int64_t BoundaryNumbering::id_at(const Entry& e, std::size_t i) const {
  const std::size_t last = e.t.size() - 1;
  if (i == 0 && e.start_point >= 0) return point_id(e.start_point);
  if (i == last && e.end_point >= 0) return point_id(e.end_point);
  if (e.start_point < 0) return e.first + static_cast<std::int64_t>(i == last ? 0 : i);  // closed, point-less
  return e.first + static_cast<std::int64_t>(i) - 1;
}

std::int64_t BoundaryNumbering::id(const Classification& c) const {
  if (c.kind == NodeKind::Vertex) return point_id(c.tag);
  if (c.kind != NodeKind::Curve) throw std::logic_error("surface node has no boundary id");
  auto it = std::find_if(curves_.begin(), curves_.end(), [&](const Entry& e) { return e.curve == c.tag; });
  if (it == curves_.end()) throw std::logic_error("node on unknown curve " + std::to_string(c.tag));
  auto pos = std::lower_bound(it->t.begin(), it->t.end(), c.t);
  if (pos == it->t.end() || *pos != c.t)
    throw std::logic_error("node on curve " + std::to_string(c.tag) + " at t = " + std::to_string(c.t) +
                           " is not one of its discretisation nodes");
  return id_at(*it, static_cast<std::size_t>(pos - it->t.begin()));
}

std::vector<NodeNumbering::CurveEdge> BoundaryNumbering::edges() const {
  const CadModel& model = model_;
  std::vector<CurveEdge> out;
  for (const Entry& e : curves_) {
    if (model.curve(e.curve).is_degenerate) continue;
    for (std::size_t i = 0; i + 1 < e.t.size(); ++i) out.push_back({id_at(e, i), id_at(e, i + 1), e.curve});
  }
  return out;
}

std::vector<Vec3> BoundaryNumbering::coordinates() const {
  const CadModel& model = model_;
  std::vector<Vec3> out(static_cast<std::size_t>(n_));
  for (std::size_t i = 0; i < point_tags_.size(); ++i) out[i] = model.point(point_tags_[i]).xyz;
  for (const Entry& e : curves_) {
    const auto& geom = *model.curve(e.curve).geom;
    const std::size_t begin = e.start_point < 0 ? 0 : 1;
    const std::size_t end = e.t.size() - 1;
    std::vector<double> ts(e.t.begin() + static_cast<std::ptrdiff_t>(begin),
                           e.t.begin() + static_cast<std::ptrdiff_t>(end));
    std::vector<Vec3> xyz(ts.size());
    geom.evaluate(ts, xyz, {});
    for (std::size_t k = 0; k < ts.size(); ++k) out[static_cast<std::size_t>(e.first) + k] = xyz[k];
  }
  return out;
}

PatchCounts count_patch(const Mesh& m) {
  PatchCounts c;
  m.for_each_node([&](NodeH n) { c.surface_nodes += m.cls(n).kind == NodeKind::Surface ? 1 : 0; });
  c.quads = m.n_quads();
  c.triangles = m.n_triangles();
  c.order2_nodes = c.quads + static_cast<std::int64_t>(order2_inner_edges(m).size());
  return c;
}

std::int64_t first_surface_id(const BoundaryNumbering& numbering, int order) {
  return numbering.size() + (order == 2 ? static_cast<std::int64_t>(numbering.edges().size()) : 0);
}

OutputMesh assemble_model(
    std::span<const PatchOutput> patches, const BoundaryNumbering& numbering, const MetricField* metric,
    std::int64_t surface_offset, bool include_boundary, int order, const CadModel& model,
    const std::function<std::vector<std::size_t>(const std::vector<std::size_t>&)>& unite,
    std::vector<CurvedDefect>& curved) {
  AssembleOptions ao;
  ao.order = order;
  ao.model = &model;
  ao.curved_defects = &curved;
  std::vector<std::size_t> want;
  ao.want_straight = &want;
  OutputMesh out = assemble(patches, numbering, metric, surface_offset, include_boundary, ao);
  if (order != 2) return out;
  std::vector<std::size_t> all = unite(want);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  if (all.empty()) return out;
  const std::vector<CurvedDefect> first = std::move(curved);
  curved.clear();
  ao.straight_curve_edges = all;
  ao.want_straight = nullptr;
  out = assemble(patches, numbering, metric, surface_offset, include_boundary, ao);
  curved = merge_passes(first, curved, include_boundary ? all.size() : 0);
  return out;
}

std::vector<Vec3> BoundaryNumbering::edge_midpoints() const {
  std::vector<Vec3> out;
  for (const Entry& e : curves_) {
    const CurveInfo& ci = model_.curve(e.curve);
    if (ci.is_degenerate) continue;
    for (std::size_t i = 0; i + 1 < e.t.size(); ++i)
      out.push_back(curve_midpoint(*ci.geom, e.t[i], e.t[i + 1]));
  }
  return out;
}

namespace {

void add_boundary(OutputMesh& out, const NodeNumbering& numbering, const MetricField* metric,
                  bool with_metric) {
  out.nodes = numbering.coordinates();
  if (with_metric && metric != nullptr)
    for (const Vec3& x : out.nodes) out.node_metric.push_back(metric::to_voigt(metric->at(x)));
  for (const auto& e : numbering.edges()) {
    out.boundary_edges.push_back({e.a, e.b});
    out.edge_curve.push_back(e.curve);
  }
}

}  // namespace

OutputMesh assemble(std::span<const PatchOutput> patches, const NodeNumbering& numbering,
                    const MetricField* metric, std::int64_t surface_offset, bool include_boundary,
                    const AssembleOptions& opt) {
  OutputMesh out;
  CurveEdgeMiddles middles;
  if (opt.order == 2) {
    const auto* bn = dynamic_cast<const BoundaryNumbering*>(&numbering);
    if (bn == nullptr || opt.model == nullptr)
      throw std::logic_error("order 2 needs the CAD model's numbering");
    middles.first_id = numbering.size();
    for (const auto& e : numbering.edges()) {
      middles.ends.push_back({e.a, e.b});
      middles.curve.push_back(e.curve);
    }
    middles.xyz = bn->edge_midpoints();
    if (!opt.straight_curve_edges.empty()) {
      const std::vector<Vec3> x = numbering.coordinates();
      for (std::size_t k : opt.straight_curve_edges) {
        const auto& e = middles.ends.at(k);
        middles.xyz[k] = 0.5 * (x[static_cast<std::size_t>(e[0])] + x[static_cast<std::size_t>(e[1])]);
      }
      middles.straight = opt.straight_curve_edges;
    }
  } else if (opt.order != 1) {
    throw std::logic_error("order " + std::to_string(opt.order) + " (1 or 2)");
  }
  if (include_boundary) {
    add_boundary(out, numbering, metric, opt.with_metric);
    for (std::size_t k = 0; k < middles.xyz.size(); ++k)
      out.edge_middle.push_back(middles.first_id + static_cast<std::int64_t>(k));
    for (const Vec3& x : middles.xyz) {
      out.nodes.push_back(x);
      if (opt.with_metric && metric != nullptr) out.node_metric.push_back(metric::to_voigt(metric->at(x)));
    }
    out.node_offset = 0;
  } else {
    out.node_offset = surface_offset;
  }
  std::int64_t next_surface = surface_offset;
  for (const PatchOutput& po : patches) {
    const Mesh& m = *po.mesh;
    std::vector<std::int64_t> gid(static_cast<std::size_t>(m.n_nodes_allocated()), -1);
    m.for_each_node([&](NodeH n) {
      const Classification& c = m.cls(n);
      if (c.kind == NodeKind::Surface) {
        gid[n.idx] = next_surface++;
        out.nodes.push_back(m.xyz(n));
        if (opt.with_metric && metric != nullptr)
          out.node_metric.push_back(metric::to_voigt(metric->at(m.xyz(n))));
      } else {
        gid[n.idx] = numbering.id(c);
      }
    });
    std::vector<std::array<std::int64_t, 5>> high;
    if (opt.order == 2) {
      const std::size_t before = out.nodes.size();
      high = elevate_patch(m, opt.model->patch(po.patch), gid, middles, next_surface, 0, out.nodes,
                           opt.curved_defects, opt.want_straight);
      next_surface += static_cast<std::int64_t>(out.nodes.size() - before);
      if (opt.with_metric && metric != nullptr)
        for (std::size_t i = before; i < out.nodes.size(); ++i)
          out.node_metric.push_back(metric::to_voigt(metric->at(out.nodes[i])));
    }
    std::size_t k_quad = 0;
    // The scaled Jacobian on the surface, as the report measures it (output_quality.hpp); in
    // (u,v) without a field (a quad of a pole's fan is degenerate there, not on the surface).
    std::vector<double> sj;
    if (opt.with_quality && metric != nullptr) {
      if (po.face_sj != nullptr && po.face_sj->size() == static_cast<std::size_t>(m.n_faces()))
        sj = *po.face_sj;
      else
        sj = patch_quality_on_surface(m, po.patch, *metric, gid, true).face_scaled_jacobian;
    }
    std::size_t k_face = 0;
    m.for_each_face([&](FaceH f) {
      const auto fn = m.face_nodes(f);
      const std::size_t k = k_face++;
      if (m.is_quad(f)) {
        std::array<std::int64_t, 4> q{gid[fn[0].idx], gid[fn[1].idx], gid[fn[2].idx], gid[fn[3].idx]};
        if (po.orientation < 0) std::swap(q[1], q[3]);
        out.quads.push_back(q);
        if (opt.order == 2) {
          std::array<std::int64_t, 5> h = high[k_quad];
          // Reversed corners 0 3 2 1: the edges 03 32 21 10 are the mesh's 3, 2, 1, 0.
          if (po.orientation < 0) h = {h[3], h[2], h[1], h[0], h[4]};
          out.quad_high.push_back(h);
        }
        ++k_quad;
        out.quad_patch.push_back(po.patch);
        if (opt.with_quality) out.quad_quality.push_back(k < sj.size() ? sj[k] : scaled_jacobian(m, f));
      } else {
        std::array<std::int64_t, 3> t{gid[fn[0].idx], gid[fn[1].idx], gid[fn[2].idx]};
        if (po.orientation < 0) std::swap(t[1], t[2]);
        out.triangles.push_back(t);
        out.triangle_patch.push_back(po.patch);
      }
    });
  }
  return out;
}

}  // namespace aniquad
