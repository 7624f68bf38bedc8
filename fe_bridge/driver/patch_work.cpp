#include "fe_bridge/driver/patch_work.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/quality/output_quality.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/core/metric.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/stopwatch.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/smt/cavity.hpp"

namespace aniquad {
namespace {

const CurveDiscretisation& discretisation(const CurveSet& curves, int tag) {
  for (const auto& c : curves.curves)
    if (c.curve == tag) return c;
  throw std::logic_error("curve " + std::to_string(tag) + " has no discretisation");
}

/// The patch boundary loops as (u,v) polygons through the curve parameters params(tag).
template <class Params>
std::vector<std::vector<Vec2>> boundary_polygons(const CadModel& model, const PatchInfo& p, Params&& params) {
  std::vector<std::vector<Vec2>> loops;
  for (const auto& loop : p.loops) {
    std::vector<Vec2> poly;
    for (const CurveUse& use : loop) {
      const std::vector<double>& t = params(use.curve);
      const auto& geom = *model.curve(use.curve).geom;
      for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        const double tk = use.forward ? t[k] : t[t.size() - 1 - k];
        poly.push_back(geom.uv_on(p.tag, tk, use.which));
      }
    }
    loops.push_back(std::move(poly));
  }
  return loops;
}

/// ∫ √det M du dv over the patch's (u,v) domain bounded by `loops`, sampled on a 24 × 24 grid
/// (sample_complexity); at least 1.
double complexity(const PatchInfo& p, const std::vector<std::vector<Vec2>>& loops,
                  const MetricField& metric) {
  const SurfaceMetric sm(*p.surface, metric);
  // A unit quad has metric area 1: the complexity is the expected number of quads.
  return std::max(1.0, sample_complexity(loops, sm, 24).total);
}

}  // namespace

double expected_quads(const CadModel& model, int patch_tag, const CurveSet& curves,
                      const MetricField& metric) {
  const PatchInfo& p = model.patch(patch_tag);
  return complexity(
      p,
      boundary_polygons(model, p,
                        [&](int c) -> const std::vector<double>& { return discretisation(curves, c).t; }),
      metric);
}

JobSize estimate_job_size(const CadModel& model, const MetricField& metric) {
  JobSize js;
  std::map<int, std::vector<double>> params;
  for (const CurveInfo& c : model.curves) {
    constexpr int n = 32;
    const auto [t0, t1] = c.geom->range();
    std::vector<double> t(n + 1);
    for (int k = 0; k <= n; ++k) t[static_cast<std::size_t>(k)] = t0 + (t1 - t0) * k / n;
    std::vector<Vec3> x(t.size());
    c.geom->evaluate(t, x, {});
    double L = 0.0;
    if (!c.is_degenerate)
      for (std::size_t k = 0; k + 1 < x.size(); ++k) {
        const Vec3 d = x[k + 1] - x[k];
        const Vec3 mid = 0.5 * (x[k] + x[k + 1]);
        L += std::sqrt(std::max(0.0, d.dot(metric.at(mid) * d)));
      }
    js.curve_segments += std::ceil(L);
    params.emplace(c.tag, std::move(t));
  }
  for (const PatchInfo& p : model.patches)
    js.quads += complexity(
        p, boundary_polygons(model, p, [&](int c) -> const std::vector<double>& { return params.at(c); }),
        metric);
  return js;
}

PatchWork background_patch(const CadModel& model, int patch_tag, const CurveSet& curves,
                           const MetricField& metric, const BackgroundOptions& opt) {
  PatchWork w;
  w.patch = patch_tag;
  w.report.patch = patch_tag;
  const auto t0 = std::chrono::steady_clock::now();
  w.mesh = on_patch(patch_tag, [&] { return mesh_patch(model, patch_tag, curves, metric, opt); });
  w.report.n_background_triangles = w.mesh.n_triangles();
  w.report.seconds_background = seconds_since(t0);
  return w;
}

PatchWork background_piece(const CadModel& model, const SubPatches& sub, std::size_t k,
                           const MetricField& metric, const BackgroundOptions& opt) {
  PatchWork w;
  w.patch = sub.patch;
  w.report.patch = sub.patch;
  w.piece = static_cast<int>(k);
  w.report.sub_patches = static_cast<int>(sub.pieces.size());
  const auto t0 = std::chrono::steady_clock::now();
  w.mesh =
      on_patch(sub.patch, [&] { return mesh_patch_loops(model, sub.patch, sub.pieces[k], metric, opt); });
  w.report.n_background_triangles = w.mesh.n_triangles();
  w.report.seconds_background = seconds_since(t0);
  return w;
}

namespace {

/// Fixed nodes of a seam band while it is post-processed: {Curve, kBandTag, their index in
/// the patch}.
constexpr int kBandTag = kCutTagBase - 1000000;

/// The faces within `rings` rings of `seeds` (per face, 1: in), closed so that no node has
/// band faces in more than one run round it (the band is then a manifold mesh).
std::vector<char> band_faces(const Mesh& m, std::span<const int> seeds, int rings) {
  const auto nn = static_cast<std::size_t>(m.n_nodes_allocated());
  std::vector<char> near(nn, 0), in_band(static_cast<std::size_t>(m.n_faces_allocated()), 0);
  for (const int u : seeds) near[static_cast<std::size_t>(u)] = 1;
  for (int r = 0; r < rings; ++r) {
    std::vector<char> next = near;
    m.for_each_face([&](FaceH f) {
      const auto fn = m.face_nodes(f);
      bool touch = false;
      for (int i = 0; i < m.face_size(f); ++i)
        touch = touch || near[static_cast<std::size_t>(fn[i].idx)] != 0;
      if (!touch) return;
      in_band[static_cast<std::size_t>(f.idx)] = 1;
      for (int i = 0; i < m.face_size(f); ++i) next[static_cast<std::size_t>(fn[i].idx)] = 1;
    });
    near = std::move(next);
  }
  // A worklist: the band's nodes, then the nodes of every face a closure adds (their runs change).
  std::vector<int> work;
  m.for_each_node([&](NodeH u) {
    if (near[static_cast<std::size_t>(u.idx)] != 0) work.push_back(u.idx);
  });
  while (!work.empty()) {
    const NodeH u(work.back());
    work.pop_back();
    const std::vector<FaceH> round = m.faces_around(u);
    const bool closed = !m.is_boundary(u);
    int runs = 0;
    for (std::size_t k = 0; k < round.size(); ++k) {
      const bool here = in_band[static_cast<std::size_t>(round[k].idx)] != 0;
      const bool before = k > 0 ? in_band[static_cast<std::size_t>(round[k - 1].idx)] != 0
                                : (closed && in_band[static_cast<std::size_t>(round.back().idx)] != 0);
      if (here && !before) ++runs;
    }
    if (runs <= 1) continue;
    for (const FaceH f : round) {
      if (in_band[static_cast<std::size_t>(f.idx)] != 0) continue;
      in_band[static_cast<std::size_t>(f.idx)] = 1;
      for (const NodeH v : m.face_nodes(f))
        if (v.is_valid()) work.push_back(v.idx);
    }
  }
  return in_band;
}

/// What post_band leaves to put the band back as it was when its result fails the check: the
/// band before its post-processing (its fixed nodes {Curve, kBandTag, their index in the
/// result}), and the result's faces outside the band and nodes outside the band's interior
/// (its first faces and nodes).
struct BandUndo {
  Mesh band;
  std::size_t n_outside_faces = 0;
  std::size_t n_outside_nodes = 0;
};

/// Appends a band's faces to a patch being rebuilt (`all`, `faces`): a fixed node of the band
/// ({Curve, kBandTag, t}) is the patch's node fixed(t), every other node is appended to `all`;
/// `band_flags` gets 0 for the faces already there, 1 for the band's.
template <class Fixed>
void append_band(const Mesh& band, const Fixed& fixed, std::vector<NodeData>& all,
                 std::vector<std::array<int, 4>>& faces, std::vector<char>& band_flags) {
  const std::size_t n_before = faces.size();
  std::vector<int> from_band(static_cast<std::size_t>(band.n_nodes_allocated()), -1);
  band.for_each_node([&](NodeH u) {
    const Classification& c = band.cls(u);
    if (c.kind == NodeKind::Curve && c.tag == kBandTag) {
      from_band[static_cast<std::size_t>(u.idx)] = fixed(c.t);
    } else {
      from_band[static_cast<std::size_t>(u.idx)] = static_cast<int>(all.size());
      all.push_back(band.node_data(u));
    }
  });
  band.for_each_face([&](FaceH f) {
    const auto fn = band.face_nodes(f);
    std::array<int, 4> face{-1, -1, -1, -1};
    for (int i = 0; i < band.face_size(f); ++i)
      face[static_cast<std::size_t>(i)] = from_band[static_cast<std::size_t>(fn[i].idx)];
    faces.push_back(face);
  });
  band_flags.assign(faces.size(), 1);
  std::fill(band_flags.begin(), band_flags.begin() + static_cast<std::ptrdiff_t>(n_before), 0);
}

/// The band (band_faces) post-processed as its own mesh, its outer nodes (and the patch's
/// boundary nodes) fixed; the patch rebuilt from the faces outside and the band's new faces
/// (those last: `band_flags` gets the result's per-face flags). Takes the patch's mesh and
/// releases it before the result is built (one whole mesh alive at a time: the stitching
/// rank's peak memory); `undo` gets what undo_band needs.
Mesh post_band(Mesh&& patch, const std::vector<char>& in_band, const PostOptions& post, const PatchMetric* pm,
               std::vector<char>& band_flags, BandUndo& undo) {
  Mesh m = std::move(patch);
  const auto nn = static_cast<std::size_t>(m.n_nodes_allocated());
  // A node of a band face is fixed when a face outside uses it or it is on the patch boundary.
  std::vector<char> used(nn, 0), outside(nn, 0);
  m.for_each_face([&](FaceH f) {
    const auto fn = m.face_nodes(f);
    for (int i = 0; i < m.face_size(f); ++i)
      (in_band[static_cast<std::size_t>(f.idx)] != 0 ? used : outside)[static_cast<std::size_t>(fn[i].idx)] =
          1;
  });
  std::vector<NodeData> nodes;
  std::vector<int> band_id(nn, -1);
  m.for_each_node([&](NodeH u) {
    const auto i = static_cast<std::size_t>(u.idx);
    if (used[i] == 0) return;
    NodeData d = m.node_data(u);
    if (outside[i] != 0 || d.cls.kind != NodeKind::Surface || m.is_boundary(u))
      d.cls = Classification{NodeKind::Curve, kBandTag, static_cast<double>(u.idx)};
    band_id[i] = static_cast<int>(nodes.size());
    nodes.push_back(d);
  });
  std::vector<std::array<int, 4>> faces, kept;
  kept.reserve(static_cast<std::size_t>(m.n_faces()));
  m.for_each_face([&](FaceH f) {
    const auto fn = m.face_nodes(f);
    std::array<int, 4> face{-1, -1, -1, -1};
    const bool band = in_band[static_cast<std::size_t>(f.idx)] != 0;
    for (int i = 0; i < m.face_size(f); ++i)
      face[static_cast<std::size_t>(i)] = band ? band_id[static_cast<std::size_t>(fn[i].idx)] : fn[i].idx;
    (band ? faces : kept).push_back(face);
  });
  band_id = {};
  Mesh band = Mesh::from_face_array(std::move(nodes), faces);
  undo.band = band;
  (void)post_process(band, post, pm);
  // The patch again: its nodes outside the band's interior, then the band's own.
  std::vector<NodeData> all;
  std::vector<int> id(nn, -1);
  m.for_each_node([&](NodeH u) {
    const auto i = static_cast<std::size_t>(u.idx);
    if (used[i] != 0 && m.cls(u).kind == NodeKind::Surface && outside[i] == 0 && !m.is_boundary(u)) return;
    id[i] = static_cast<int>(all.size());
    all.push_back(m.node_data(u));
  });
  m = Mesh{};  // everything needed of it is in `all` and `kept`
  used = {};
  outside = {};
  for (std::array<int, 4>& f : kept)
    for (int& v : f)
      if (v >= 0) v = id[static_cast<std::size_t>(v)];
  undo.n_outside_faces = kept.size();
  undo.n_outside_nodes = all.size();
  undo.band.for_each_node([&](NodeH u) {
    const Classification& c = undo.band.cls(u);
    if (c.kind == NodeKind::Curve && c.tag == kBandTag)
      undo.band.set_cls(u, Classification{NodeKind::Curve, kBandTag,
                                          static_cast<double>(id[static_cast<std::size_t>(c.t)])});
  });
  append_band(
      band, [&](double t) { return id[static_cast<std::size_t>(t)]; }, all, kept, band_flags);
  id = {};
  band = Mesh{};
  return Mesh::from_face_array(std::move(all), kept);
}

/// post_band's result with the band put back as it was before its post-processing: the
/// result's faces outside the band, then the band's former faces (`band_flags` gets the
/// per-face flags). The same patch as before post_band, numbered as its result is.
Mesh undo_band(const Mesh& result, const BandUndo& undo, std::vector<char>& band_flags) {
  std::vector<NodeData> all;
  all.reserve(undo.n_outside_nodes + static_cast<std::size_t>(undo.band.n_nodes()));
  for (std::size_t i = 0; i < undo.n_outside_nodes; ++i)
    all.push_back(result.node_data(NodeH(static_cast<int>(i))));
  std::vector<std::array<int, 4>> faces;
  faces.reserve(undo.n_outside_faces + static_cast<std::size_t>(undo.band.n_faces()));
  result.for_each_face([&](FaceH f) {
    if (faces.size() >= undo.n_outside_faces) return;
    const auto fn = result.face_nodes(f);
    std::array<int, 4> face{-1, -1, -1, -1};
    for (int i = 0; i < result.face_size(f); ++i) face[static_cast<std::size_t>(i)] = fn[i].idx;
    faces.push_back(face);
  });
  append_band(
      undo.band, [](double t) { return static_cast<int>(t); }, all, faces, band_flags);
  return Mesh::from_face_array(std::move(all), faces);
}

/// PatchReport::Region of the quads flagged 0 and of those flagged 1 (one pass; an edge or a
/// node between the two counts in both).
std::array<PatchReport::Region, 2> region_figures(const Mesh& m, const std::vector<char>& flags) {
  std::array<PatchReport::Region, 2> g;
  std::array<long, 2> edges{}, unit{}, a45{}, nodes{}, irregular{};
  std::array<double, 2> sj_sum{};
  g[0].min_sj = g[1].min_sj = 1.0;
  const auto flag = [&](FaceH f) { return flags[static_cast<std::size_t>(f.idx)] != 0 ? 1 : 0; };
  std::vector<std::uint8_t> touch(static_cast<std::size_t>(m.n_nodes_allocated()),
                                  0);  // bit k: a face flagged k
  m.for_each_face([&](FaceH f) {
    const int k = flag(f);
    for (const NodeH u : m.face_nodes(f))
      if (u.is_valid()) touch[static_cast<std::size_t>(u.idx)] |= static_cast<std::uint8_t>(1 << k);
    if (!m.is_quad(f)) return;
    ++g[k].quads;
    const FaceAngles a = metric_angles(m, f);
    if (a.min >= 45.0 && a.max <= 135.0) ++a45[k];
    const double sj = scaled_jacobian(m, f);
    sj_sum[k] += sj;
    g[k].min_sj = std::min(g[k].min_sj, sj);
  });
  m.for_each_edge([&](EdgeH e) {
    int in = 0;  // bit k: a face flagged k
    for (int i = 0; i < 2; ++i) {
      const FaceH f = m.face(Mesh::halfedge(e, i));
      if (f.is_valid()) in |= 1 << flag(f);
    }
    if (in == 0) return;
    const double l = metric_edge_length(m, e);
    const bool is_unit = l >= std::sqrt(0.5) && l <= std::sqrt(2.0);
    for (int k = 0; k < 2; ++k)
      if ((in & (1 << k)) != 0) ++edges[k], unit[k] += is_unit;
  });
  m.for_each_node([&](NodeH u) {
    if (m.is_boundary(u)) return;
    const std::uint8_t in = touch[static_cast<std::size_t>(u.idx)];
    if (in == 0) return;
    const bool odd = m.valence(u) != 4;  // inside: its faces are its edges
    for (int k = 0; k < 2; ++k)
      if ((in & (1 << k)) != 0) ++nodes[k], irregular[k] += odd;
  });
  const auto frac = [](long a, long b) {
    return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  for (std::size_t k = 0; k < 2; ++k) {
    g[k].unit_edges = frac(unit[k], edges[k]);
    g[k].a45 = frac(a45[k], g[k].quads);
    g[k].mean_sj = g[k].quads > 0 ? sj_sum[k] / static_cast<double>(g[k].quads) : 0.0;
    g[k].irregular = frac(irregular[k], nodes[k]);
  }
  return g;
}

void add_counts(SmtCounts& a, const SmtCounts& b) {
  a.quads_front += b.quads_front;
  a.quads_closing += b.quads_closing;
  a.quads_pole += b.quads_pole;
  a.quads_pairing += b.quads_pairing;
  a.fallback_rings += b.fallback_rings;
  a.fallback_moves += b.fallback_moves;
  a.fallback_paths += b.fallback_paths;
  a.swaps += b.swaps;
  a.splits += b.splits;
  a.recoveries += b.recoveries;
  a.seams += b.seams;
  a.transition_seams += b.transition_seams;
  a.front_splits += b.front_splits;
  a.node_deletions += b.node_deletions;
  a.enhancement_swaps += b.enhancement_swaps;
  a.failed_bases += b.failed_bases;
  a.smooth_floating += b.smooth_floating;
  a.smooth_row += b.smooth_row;
  a.smooth_area += b.smooth_area;
  a.smooth_rejected += b.smooth_rejected;
}

/// Per node of m, whether a face flagged in `band` uses it.
std::vector<char> band_nodes(const Mesh& m, const std::vector<char>& band) {
  std::vector<char> near(static_cast<std::size_t>(m.n_nodes_allocated()), 0);
  m.for_each_face([&](FaceH f) {
    if (band[static_cast<std::size_t>(f.idx)] == 0) return;
    for (const NodeH u : m.face_nodes(f))
      if (u.is_valid()) near[static_cast<std::size_t>(u.idx)] = 1;
  });
  return near;
}

/// The stitched patch's quality from its pieces' far sides (in piece order) and its own near
/// side round the band w.seam (patch_quality_side); w.face_sj merged in face order. Leaves the
/// report's quality unset (and w.face_sj empty) when the far faces do not add up to the patch's
/// (then finish_patch_report measures the whole patch).
void join_far_sides(PatchWork& w, const MetricField& metric, std::vector<QualityReport>& far,
                    const std::vector<double>& far_sj) {
  const Mesh& m = w.mesh;
  // A planar patch is measured in its best-fit plane, as a whole (patch_quality_on_surface):
  // its pieces, smaller, may read as curved against their own extent.
  if (measured_in_a_plane(m)) return;
  const std::vector<char> near = band_nodes(m, w.seam);
  const std::optional<QualityReport> side = patch_quality_side(m, metric, near, true, true);
  if (!side) return;
  std::vector<double> sj;
  sj.reserve(static_cast<std::size_t>(m.n_faces()));
  std::size_t k_far = 0, k_near = 0;
  bool fits = true;
  const std::vector<char> near_faces = near_side_faces(m, near);
  m.for_each_face([&](FaceH f) {
    const bool close = near_faces[static_cast<std::size_t>(f.idx)] != 0;
    const std::vector<double>& from = close ? side->face_scaled_jacobian : far_sj;
    std::size_t& k = close ? k_near : k_far;
    if (k < from.size())
      sj.push_back(from[k++]);
    else
      fits = false;
  });
  if (!fits || k_far != far_sj.size() || k_near != side->face_scaled_jacobian.size()) return;
  QualityReport q = std::move(far.front());
  for (std::size_t i = 1; i < far.size(); ++i) combine(q, far[i]);
  combine(q, *side);
  (void)take_face_values(q);
  w.report.quality = std::move(q);
  w.face_sj = std::move(sj);
  w.quality_from_sides = true;
}

}  // namespace

void measure_piece_far_side(PatchWork& w, const MetricField& metric, int seam_rings) {
  w.far_side_measured = false;
  std::vector<int> cut;
  w.mesh.for_each_node([&](NodeH u) {
    if (is_cut_node(w.mesh.cls(u))) cut.push_back(u.idx);
  });
  w.seam = band_faces(w.mesh, cut, seam_rings);
  std::optional<QualityReport> far = on_patch(
      w.patch, [&] { return patch_quality_side(w.mesh, metric, band_nodes(w.mesh, w.seam), false, true); });
  if (!far) return;
  w.face_sj = take_face_values(*far);
  w.report.quality = std::move(*far);
  w.far_side_measured = true;
}

PatchWork stitch_patch(std::vector<PatchWork>& pieces, const CadModel& model, const MetricField& metric,
                       const PipelineOptions& opt, int seam_rings) {
  const auto t0 = std::chrono::steady_clock::now();
  PatchWork w;
  w.patch = pieces.front().patch;
  PatchReport& r = w.report;
  r.patch = w.patch;
  r.rank = pieces.front().report.rank;
  r.sub_patches = static_cast<int>(pieces.size());
  std::vector<Mesh> meshes;
  bool all_quads = true;
  // The pieces' far sides (measure_piece_far_side), when every piece has one.
  bool far_sides = true;
  std::vector<char> piece_bands;
  std::vector<double> far_sj;
  std::vector<QualityReport> far_quality;
  for (PatchWork& p : pieces) {
    far_sides = far_sides && p.far_side_measured;
    if (far_sides) {
      piece_bands.insert(piece_bands.end(), p.seam.begin(), p.seam.end());
      far_sj.insert(far_sj.end(), p.face_sj.begin(), p.face_sj.end());
      far_quality.push_back(std::move(p.report.quality));
    }
    const PatchReport& q = p.report;
    r.pieces.push_back(
        {q.rank, q.expected_quads, q.seconds_background, q.seconds_quads, p.mesh.n_quads(), q.repairs});
    r.expected_quads += q.expected_quads;
    r.n_background_triangles += q.n_background_triangles;
    r.seconds_background += q.seconds_background;
    r.seconds_quads += q.seconds_quads;
    r.repairs += q.repairs;
    r.smt.n_quads += q.smt.n_quads;
    r.smt.n_triangles_left += q.smt.n_triangles_left;
    add_counts(r.smt.counts, q.smt.counts);
    r.smt.seconds_front += q.smt.seconds_front;
    r.smt.seconds_fallback += q.smt.seconds_fallback;
    r.smt.seconds_post += q.smt.seconds_post;
    if (q.smt.status != SmtStatus::Done && r.smt.status == SmtStatus::Done) {
      r.smt.status = q.smt.status;
      r.smt.message = q.smt.message;
    }
    all_quads = all_quads && p.mesh.n_triangles() == 0;
    meshes.push_back(std::move(p.mesh));
  }
  std::vector<int> cut;
  w.mesh = on_patch(w.patch, [&] { return stitch_pieces(std::move(meshes), w.patch, &cut); });
  const PatchInfo& info = model.patch(w.patch);
  const Surface* surface = info.surface.get();
  bool checked = false;
  std::vector<char> band;  // round the cuts, in the stitched patch
  if (seam_rings > 0) {
    band = band_faces(w.mesh, cut, seam_rings);
    far_sides = far_sides && band == piece_bands;  // the pieces saw the band the patch has
  }
  if (opt.stage == Stage::Quads && all_quads && seam_rings > 0 && !cut.empty() && opt.smt.post) {
    SurfaceMetric sm(*surface, metric);
    std::vector<char> flags;
    BandUndo undo;
    w.mesh = on_patch(
        w.patch, [&] { return post_band(std::move(w.mesh), band, opt.smt.post_options, &sm, flags, undo); });
    SurfaceCheck check = check_on_surface(w.mesh, surface, {}, {});
    // Test hook: ANIQUAD_TEST_REJECT_BAND=1 takes the band's result as failing the check (the
    // tests show the patch then comes back as it was stitched, valid and measured).
    const char* reject = std::getenv("ANIQUAD_TEST_REJECT_BAND");
    if (check.ok() && (reject == nullptr || std::string_view(reject) != "1")) {
      r.surface = std::move(check);
      checked = true;
    } else {  // the band as it was (the patch numbered as post_band's result)
      w.mesh = undo_band(w.mesh, undo, flags);
    }
    w.seam = std::move(flags);
  } else {
    w.seam = std::move(band);
  }
  if (far_sides && !w.seam.empty())
    on_patch(w.patch, [&] { join_far_sides(w, metric, far_quality, far_sj); });
  if (!w.seam.empty()) {
    const auto regions = region_figures(w.mesh, w.seam);
    r.seam = regions[1];
    r.off_seam = regions[0];
  }
  if (!checked) r.surface = check_on_surface(w.mesh, surface, {}, {});
  r.smt.n_quads = w.mesh.n_quads();
  r.smt.n_triangles_left = w.mesh.n_triangles();
  r.seconds_seam = seconds_since(t0);
  r.seconds_quads += r.seconds_seam;
  return w;
}

namespace {

/// The conversions tried on a patch, in order, until one is valid on the surface: the options
/// asked for, then variants whose front takes other paths (one side-edge weight or the other,
/// no transition seams, the level criterion). Each starts from the same background.
std::vector<SmtOptions> repair_ladder(const SmtOptions& asked) {
  std::vector<SmtOptions> v{asked};
  for (const double w : {0.5, 1.5}) {
    SmtOptions o = asked;
    o.side_length_weights = {w};
    v.push_back(o);
  }
  SmtOptions no_transition = asked;
  no_transition.transition_seams = false;
  v.push_back(no_transition);
  SmtOptions level = asked;
  level.selection = asked.selection == BaseSelection::Level ? BaseSelection::HValue : BaseSelection::Level;
  v.push_back(level);
  return v;
}

/// `edit` (re-fills, cavity.hpp; returns how many) on a copy of t's mesh; the copy is
/// compacted, checked on the surface (unless `check` is false: then t.surface is left for the
/// caller to renew) and handed to `keep` (the copy, its check); when kept, it replaces t's
/// mesh and the compaction maps and node ids follow. Returns whether it was kept.
template <class Edit, class Keep>
bool refill_if(CheckedConversion& t, const Surface& surface, std::vector<std::int64_t>& ids, Edit&& edit,
               Keep&& keep, bool check_surface = true) {
  Mesh copy = t.mesh;
  if (edit(copy) == 0) return false;
  const CompactionMaps maps = copy.compact();
  std::vector<std::int64_t> ids_after;
  if (!ids.empty()) {
    ids_after.assign(static_cast<std::size_t>(copy.n_nodes()), -1);
    for (std::size_t i = 0; i < maps.node_old2new.size() && i < ids.size(); ++i)
      if (maps.node_old2new[i] >= 0) ids_after[static_cast<std::size_t>(maps.node_old2new[i])] = ids[i];
  }
  SurfaceCheck check = check_surface ? check_on_surface(copy, &surface, {}, ids_after) : t.surface;
  if (!keep(copy, check)) return false;
  for (std::vector<std::int32_t>* v : {&t.maps.node_old2new, &t.maps.face_old2new}) {
    const std::vector<std::int32_t>& second =
        v == &t.maps.node_old2new ? maps.node_old2new : maps.face_old2new;
    for (std::int32_t& k : *v)
      if (k >= 0) k = second[static_cast<std::size_t>(k)];
  }
  t.mesh = std::move(copy);
  t.surface = std::move(check);
  t.smt.n_quads = t.mesh.n_quads();
  ids = std::move(ids_after);
  return true;
}

/// The faces still bad on the surface re-filled, kept when the whole patch then has fewer bad
/// faces.
void refill_cavities(CheckedConversion& t, const Surface& surface, const PatchMetric* pm,
                     std::vector<std::int64_t>& ids) {
  std::vector<int> bad;
  for (const FaceDefect& d : t.surface.defects)
    if (d.what != Defect::NonFinite && (bad.empty() || bad.back() != d.face)) bad.push_back(d.face);
  const std::size_t before = t.surface.n_bad_faces();
  (void)refill_if(
      t, surface, ids, [&](Mesh& m) { return requad_cavities(m, surface, pm, bad, true); },
      [&](const Mesh&, const SurfaceCheck& check) {
        return static_cast<std::size_t>(check.n_bad_faces()) < before;
      });
}

/// The smallest scaled Jacobians of a mesh, ascending (at most k): compared lexicographically,
/// a larger one is a better worst end.
std::vector<double> worst_scaled_jacobians(const Mesh& m, std::size_t k) {
  std::vector<double> v;
  for (const double x : face_scaled_jacobians(m))
    if (!std::isnan(x)) v.push_back(x);
  const std::size_t n = std::min(k, v.size());
  std::partial_sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), v.end());
  v.resize(n);
  return v;
}

/// The worst-quality repair of a valid patch (SmtOptions::refill_below): for the quads whose
/// metric scaled Jacobian is below `below`, worst first, the star of each irregular interior
/// node of theirs (most irregular first), then each quad's own cavity, re-filled one at a time
/// (cavity.hpp: with no node inside or round one new node, when that raises the region's
/// smallest score, each new quad valid on the surface by the re-fill's own test); each re-fill
/// is kept when the patch stays all quads and its 16 smallest scaled Jacobians get better
/// (lexicographically), and each round is kept when the whole patch is then valid on the
/// surface (check_on_surface; else the patch goes back to the round's start and the repair
/// ends). Up to `rounds` rounds over the faces still below, each of at most 48 tries (a try
/// copies the patch: O(faces)); not done on patches of more than 250,000 faces.
void refill_worst(CheckedConversion& t, const Surface& surface, const PatchMetric* pm,
                  std::vector<std::int64_t>& ids, double below, int rounds) {
  constexpr std::size_t kWorst = 16;
  constexpr int kTries = 48;
  if (t.mesh.n_faces() > 250000) return;
  for (int r = 0; r < rounds; ++r) {
    const std::vector<double> sj = face_scaled_jacobians(t.mesh);
    std::vector<int> bad;
    for (std::size_t f = 0; f < sj.size(); ++f)
      if (sj[f] < below) bad.push_back(static_cast<int>(f));
    if (bad.empty()) return;
    std::stable_sort(bad.begin(), bad.end(), [&](int a, int b) {
      return sj[static_cast<std::size_t>(a)] < sj[static_cast<std::size_t>(b)];
    });
    // Candidates by their mesh position (xyz), which survives the compaction after a re-fill.
    std::vector<Vec3> stars, cavities;
    for (const int f : bad) {
      std::vector<std::pair<int, NodeH>> corners;  // (−|valence − 4|, node)
      for (const NodeH u : t.mesh.face_nodes(FaceH(f)))
        if (!t.mesh.is_boundary(u)) {
          const int dev = std::abs(static_cast<int>(t.mesh.faces_around(u).size()) - 4);
          if (dev > 0) corners.emplace_back(-dev, u);
        }
      std::stable_sort(corners.begin(), corners.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& c : corners) stars.push_back(t.mesh.xyz(c.second));
      cavities.push_back(t.mesh.xyz(t.mesh.face_nodes(FaceH(f))[0]));
    }
    bool any = false;
    auto node_at = [](const Mesh& m, const Vec3& x) {
      int found = -1;
      m.for_each_node([&](NodeH u) {
        if (found < 0 && m.xyz(u) == x) found = u.idx;
      });
      return found;
    };
    int tries = 0;
    const CheckedConversion start = t;
    const std::vector<std::int64_t> start_ids = ids;
    auto try_one = [&](auto&& edit) {
      ++tries;
      const std::vector<double> before = worst_scaled_jacobians(t.mesh, kWorst);
      const bool kept = refill_if(
          t, surface, ids, edit,
          [&](const Mesh& m, const SurfaceCheck&) {
            return m.n_triangles() == 0 && worst_scaled_jacobians(m, kWorst) > before;
          },
          false);
      any = any || kept;
    };
    std::vector<Vec3> done;
    for (const Vec3& x : stars) {
      if (tries >= kTries) break;
      if (std::find(done.begin(), done.end(), x) != done.end()) continue;
      done.push_back(x);
      const int u = node_at(t.mesh, x);
      if (u < 0) continue;
      const std::array<int, 1> one{u};
      try_one([&](Mesh& m) { return requad_node_stars(m, surface, pm, one); });
    }
    for (const Vec3& x : cavities) {
      if (tries >= kTries) break;
      const int u = node_at(t.mesh, x);
      if (u < 0) continue;
      const std::vector<FaceH> around = t.mesh.faces_around(NodeH(u));
      std::vector<int> faces;
      for (const FaceH f : around)
        if (scaled_jacobian(t.mesh, f) < below) faces.push_back(f.idx);
      if (faces.empty()) continue;
      try_one([&](Mesh& m) { return requad_cavities(m, surface, pm, faces); });
    }
    if (!any) return;
    SurfaceCheck check = check_on_surface(t.mesh, &surface, {}, ids);
    if (!check.ok()) {
      t = start;
      ids = start_ids;
      return;
    }
    t.surface = std::move(check);
  }
}

}  // namespace

CheckedConversion convert_checked(const Mesh& background, const SmtOptions& opt, const PatchMetric* pm,
                                  const Surface* surface, std::span<const std::int64_t> ids) {
  const std::vector<SmtOptions> ladder = repair_ladder(opt);
  CheckedConversion best;
  std::vector<std::int64_t> ids_after;
  for (std::size_t k = 0; k < ladder.size(); ++k) {
    CheckedConversion t;
    t.mesh = background;
    t.smt = convert_to_quads(t.mesh, ladder[k], pm);
    t.maps = t.mesh.compact();
    if (!ids.empty()) {
      ids_after.assign(static_cast<std::size_t>(t.mesh.n_nodes()), -1);
      for (std::size_t i = 0; i < t.maps.node_old2new.size() && i < ids.size(); ++i)
        if (t.maps.node_old2new[i] >= 0) ids_after[static_cast<std::size_t>(t.maps.node_old2new[i])] = ids[i];
    }
    t.surface = check_on_surface(t.mesh, surface, {}, ids_after);
    if (surface != nullptr && t.surface.count(Defect::Folded) + t.surface.count(Defect::CollapsedEdge) > 0) {
      std::vector<int> bad;  // unfold and open them on the surface, then look again
      for (const FaceDefect& d : t.surface.defects)
        if (d.what == Defect::Folded || d.what == Defect::CollapsedEdge) bad.push_back(d.face);
      if (repair_folds_on_surface(t.mesh, *surface, pm, bad) > 0)
        t.surface = check_on_surface(t.mesh, surface, {}, ids_after);
    }
    if (surface != nullptr && !t.surface.ok()) refill_cavities(t, *surface, pm, ids_after);
    if (surface != nullptr && t.surface.ok() && t.smt.n_triangles_left == 0 && opt.refill_below > 0.0)
      refill_worst(t, *surface, pm, ids_after, opt.refill_below, opt.refill_rounds);
    t.repairs = static_cast<int>(k);
    const bool better = k == 0 || (t.smt.n_triangles_left <= best.smt.n_triangles_left &&
                                   t.surface.n_bad_faces() < best.surface.n_bad_faces());
    if (better) best = std::move(t);
    best.repairs = static_cast<int>(k);
    if (best.surface.ok() || best.smt.status == SmtStatus::InvalidInput) break;
  }
  return best;
}

void quads_patch(PatchWork& w, const CadModel& model, const MetricField& metric, const PipelineOptions& opt) {
  // Test hook: ANIQUAD_TEST_FAIL_PATCH=TAG fails that patch's conversion, on the one rank
  // that owns it (the MPI tests show every rank then stops with the same error, none hangs).
  if (const char* fail = std::getenv("ANIQUAD_TEST_FAIL_PATCH");
      fail != nullptr && std::atoi(fail) == w.patch) {
    const char* piece = std::getenv("ANIQUAD_TEST_FAIL_PIECE");
    if (piece == nullptr)
      throw std::runtime_error("patch " + std::to_string(w.patch) +
                               ": failed on purpose (ANIQUAD_TEST_FAIL_PATCH)");
    std::vector<int> listed;
    std::stringstream in(piece);
    for (std::string k; std::getline(in, k, ',');) listed.push_back(std::atoi(k.c_str()));
    if (std::find(listed.begin(), listed.end(), w.piece) != listed.end())
      throw std::runtime_error("patch " + std::to_string(w.patch) + " piece " + std::to_string(w.piece) +
                               ": failed on purpose (ANIQUAD_TEST_FAIL_PIECE)");
  }
  if (opt.stage != Stage::Quads) {
    w.mesh.compact();
    return;
  }
  const PatchInfo& p = model.patch(w.patch);
  SurfaceMetric sm(*p.surface, metric);
  static_cast<void>(quads_on_background(w, opt.smt, &sm, p.surface.get(), {}));
}

CompactionMaps quads_on_background(PatchWork& w, const SmtOptions& opt, const PatchMetric* pm,
                                   const Surface* surface, std::span<const std::int64_t> ids) {
  const auto t0 = Clock::now();
  CheckedConversion c = on_patch(w.patch, [&] { return convert_checked(w.mesh, opt, pm, surface, ids); });
  w.mesh = std::move(c.mesh);
  w.report.smt = std::move(c.smt);
  w.report.surface = std::move(c.surface);
  w.report.repairs = c.repairs;
  w.report.seconds_quads = seconds_since(t0);
  return std::move(c.maps);
}

}  // namespace aniquad
