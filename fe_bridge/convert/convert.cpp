// convert_triangles(): a given background triangulation (a user's own, or Gmsh's) into quads,
// patch by patch, in each patch's CAD (u,v) or, without geometry, in its plane.
#include "fe_bridge/convert/convert.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/chart/planar.hpp"
#include "fe_bridge/driver/patch_work.hpp"
#include "fe_bridge/driver/progress.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/core/metric.hpp"

namespace aniquad {

namespace {

/// A patch in its (u,v) and the PatchMetric the SMT evaluates moved and new nodes with.
struct Charted {
  ChartedPatch cp;
  std::unique_ptr<PatchMetric> pm;
  std::string how;
};

Charted chart(int tag, const FeMesh& in, const std::vector<std::vector<std::int64_t>>& faces,
              const MetricField& metric, const ConvertOptions& opt) {
  Charted c;
  if (opt.model != nullptr) {
    const PatchInfo& p = opt.model->patch(tag);
    c.cp = chart_on_cad(
        p, in.nodes, faces, [&](std::int64_t, const Vec3& x) { return metric.at(x); }, true, opt.uv);
    c.pm = std::make_unique<SurfaceMetric>(*p.surface, metric);
    c.how = "the (u,v) of its " + p.type + " surface";
    return c;
  }
  std::vector<Vec3> pts;
  for (const auto& f : faces)
    for (std::int64_t g : f) pts.push_back(in.nodes[static_cast<std::size_t>(g)]);
  const PlanarChart plane = fit_plane(pts);
  if (!plane.is_planar(1e-6))
    throw std::invalid_argument(
        "patch " + std::to_string(tag) + " is not planar (off its best-fit plane by " +
        fmt::format("{:.3g}", plane.max_deviation) + ", size " + fmt::format("{:.3g}", plane.extent) +
        "): give the geometry it lies on (--case NAME or --geometry FILE)");
  auto pm = std::make_unique<PlanarMetric>(plane, metric);
  c.cp = chart_patch(tag, in.nodes, faces, plane, *pm);
  c.pm = std::move(pm);
  c.how = "its plane";
  return c;
}

void check_coincident_nodes(const FeMesh& in, const std::string& name) {
  std::vector<std::int64_t> used(in.cell_nodes.begin(), in.cell_nodes.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  auto at = [&](std::int64_t i) -> const Vec3& { return in.nodes[static_cast<std::size_t>(i)]; };
  std::sort(used.begin(), used.end(), [&](std::int64_t a, std::int64_t b) {
    const Vec3 &p = at(a), &q = at(b);
    return std::tie(p.x(), p.y(), p.z(), a) < std::tie(q.x(), q.y(), q.z(), b);
  });
  for (std::size_t k = 1; k < used.size(); ++k)
    if (at(used[k]) == at(used[k - 1])) {
      const Vec3& p = at(used[k]);
      throw std::invalid_argument(fmt::format(
          "{}: nodes {} and {} (0-based, in file order) are at the same point ({:.6g}, {:.6g}, {:.6g}): "
          "the triangulation overlaps itself or its patches do not share their boundary nodes",
          name, std::min(used[k], used[k - 1]), std::max(used[k], used[k - 1]), p.x(), p.y(), p.z()));
    }
}

ProgressEvent chart_event(const PatchReport& r, const Charted& c, double seconds) {
  ProgressEvent e;
  e.stage = "chart";
  e.patch = r.patch;
  e.seconds = seconds;
  e.counts = {{"nodes", static_cast<double>(c.cp.mesh.n_nodes())}};
  e.text = fmt::format("{:<10} patch {:>4} (rank 0): {} nodes into {} in {:.2f} s", "chart", r.patch,
                       c.cp.mesh.n_nodes(), c.how, seconds);
  return e;
}

}  // namespace

ConvertResult convert_triangles(const FeMesh& in, const MetricField& metric, const ConvertOptions& opt,
                                const ProgressFn& progress) {
  auto say = [&](const ProgressEvent& e) {
    if (progress) progress(e);
  };
  ConvertResult out;
  std::map<int, std::vector<std::vector<std::int64_t>>> by_patch;
  for (std::size_t c = 0; c < in.n_cells(); ++c) {
    const int tag = in.cell_tags.empty() ? 0 : in.cell_tags[c];
    std::vector<std::int64_t> f(in.cell_nodes.begin() + in.cell_offsets[c],
                                in.cell_nodes.begin() + in.cell_offsets[c + 1]);
    for (std::int64_t g : f)
      if (g < 0 || static_cast<std::size_t>(g) >= in.n_nodes())
        throw std::invalid_argument("cell " + std::to_string(c) + " refers to node " + std::to_string(g) +
                                    ", the mesh has " + std::to_string(in.n_nodes()) + " nodes");
    by_patch[tag].push_back(std::move(f));
  }
  if (by_patch.empty()) throw std::invalid_argument("the input has no triangle");
  check_coincident_nodes(in, opt.input_name);
  // Boundary nodes of every patch keep one output id (shared between patches); surface nodes
  // of each patch follow, patch by patch.
  std::vector<ChartedPatch> charted;
  std::vector<int> tags;
  std::map<std::int64_t, std::int64_t> boundary_id;
  for (auto& [tag, faces] : by_patch) {
    const auto t0 = Clock::now();
    PatchReport rep;
    rep.patch = tag;
    Charted ch = on_patch(tag, [&] { return chart(tag, in, faces, metric, opt); });
    say(chart_event(rep, ch, seconds_since(t0)));
    ChartedPatch& cp = ch.cp;
    rep.n_background_triangles = cp.mesh.n_triangles();
    const Surface* surface = opt.model != nullptr ? opt.model->patch(tag).surface.get() : nullptr;
    // The pipeline's stage 2 on the charted triangles (patch_work.hpp).
    PatchWork w{tag, std::move(cp.mesh), std::move(rep)};
    const CompactionMaps maps = quads_on_background(w, opt.smt, ch.pm.get(), surface, cp.local2global);
    cp.mesh = std::move(w.mesh);
    rep = std::move(w.report);
    if (rep.smt.status == SmtStatus::InvalidInput)
      throw std::invalid_argument("patch " + std::to_string(tag) + ": " + rep.smt.message);
    // Node ids of the boundary: boundary nodes never move and are never deleted, so their
    // local2global entry follows them through the compaction.
    std::vector<std::int64_t> l2g(static_cast<std::size_t>(cp.mesh.n_nodes()), -1);
    for (std::size_t i = 0; i < maps.node_old2new.size() && i < cp.local2global.size(); ++i)
      if (maps.node_old2new[i] >= 0) l2g[static_cast<std::size_t>(maps.node_old2new[i])] = cp.local2global[i];
    cp.local2global = std::move(l2g);
    cp.mesh.for_each_node([&](NodeH n) {
      if (cp.mesh.cls(n).kind != NodeKind::Surface) boundary_id.emplace(cp.local2global[n.idx], 0);
    });
    finish_patch_report(rep, cp.mesh, metric, cp.local2global);
    say(quads_event(rep));
    say(post_event(rep));
    out.report.patches.push_back(rep);
    tags.push_back(tag);
    charted.push_back(std::move(cp));
  }
  OutputMesh& m = out.mesh;
  for (auto& [g, id] : boundary_id) {
    id = static_cast<std::int64_t>(m.nodes.size());
    m.nodes.push_back(in.nodes[static_cast<std::size_t>(g)]);
  }
  for (std::size_t p = 0; p < charted.size(); ++p) {
    const ChartedPatch& cp = charted[p];
    std::vector<std::int64_t> id(static_cast<std::size_t>(cp.mesh.n_nodes()));
    cp.mesh.for_each_node([&](NodeH n) {
      if (cp.mesh.cls(n).kind != NodeKind::Surface) {
        id[n.idx] = boundary_id.at(cp.local2global[n.idx]);
      } else {
        id[n.idx] = static_cast<std::int64_t>(m.nodes.size());
        m.nodes.push_back(cp.mesh.xyz(n));
      }
    });
    cp.mesh.for_each_face([&](FaceH f) {
      const auto fn = cp.mesh.face_nodes(f);
      if (cp.mesh.is_quad(f)) {
        std::array<std::int64_t, 4> q{id[fn[0].idx], id[fn[1].idx], id[fn[2].idx], id[fn[3].idx]};
        if (cp.flipped) std::swap(q[1], q[3]);
        m.quads.push_back(q);
        m.quad_patch.push_back(tags[p]);
        m.quad_quality.push_back(scaled_jacobian(cp.mesh, f));
      } else {
        std::array<std::int64_t, 3> t{id[fn[0].idx], id[fn[1].idx], id[fn[2].idx]};
        if (cp.flipped) std::swap(t[1], t[2]);
        m.triangles.push_back(t);
        m.triangle_patch.push_back(tags[p]);
      }
    });
    // Patch boundary edges (an edge shared by two patches is listed once, by the first).
    cp.mesh.for_each_edge([&](EdgeH e) {
      if (!cp.mesh.is_boundary(e)) return;
      const HalfedgeH h = Mesh::halfedge(e, 0);
      std::array<std::int64_t, 2> ab{id[cp.mesh.from_node(h).idx], id[cp.mesh.to_node(h).idx]};
      if (ab[0] > ab[1]) std::swap(ab[0], ab[1]);
      m.boundary_edges.push_back(ab);
      m.edge_curve.push_back(tags[p]);
    });
  }
  std::vector<std::size_t> keep;
  {
    std::map<std::array<std::int64_t, 2>, std::size_t> seen;
    for (std::size_t i = 0; i < m.boundary_edges.size(); ++i)
      if (seen.emplace(m.boundary_edges[i], i).second) keep.push_back(i);
    std::vector<std::array<std::int64_t, 2>> e;
    std::vector<int> c;
    for (std::size_t i : keep) {
      e.push_back(m.boundary_edges[i]);
      c.push_back(m.edge_curve[i]);
    }
    m.boundary_edges = std::move(e);
    m.edge_curve = std::move(c);
  }
  for (const Vec3& x : m.nodes) m.node_metric.push_back(metric::to_voigt(metric.at(x)));
  finish_report(out.report);
  return out;
}

}  // namespace aniquad
