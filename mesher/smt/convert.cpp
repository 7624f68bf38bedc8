// convert_to_quads: the driver of the SMT (§2.1 (ii)–(vi)).
#include <algorithm>
#include <chrono>
#include <string>

#include "mesher/core/quality.hpp"
#include "mesher/core/stopwatch.hpp"
#include "mesher/smt/fallback.hpp"
#include "mesher/smt/former.hpp"
#include "mesher/smt/front.hpp"
#include "mesher/smt/pole_fan.hpp"
#include "mesher/smt/smoothing.hpp"
#include "mesher/smt/smt.hpp"

namespace aniquad {
namespace {

/// Lengths of the boundary loops (the patch's outer boundary and holes).
std::vector<int> boundary_loops(const Mesh& m, std::vector<NodeH>* first_nodes) {
  std::vector<int> lens;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(m.n_halfedges_allocated()), 0);
  for (int i = 0; i < m.n_halfedges_allocated(); ++i) {
    const HalfedgeH h(i);
    if (seen[i] || m.is_deleted(h) || !m.is_boundary(h)) continue;
    int n = 0;
    HalfedgeH g = h;
    do {
      seen[g.idx] = 1;
      ++n;
      g = m.next(g);
    } while (g != h && n <= m.n_halfedges_allocated());
    lens.push_back(n);
    if (first_nodes) first_nodes->push_back(m.from_node(h));
  }
  return lens;
}

// Re-queues the front segments at the nodes given (their keys changed); segments new there
// (made by a seam, a transition or a division) get level lv (Fig. 17's layers). A segment
// between two of the nodes is keyed once (buf: scratch).
void requeue_at(const Mesh& m, smt::FrontQueue& q, std::span<const NodeH> nodes, int lv,
                std::vector<HalfedgeH>& buf) {
  buf.clear();
  for (NodeH n : nodes) {
    if (m.is_deleted(n) || m.is_isolated(n)) continue;
    const HalfedgeH h0 = m.halfedge(n);
    HalfedgeH g = h0;
    do {
      for (const HalfedgeH s : {g, Mesh::opposite(g)})
        if (smt::is_segment(m, s)) buf.push_back(s);
      g = m.ccw_rotated(g);
    } while (g != h0);
  }
  std::sort(buf.begin(), buf.end(), [](HalfedgeH a, HalfedgeH b) { return a.idx < b.idx; });
  buf.erase(std::unique(buf.begin(), buf.end()), buf.end());
  for (const HalfedgeH s : buf) {
    if (q.level(s) < 0) q.set_level(s, lv);
    q.push(s);
  }
}

// One run of steps (ii)–(vi) with side-edge length weight slw (the boundary is even).
void convert_once(Mesh& mesh, const SmtOptions& opt, double slw, const PatchMetric* metric, SmtResult& res,
                  bool snapshots) {
  const auto t0 = Clock::now();
  smt::Ctx c{mesh, &opt, metric, res.counts, {}, {}, {}, slw, {}};
  res.counts.quads_pole += smt::form_pole_fans(c);
  smt::FrontQueue queue(mesh, opt);
  for (int i = 0; i < mesh.n_halfedges_allocated(); ++i) {
    const HalfedgeH h(i);
    if (!smt::is_segment(mesh, h)) continue;
    queue.set_level(h, 0);
    queue.push(h);
  }
  std::vector<std::uint8_t> attempts(static_cast<std::size_t>(mesh.n_halfedges_allocated()), 0);
  std::vector<NodeH> touched;
  std::vector<HalfedgeH> segs;
  int split_budget = mesh.n_triangles() + 16;
  std::size_t snap = 0;
  std::vector<int> snaps = opt.snapshot_at;
  std::sort(snaps.begin(), snaps.end());
  for (HalfedgeH h = queue.pop(); h.is_valid(); h = queue.pop()) {
    if (static_cast<std::size_t>(h.idx) >= attempts.size()) attempts.resize(2 * h.idx + 2, 0);
    if (attempts[h.idx] >= opt.max_attempts) continue;
    const int lv = std::max(queue.level(h), 0);
    if (opt.front_splitting) {
      // A base in a narrow region would make a slender quad: divide the front there first.
      const NodeH s = smt::split_front_at(c, mesh.from_node(h));
      const NodeH s2 = s.is_valid() ? s : smt::split_front_at(c, mesh.to_node(h));
      if (s2.is_valid()) {
        requeue_at(mesh, queue, std::span<const NodeH>(&s2, 1), lv, segs);
        if (smt::is_segment(mesh, h)) queue.push(h);
        continue;
      }
    }
    smt::FormKind kind;
    const FaceH q = smt::form_quad(c, h, &kind, &split_budget);
    if (!q.is_valid()) {
      ++attempts[h.idx];
      ++res.counts.failed_bases;
      continue;
    }
    if (kind == smt::FormKind::Closing)
      ++res.counts.quads_closing;
    else
      ++res.counts.quads_front;
    touched.clear();
    const auto qn = mesh.face_nodes(q);
    touched.assign(qn.begin(), qn.end());
    // New segments on the quad's sides belong to the next level (Fig. 17).
    for (HalfedgeH g : mesh.face_halfedges(q)) {
      const HalfedgeH o = Mesh::opposite(g);
      if (smt::is_segment(mesh, o) && queue.level(o) < 0) queue.set_level(o, lv + 1);
    }
    if (opt.structural_enhancement) smt::enhance_around(c, q);
    auto at_front_nodes = [&](auto&& op) {  // the quad's nodes still on the front
      for (const NodeH n : qn)
        if (!mesh.is_deleted(n) && smt::is_front_node(mesh, n)) op(n);
    };
    if (opt.seaming) at_front_nodes([&](NodeH n) { smt::seam_at(c, n, touched); });
    if (opt.front_splitting)
      at_front_nodes([&](NodeH n) {
        if (const NodeH s = smt::split_front_at(c, n); s.is_valid()) touched.push_back(s);
      });
    FaceH qs = q;  // a seam or a division re-creates the faces around it: find the quad again
    if (mesh.is_deleted(qs)) {
      const HalfedgeH e =
          mesh.is_deleted(qn[0]) || mesh.is_deleted(qn[1]) ? HalfedgeH() : mesh.find_halfedge(qn[0], qn[1]);
      qs = e.is_valid() && mesh.face(e).is_valid() && mesh.is_quad(mesh.face(e)) ? mesh.face(e) : FaceH();
    }
    if (opt.smoothing_passes > 0 && qs.is_valid()) smt::local_smoothing(c, qs, touched);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    requeue_at(mesh, queue, touched, lv + 1, segs);
    if (snapshots && opt.snapshot && snap < snaps.size() && mesh.n_quads() >= snaps[snap]) {
      opt.snapshot(mesh, mesh.n_quads());
      while (snap < snaps.size() && snaps[snap] <= mesh.n_quads()) ++snap;
    }
  }
  res.seconds_front = seconds_since(t0);
  const auto t1 = Clock::now();
  if (opt.fallback && mesh.n_triangles() > 0) smt::finish_leftovers(c);
  res.seconds_fallback = seconds_since(t1);
  res.n_quads = mesh.n_quads();
  res.n_triangles_left = mesh.n_triangles();
}

void post_once(Mesh& mesh, const SmtOptions& opt, const PatchMetric* metric, SmtResult& res) {
  if (!opt.post) return;
  const PostResult pr = post_process(mesh, opt.post_options, metric);
  res.seconds_post = pr.seconds;
  res.n_quads = mesh.n_quads();
  res.n_triangles_left = mesh.n_triangles();
}

// The quality score that picks among the runs (higher is better); a run leaving triangles
// always loses to an all-quad one.
double score(const Mesh& m) {
  QualityOptions qo;
  qo.keep_values = false;
  const QualityReport q = measure_quality(m, qo);
  const double f = q.n_quads > 0
                       ? q.fraction_length_in_sqrt2() + q.fraction_quads_45_135() + q.min_scaled_jacobian()
                       : 0.0;
  return f - 10.0 * static_cast<double>(m.n_triangles());
}

}  // namespace

SmtResult convert_to_quads(Mesh& mesh, const SmtOptions& opt, const PatchMetric* metric) {
  SmtResult res;
  {
    std::vector<NodeH> first;
    const std::vector<int> loops = boundary_loops(mesh, &first);
    for (std::size_t i = 0; i < loops.size(); ++i)
      if (loops[i] % 2 != 0) {
        res.status = SmtStatus::InvalidInput;
        res.message = "convert_to_quads: boundary loop " + std::to_string(i) + " (through node " +
                      std::to_string(first[i].idx) + ") has " + std::to_string(loops[i]) +
                      " segments; a full-quad conversion needs an even number";
        res.n_quads = mesh.n_quads();
        res.n_triangles_left = mesh.n_triangles();
        return res;
      }
  }
  std::vector<double> ws = opt.side_length_weights;
  if (ws.empty()) ws.push_back(0.5);
  if (opt.snapshot) ws.resize(1);  // the pictures follow one run
  if (ws.size() == 1) {
    convert_once(mesh, opt, ws[0], metric, res, true);
    post_once(mesh, opt, metric, res);
  } else {
    // Two meshes alive at a time, not three: the input moves out of `mesh` (the first run's
    // result always takes its place) and into the last run.
    Mesh input = std::move(mesh);
    double best = -1e300;
    double sf = 0.0, sb = 0.0, sp = 0.0;
    for (std::size_t k = 0; k < ws.size(); ++k) {
      Mesh m = k + 1 == ws.size() ? std::move(input) : Mesh(input);
      SmtResult r;
      convert_once(m, opt, ws[k], metric, r, false);
      if (!opt.pick_before_post) post_once(m, opt, metric, r);
      sf += r.seconds_front, sb += r.seconds_fallback, sp += r.seconds_post;
      const double sc = score(m);
      if (k == 0 || sc > best) best = sc, res = r, mesh = std::move(m);
    }
    if (opt.pick_before_post) {
      post_once(mesh, opt, metric, res);
      sp = res.seconds_post;
    }
    res.seconds_front = sf, res.seconds_fallback = sb, res.seconds_post = sp;
  }
  if (res.n_triangles_left > 0) {
    res.status = SmtStatus::Partial;
    res.message = "convert_to_quads: " + std::to_string(res.n_triangles_left) + " triangles left, " +
                  std::to_string(res.n_quads) + " quads formed";
  } else {
    res.message = "convert_to_quads: " + std::to_string(res.n_quads) + " quads";
  }
  return res;
}

}  // namespace aniquad
