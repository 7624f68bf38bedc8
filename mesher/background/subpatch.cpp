#include "mesher/background/subpatch.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "mesher/background/surface_metric.hpp"

namespace aniquad {
namespace {

using Loop = std::vector<BoundaryNode>;

constexpr double kPi = 3.14159265358979323846;
/// The complexity of a piece: its (u,v) bounding box sampled on this many cells a side.
constexpr int kGrid = 48;
/// A cut makes at its ends no corner smaller than this (15°, in the metric at the end node; a
/// rotated 8:1 metric already makes the unit square's own corners 17°).
constexpr double kMinCutAngle = kPi / 12.0;
/// Recursion depth: at most 2^kMaxDepth pieces.
constexpr int kMaxDepth = 10;

double signed_area(const Loop& l) {
  double a = 0.0;
  for (std::size_t i = 0, j = l.size() - 1; i < l.size(); j = i++)
    a += l[j].uv.x() * l[i].uv.y() - l[i].uv.x() * l[j].uv.y();
  return 0.5 * a;
}

std::vector<Vec2> points(const Loop& poly) {
  std::vector<Vec2> p;
  p.reserve(poly.size());
  for (const BoundaryNode& b : poly) p.push_back(b.uv);
  return p;
}

bool inside(const Loop& poly, const Vec2& q) {
  const std::vector<Vec2> p = points(poly);
  return inside_loops({&p, 1}, q);
}

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Whether the open segments ab and cd cross (touching at an end does not count).
bool crosses(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

/// The counter-clockwise angle from direction `to_next` to `to_prev` (the interior angle of a
/// CCW polygon at a node), measured in the metric M.
double interior_angle(const Vec2& to_next, const Vec2& to_prev, const Mat2& M) {
  const Eigen::LLT<Mat2> llt(M);
  const Mat2 U = llt.matrixU();  // |x|_M = |U x|
  const Vec2 a = U * to_next, b = U * to_prev;
  double t = std::atan2(cross(a, b), a.dot(b));
  if (t < 0) t += 2.0 * kPi;
  return t;
}

using Samples = ComplexitySamples;

Samples sample(const Loop& poly, const SurfaceMetric& sm) {
  const std::vector<Vec2> p = points(poly);
  return sample_complexity({&p, 1}, sm, kGrid);
}

/// Metric length of the straight (u,v) segment a → b, and the cumulative length at `n`
/// equal sub-intervals (lengths[k] at a + (b − a) k / n).
std::vector<double> cumulative_length(const Vec2& a, const Vec2& b, const SurfaceMetric& sm, int n) {
  std::vector<Vec2> mid(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) mid[static_cast<std::size_t>(k)] = a + (b - a) * ((k + 0.5) / n);
  std::vector<Vec3> xyz(mid.size());
  std::vector<Mat2> M(mid.size());
  sm.eval_batch(mid, xyz, M);
  std::vector<double> s{0.0};
  const Vec2 d = (b - a) / n;
  for (const Mat2& m : M) s.push_back(s.back() + std::sqrt(std::max(0.0, d.dot(m * d))));
  return s;
}

struct Cut {
  std::size_t p = 0, q = 0;  ///< the end nodes (indices into the piece's loop)
  double length = 0.0;       ///< metric length
};

/// The cut along x_axis = c snapped to boundary nodes, if it is valid.
std::optional<Cut> cut_at(const Loop& poly, int axis, double c, const SurfaceMetric& sm) {
  const std::size_t n = poly.size();
  std::vector<std::size_t> ends;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double xi = poly[i].uv[axis] - c, xj = poly[j].uv[axis] - c;
    if ((xi >= 0) != (xj >= 0)) ends.push_back(std::abs(xi) <= std::abs(xj) ? i : j);
  }
  if (ends.size() != 2) return std::nullopt;
  Cut cut{std::min(ends[0], ends[1]), std::max(ends[0], ends[1]), 0.0};
  const std::size_t gap = cut.q - cut.p;
  if (gap < 2 || gap > n - 2) return std::nullopt;  // the same or neighbouring nodes
  const Vec2 a = poly[cut.p].uv, b = poly[cut.q].uv;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (i == cut.p || j == cut.p || i == cut.q || j == cut.q) continue;
    if (crosses(a, b, poly[i].uv, poly[j].uv)) return std::nullopt;
  }
  if (!inside(poly, 0.5 * (a + b))) return std::nullopt;
  // The four corners the cut makes at its ends, in the metric there.
  for (const std::size_t e : {cut.p, cut.q}) {
    const std::size_t prev = (e + n - 1) % n, next = (e + 1) % n;
    const Vec2 other = (e == cut.p ? b : a) - poly[e].uv;
    Mat2 M;
    sm.eval(poly[e].uv, nullptr, &M);
    if (interior_angle(poly[next].uv - poly[e].uv, other, M) < kMinCutAngle ||
        interior_angle(other, poly[prev].uv - poly[e].uv, M) < kMinCutAngle)
      return std::nullopt;
  }
  cut.length = cumulative_length(a, b, sm, 64).back();
  return cut;
}

/// The complexity-halving cut of a piece: u or v = the samples' weighted median (then the 40 %
/// and 60 % quantiles), the shorter valid one.
std::optional<Cut> best_cut(const Loop& poly, const Samples& s, const SurfaceMetric& sm) {
  for (const double quantile : {0.5, 0.4, 0.6}) {
    std::optional<Cut> best;
    for (int axis = 0; axis < 2; ++axis) {
      std::vector<std::size_t> order(s.uv.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t x, std::size_t y) { return s.uv[x][axis] < s.uv[y][axis]; });
      double acc = 0.0, c = 0.0;
      for (const std::size_t i : order) {
        acc += s.w[i];
        c = s.uv[i][axis];
        if (acc >= quantile * s.total) break;
      }
      const std::optional<Cut> k = cut_at(poly, axis, c, sm);
      if (k && (!best || k->length < best->length)) best = k;
    }
    if (best) return best;
  }
  return std::nullopt;
}

class Decomposer {
 public:
  Decomposer(const Surface& surface, const MetricField& field, double max_quads, SubPatches& out)
      : sm_(surface, field), max_quads_(max_quads), out_(out) {}

  void split(const Loop& poly, int depth) {
    const Samples s = sample(poly, sm_);
    std::optional<Cut> cut;
    if (s.total > max_quads_ && depth < kMaxDepth) cut = best_cut(poly, s, sm_);
    if (!cut) {
      out_.pieces.push_back({poly});
      out_.piece_cost.push_back(s.total);
      return;
    }
    const std::size_t n = poly.size();
    const int along_a = static_cast<int>(cut->q - cut->p);  // segments p → q on the boundary
    int segments = std::max(1, static_cast<int>(std::lround(cut->length)));
    if ((along_a + segments) % 2 != 0)
      segments = (cut->length >= segments || segments == 1) ? segments + 1 : segments - 1;
    const int id = static_cast<int>(out_.cut_segments.size());
    out_.cut_segments.push_back(segments);
    // Nodes at equal metric length along p → q.
    const Vec2 a = poly[cut->p].uv, b = poly[cut->q].uv;
    const int fine = std::max(64, 8 * segments);
    const std::vector<double> s_len = cumulative_length(a, b, sm_, fine);
    std::vector<BoundaryNode> inner;  // p → q, ends excluded
    std::size_t j = 0;
    for (int k = 1; k < segments; ++k) {
      const double target = s_len.back() * k / segments;
      while (j + 1 < s_len.size() && s_len[j + 1] < target) ++j;
      const double span = s_len[j + 1] - s_len[j];
      const double f = span > 0.0 ? (target - s_len[j]) / span : 0.0;
      const Vec2 uv = a + (b - a) * ((static_cast<double>(j) + f) / fine);
      BoundaryNode node{uv, Vec3::Zero(), {NodeKind::Curve, kCutTagBase - id, static_cast<double>(k)}};
      sm_.eval(uv, &node.xyz, nullptr);
      inner.push_back(node);
    }
    Loop first, second;
    for (std::size_t i = cut->p; i <= cut->q; ++i) first.push_back(poly[i]);
    first.insert(first.end(), inner.rbegin(), inner.rend());
    for (std::size_t i = cut->q; i != cut->p; i = (i + 1) % n) second.push_back(poly[i]);
    second.push_back(poly[cut->p]);
    second.insert(second.end(), inner.begin(), inner.end());
    split(first, depth + 1);
    split(second, depth + 1);
  }

 private:
  SurfaceMetric sm_;
  double max_quads_;
  SubPatches& out_;
};

}  // namespace

SubPatches decompose_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                           const MetricField& field, double max_quads) {
  SubPatches out;
  out.patch = patch_tag;
  std::vector<std::vector<BoundaryNode>> loops = patch_boundary(model, patch_tag, curves);
  const PatchInfo& p = model.patch(patch_tag);
  bool cuttable = max_quads > 0.0 && loops.size() == 1 && loops[0].size() >= 4;
  for (const CurveUse& u : p.loops.front())
    if (model.curve(u.curve).is_degenerate) cuttable = false;
  for (const auto& l : loops)
    for (const BoundaryNode& b : l)
      if (b.pole_free >= 0) cuttable = false;
  if (!cuttable) {
    out.pieces.push_back(std::move(loops));
    out.piece_cost.push_back(0.0);
    return out;
  }
  Loop outer = std::move(loops[0]);
  const bool reversed = signed_area(outer) < 0.0;
  if (reversed) std::reverse(outer.begin(), outer.end());
  Decomposer d(*p.surface, field, max_quads, out);
  d.split(outer, 0);
  if (reversed)
    for (auto& piece : out.pieces) std::reverse(piece[0].begin(), piece[0].end());
  return out;
}

Mesh stitch_pieces(std::vector<Mesh>&& pieces, int patch_tag, std::vector<int>* cut_nodes) {
  std::vector<NodeData> nodes;
  std::vector<std::array<int, 4>> faces;
  std::size_t n_nodes = 0, n_faces = 0;
  for (const Mesh& m : pieces)
    n_nodes += static_cast<std::size_t>(m.n_nodes()), n_faces += static_cast<std::size_t>(m.n_faces());
  nodes.reserve(n_nodes);
  faces.reserve(n_faces);
  std::map<std::tuple<Classification, double, double>, int> shared;  // boundary node → merged id
  std::vector<char> was_cut;
  for (Mesh& m : pieces) {
    std::vector<int> id(static_cast<std::size_t>(m.n_nodes_allocated()), -1);
    m.for_each_node([&](NodeH u) {
      NodeData d = m.node_data(u);
      int& slot = id[static_cast<std::size_t>(u.idx)];
      if (d.cls.kind != NodeKind::Surface) {
        const auto key = std::make_tuple(d.cls, d.uv.x(), d.uv.y());
        const auto [it, is_new] = shared.emplace(key, static_cast<int>(nodes.size()));
        slot = it->second;
        if (!is_new) return;
      } else {
        slot = static_cast<int>(nodes.size());
      }
      const bool cut = is_cut_node(d.cls);
      if (cut) d.cls = Classification{NodeKind::Surface, patch_tag, 0.0};
      nodes.push_back(d);
      was_cut.push_back(cut ? 1 : 0);
    });
    m.for_each_face([&](FaceH f) {
      std::array<int, 4> face{-1, -1, -1, -1};
      const auto fn = m.face_nodes(f);
      for (int i = 0; i < m.face_size(f); ++i)
        face[static_cast<std::size_t>(i)] = id[static_cast<std::size_t>(fn[i].idx)];
      faces.push_back(face);
    });
    m = Mesh{};  // released as it is taken (the stitching rank's peak memory)
  }
  pieces.clear();
  if (cut_nodes != nullptr) {
    cut_nodes->clear();
    for (std::size_t i = 0; i < was_cut.size(); ++i)
      if (was_cut[i] != 0) cut_nodes->push_back(static_cast<int>(i));
  }
  return Mesh::from_face_array(std::move(nodes), faces);
}

}  // namespace aniquad
