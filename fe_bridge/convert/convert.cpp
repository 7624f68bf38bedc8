// convert_triangles(): a given background triangulation (a user's own, or Gmsh's) into quads,
// patch by patch, in each patch's CAD (u,v) or, without geometry, in its plane.
#include "fe_bridge/convert/convert.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <tuple>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/chart/planar.hpp"
#include "fe_bridge/driver/assemble.hpp"
#include "fe_bridge/driver/patch_work.hpp"
#include "fe_bridge/driver/pipeline.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/core/stopwatch.hpp"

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

/// The nodes on the charted patches' boundaries (CAD-free: classified NodeKind::Curve with
/// t = the input id, chart.hpp), numbered in input order; the boundary edges patch by patch,
/// each listed once, by the first patch it bounds.
class GivenNumbering final : public NodeNumbering {
 public:
  GivenNumbering(const FeMesh& in, const std::vector<PatchWork>& patches) : in_(in) {
    for (const PatchWork& w : patches)
      w.mesh.for_each_node([&](NodeH n) {
        if (w.mesh.cls(n).kind != NodeKind::Surface) id_.emplace(input_id(w.mesh.cls(n)), 0);
      });
    std::int64_t next = 0;
    for (auto& [g, id] : id_) id = next++;
    std::set<std::array<std::int64_t, 2>> seen;
    for (const PatchWork& w : patches)
      w.mesh.for_each_edge([&](EdgeH e) {
        if (!w.mesh.is_boundary(e)) return;
        const HalfedgeH h = Mesh::halfedge(e, 0);
        std::array<std::int64_t, 2> ab{id(w.mesh.cls(w.mesh.from_node(h))),
                                       id(w.mesh.cls(w.mesh.to_node(h)))};
        if (ab[0] > ab[1]) std::swap(ab[0], ab[1]);
        if (seen.insert(ab).second) edges_.push_back({ab[0], ab[1], w.patch});
      });
  }
  [[nodiscard]] std::int64_t id(const Classification& c) const override {
    const auto it = id_.find(input_id(c));
    if (c.kind == NodeKind::Surface || it == id_.end())
      throw std::logic_error(fmt::format("node {} is not on a patch boundary", input_id(c)));
    return it->second;
  }
  [[nodiscard]] std::int64_t size() const override { return static_cast<std::int64_t>(id_.size()); }
  [[nodiscard]] std::vector<Vec3> coordinates() const override {
    std::vector<Vec3> x;
    for (const auto& [g, id] : id_) x.push_back(in_.nodes[static_cast<std::size_t>(g)]);
    return x;
  }
  [[nodiscard]] std::vector<CurveEdge> edges() const override { return edges_; }

 private:
  static std::int64_t input_id(const Classification& c) { return static_cast<std::int64_t>(c.t); }
  const FeMesh& in_;
  std::map<std::int64_t, std::int64_t> id_;  ///< input id → output id
  std::vector<CurveEdge> edges_;
};

/// The pipeline's patches from a triangulation at hand: stage 1 charts each patch's triangles.
class GivenPatches final : public PatchSource {
 public:
  GivenPatches(const FeMesh& in, std::map<int, std::vector<std::vector<std::int64_t>>> faces,
               const MetricField& metric, const ConvertOptions& opt)
      : in_(in), faces_(std::move(faces)), metric_(metric), opt_(opt), charts_(faces_.size()) {}
  [[nodiscard]] std::vector<int> tags() const override {
    std::vector<int> t;
    for (const auto& [tag, f] : faces_) t.push_back(tag);
    return t;
  }
  void prepare(StagesResult&, const ProgressFn&) override {}
  [[nodiscard]] double cost(std::size_t i) const override {
    return 0.5 *
           static_cast<double>(std::next(faces_.begin(), static_cast<std::ptrdiff_t>(i))->second.size());
  }
  [[nodiscard]] std::string first_stage() const override { return "chart"; }
  [[nodiscard]] PatchWork background(std::size_t i) override {
    const auto& [tag, faces] = *std::next(faces_.begin(), static_cast<std::ptrdiff_t>(i));
    const auto t0 = Clock::now();
    Charted ch = on_patch(tag, [&] { return chart(tag, in_, faces, metric_, opt_); });
    PatchWork w;
    w.patch = tag;
    w.mesh = std::move(ch.cp.mesh);
    w.report.patch = tag;
    w.report.n_background_triangles = w.mesh.n_triangles();
    w.report.seconds_background = seconds_since(t0);
    charts_[i] = {std::move(ch.pm), std::move(ch.how), ch.cp.flipped ? -1 : 1};
    return w;
  }
  [[nodiscard]] ProgressEvent background_event(std::size_t i, const PatchReport& r) const override {
    ProgressEvent e;
    e.stage = "chart";
    e.patch = r.patch;
    e.rank = r.rank;
    e.seconds = r.seconds_background;
    e.counts = {{"triangles", static_cast<double>(r.n_background_triangles)}};
    e.text = fmt::format("{:<10} patch {:>4} (rank {}): {} triangles into {} in {:.2f} s", "chart", r.patch,
                         r.rank, r.n_background_triangles, charts_[i].how.empty() ? "(u,v)" : charts_[i].how,
                         r.seconds_background);
    return e;
  }
  void quads(PatchWork& w) override {
    const std::size_t i = index(w.patch);
    const Surface* surface = opt_.model != nullptr ? opt_.model->patch(w.patch).surface.get() : nullptr;
    static_cast<void>(quads_on_background(w, opt_.smt, charts_[i].pm.get(), surface, {}));
    if (w.report.smt.status == SmtStatus::InvalidInput)
      throw std::invalid_argument("patch " + std::to_string(w.patch) + ": " + w.report.smt.message);
    finish_patch_report(w.report, w.mesh, metric_);
  }
  [[nodiscard]] bool makes_quads() const override { return true; }
  /// +1, or −1 where the chart reversed the faces (the output turns them back).
  [[nodiscard]] int orientation(int tag) const { return charts_[index(tag)].orientation; }

 private:
  [[nodiscard]] std::size_t index(int tag) const {
    return static_cast<std::size_t>(std::distance(faces_.begin(), faces_.find(tag)));
  }
  struct Chart {
    std::unique_ptr<PatchMetric> pm;
    std::string how;
    int orientation = 1;
  };
  const FeMesh& in_;
  std::map<int, std::vector<std::vector<std::int64_t>>> faces_;
  const MetricField& metric_;
  const ConvertOptions& opt_;
  std::vector<Chart> charts_;  ///< per patch (tag order), filled by stage 1
};

}  // namespace

ConvertResult convert_triangles(const FeMesh& in, const MetricField& metric, const ConvertOptions& opt,
                                const ProgressFn& progress) {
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
  // The pipeline (pipeline.hpp) on one rank, its stage 1 the charts.
  GivenPatches source(in, std::move(by_patch), metric, opt);
  StagesResult s = run_stages(source, SerialTeam{}, progress);
  ConvertResult out;
  out.report = std::move(s.report);
  const GivenNumbering numbering(in, s.mine);
  std::vector<PatchOutput> outs;
  for (const PatchWork& w : s.mine) outs.push_back({w.patch, source.orientation(w.patch), &w.mesh});
  out.mesh = assemble(outs, numbering, &metric, numbering.size(), true);
  return out;
}

}  // namespace aniquad
