#include "fe_bridge/driver/mpi_pack.hpp"

#include "fe_bridge/api/errors.hpp"

namespace aniquad {

void Unpacker::need(std::size_t n) const {
  if (static_cast<std::size_t>(end_ - p_) < n) throw InternalError("MPI message shorter than its contents");
}

void pack_mesh(Packer& pk, const Mesh& m) {
  if (m.n_nodes() != m.n_nodes_allocated() || m.n_faces() != m.n_faces_allocated())
    throw InternalError("pack_mesh needs a compacted mesh");
  pk.put(static_cast<std::int32_t>(m.n_nodes()));
  m.for_each_node([&](NodeH n) {
    pk.put(m.uv(n));
    pk.put(m.xyz(n));
    pk.put(m.metric(n));
    pk.put(m.cls(n));
  });
  pk.put(static_cast<std::int32_t>(m.n_faces()));
  m.for_each_face([&](FaceH f) {
    const auto fn = m.face_nodes(f);
    pk.put(static_cast<std::uint8_t>(m.face_size(f)));
    for (int i = 0; i < m.face_size(f); ++i) pk.put(fn[i].idx);
  });
}

Mesh unpack_mesh(Unpacker& up) {
  const auto nn = up.get<std::int32_t>();
  std::vector<NodeData> nodes(static_cast<std::size_t>(nn));
  for (auto& d : nodes) {
    d.uv = up.get<Vec2>();
    d.xyz = up.get<Vec3>();
    d.M = up.get<Mat2>();
    d.cls = up.get<Classification>();
  }
  const auto nf = up.get<std::int32_t>();
  std::vector<std::vector<NodeH>> faces(static_cast<std::size_t>(nf));
  for (auto& f : faces) {
    const auto k = up.get<std::uint8_t>();
    for (int i = 0; i < k; ++i) f.emplace_back(up.get<std::int32_t>());
  }
  return Mesh::from_faces(std::move(nodes), faces);
}

namespace {

void put_hist(Packer& pk, const Histogram& h) {
  pk.put(h.lo);
  pk.put(h.hi);
  pk.put_vec(h.counts);
  pk.put(h.underflow);
  pk.put(h.overflow);
}

Histogram get_hist(Unpacker& up) {
  Histogram h;
  h.lo = up.get<double>();
  h.hi = up.get<double>();
  h.counts = up.get_vec<std::int64_t>();
  h.underflow = up.get<std::int64_t>();
  h.overflow = up.get<std::int64_t>();
  return h;
}

// The scalar part of a QualityReport, in declaration order (raw value vectors stay local).
template <class Q, class F, class H>
void visit_quality(Q& q, F&& field, H&& hist) {
  field(q.n_nodes), field(q.n_quads), field(q.n_triangles), field(q.n_inverted);
  field(q.n_interior_nodes), field(q.n_irregular_interior), field(q.n_edges), field(q.length);
  field(q.n_length_in_sqrt2), field(q.n_length_in_2), hist(q.length_hist), field(q.angle);
  field(q.quad_min_angle), field(q.quad_max_angle), field(q.n_quads_45_135), field(q.n_quads_60_120);
  hist(q.min_angle_hist), hist(q.max_angle_hist), field(q.sj_quads), field(q.sj_triangles);
  field(q.tri_aspect), field(q.tri_anisotropy), field(q.tri_aspect_over_anisotropy);
}

}  // namespace

void pack_report(Packer& pk, const PatchReport& r) {
  pk.put(r.patch);
  pk.put(r.rank);
  pk.put(r.expected_quads);
  pk.put(r.n_background_triangles);
  pk.put(r.n_surface_nodes);
  pk.put(r.n_order2_nodes);
  pk.put(r.smt.status);
  pk.put_str(r.smt.message);
  pk.put(r.smt.n_quads);
  pk.put(r.smt.n_triangles_left);
  pk.put(r.smt.counts);
  pk.put(r.smt.seconds_front);
  pk.put(r.smt.seconds_fallback);
  pk.put(r.smt.seconds_post);
  pk.put(r.seconds_background);
  pk.put(r.seconds_quads);
  visit_quality(
      r.quality, [&](const auto& v) { pk.put(v); }, [&](const Histogram& h) { put_hist(pk, h); });
  pk.put(static_cast<std::uint64_t>(r.surface.defects.size()));
  for (const FaceDefect& d : r.surface.defects) {
    pk.put(d.face);
    pk.put(d.what);
    pk.put(d.at);
    pk.put(d.value);
  }
  pk.put(r.surface.n_by_kind);
  pk.put(r.surface.n_faces);
  pk.put(r.surface.n_short_geometry_edges);
  pk.put(r.surface.n_flat_geometry_corners);
  pk.put(r.surface.min_sj);
  pk.put(r.surface.p5_sj);
  pk.put(r.surface.sj_hist);
  pk.put(r.repairs);
  pk.put(r.sub_patches);
  pk.put(r.seconds_seam);
  pk.put_vec(r.pieces);
  pk.put(r.seam);
  pk.put(r.off_seam);
}

PatchReport unpack_report(Unpacker& up) {
  PatchReport r;
  r.patch = up.get<int>();
  r.rank = up.get<int>();
  r.expected_quads = up.get<double>();
  r.n_background_triangles = up.get<long>();
  r.n_surface_nodes = up.get<long>();
  r.n_order2_nodes = up.get<long>();
  r.smt.status = up.get<SmtStatus>();
  r.smt.message = up.get_str();
  r.smt.n_quads = up.get<int>();
  r.smt.n_triangles_left = up.get<int>();
  r.smt.counts = up.get<SmtCounts>();
  r.smt.seconds_front = up.get<double>();
  r.smt.seconds_fallback = up.get<double>();
  r.smt.seconds_post = up.get<double>();
  r.seconds_background = up.get<double>();
  r.seconds_quads = up.get<double>();
  visit_quality(
      r.quality, [&](auto& v) { v = up.get<std::decay_t<decltype(v)>>(); },
      [&](Histogram& h) { h = get_hist(up); });
  r.surface.defects.resize(up.get<std::uint64_t>());
  for (FaceDefect& d : r.surface.defects) {
    d.face = up.get<int>();
    d.what = up.get<Defect>();
    d.at = up.get<Vec3>();
    d.value = up.get<double>();
  }
  r.surface.n_by_kind = up.get<decltype(r.surface.n_by_kind)>();
  r.surface.n_faces = up.get<int>();
  r.surface.n_short_geometry_edges = up.get<int>();
  r.surface.n_flat_geometry_corners = up.get<int>();
  r.surface.min_sj = up.get<double>();
  r.surface.p5_sj = up.get<double>();
  r.surface.sj_hist = up.get<decltype(r.surface.sj_hist)>();
  r.repairs = up.get<int>();
  r.sub_patches = up.get<int>();
  r.seconds_seam = up.get<double>();
  r.pieces = up.get_vec<PatchReport::Piece>();
  r.seam = up.get<PatchReport::Region>();
  r.off_seam = up.get<PatchReport::Region>();
  return r;
}

}  // namespace aniquad
