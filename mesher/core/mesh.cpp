#include "mesher/core/mesh.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <stdexcept>
#include <string>

namespace aniquad {
namespace {

std::uint64_t key(NodeH a, NodeH b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a.idx)) << 32) |
         static_cast<std::uint32_t>(b.idx);
}

}  // namespace

NodeH Mesh::add_node(const NodeData& d) {
  uv_.push_back(d.uv);
  xyz_.push_back(d.xyz);
  M_.push_back(d.M);
  cls_.push_back(d.cls);
  pole_.push_back(d.pole);
  node_he_.emplace_back();
  node_deleted_.push_back(0);
  ++n_live_nodes_;
  return NodeH(n_nodes_allocated() - 1);
}

HalfedgeH Mesh::new_edge(NodeH a, NodeH b) {
  const int h = n_halfedges_allocated();
  he_to_.push_back(b);
  he_to_.push_back(a);
  he_next_.resize(he_next_.size() + 2);
  he_prev_.resize(he_prev_.size() + 2);
  he_face_.resize(he_face_.size() + 2);
  edge_deleted_.push_back(0);
  ++n_live_edges_;
  return HalfedgeH(h);
}

void Mesh::link_face(FaceH f, std::span<const HalfedgeH> hs) {
  const auto n = hs.size();
  for (std::size_t i = 0; i < n; ++i) {
    const HalfedgeH h = hs[i];
    const HalfedgeH hn = hs[(i + 1) % n];
    he_next_[h.idx] = hn;
    he_prev_[hn.idx] = h;
    he_face_[h.idx] = f;
  }
  face_he_[f.idx] = hs[0];
}

// Half-edges are paired without a hash map: the face corners (directed edges a→b) are
// bucketed by their origin node (a counting sort), and the opposite of a→b is looked up among
// the few corners leaving b. Edges are created in the order their first corner appears in the
// face list, so the edge numbering is that of an incremental construction.
template <class Size, class Node>
Mesh Mesh::build(std::vector<NodeData> nodes, std::size_t nf, Size size, Node node, bool exact_edges) {
  Mesh m;
  const int nn = static_cast<int>(nodes.size());
  m.uv_.reserve(nodes.size()), m.xyz_.reserve(nodes.size()), m.M_.reserve(nodes.size());
  m.cls_.reserve(nodes.size()), m.node_he_.reserve(nodes.size()), m.node_deleted_.reserve(nodes.size());
  m.pole_.reserve(nodes.size());
  for (const auto& d : nodes) m.add_node(d);
  std::vector<NodeData>().swap(nodes);  // released before the corners' arrays (peak memory)
  const auto nnz = static_cast<std::size_t>(nn);
  // Corners: face f's are [off[f], off[f + 1]).
  std::vector<std::int64_t> off(nf + 1, 0);
  for (std::size_t fi = 0; fi < nf; ++fi) {
    const int k = size(fi);
    auto where = [&] { return "face " + std::to_string(fi); };
    if (k != 3 && k != 4)
      throw std::invalid_argument(where() + " has " + std::to_string(k) + " nodes (3 or 4 expected)");
    for (int i = 0; i < k; ++i) {
      const int a = node(fi, i);
      if (a < 0 || a >= nn)
        throw std::invalid_argument(where() + " refers to node " + std::to_string(a) + ", mesh has " +
                                    std::to_string(nn) + " nodes");
      for (int j = 0; j < i; ++j)
        if (node(fi, j) == a)
          throw std::invalid_argument(where() + " uses node " + std::to_string(a) + " twice");
    }
    off[fi + 1] = off[fi] + k;
  }
  const auto nc = static_cast<std::size_t>(off[nf]);
  if (2 * nc > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument(std::to_string(nc) + " face corners: more than a mesh holds (2^30)");
  std::vector<int> c_from(nc), c_to(nc);
  std::vector<std::int32_t> c_face(nc);
  for (std::size_t fi = 0; fi < nf; ++fi) {
    const int k = size(fi);
    for (int i = 0; i < k; ++i) {
      const auto c = static_cast<std::size_t>(off[fi] + i);
      c_from[c] = node(fi, i), c_to[c] = node(fi, (i + 1) % k), c_face[c] = static_cast<std::int32_t>(fi);
    }
  }
  // The opposite corner of each corner (−1: a boundary edge); an edge used twice in the same
  // direction is refused at the later of its two faces. (Corner indices fit in 32 bits: checked
  // above.)
  std::vector<std::int32_t> opp(nc, -1);
  {
    std::vector<std::int32_t> start(nnz + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) ++start[static_cast<std::size_t>(c_from[c]) + 1];
    for (int v = 0; v < nn; ++v) start[v + 1] += start[v];
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    std::vector<std::int32_t> by_origin(nc);
    for (std::size_t c = 0; c < nc; ++c)
      by_origin[static_cast<std::size_t>(fill[c_from[c]]++)] = static_cast<std::int32_t>(c);
    for (std::size_t c = 0; c < nc; ++c) {
      const int a = c_from[c], b = c_to[c];
      for (std::int32_t q = start[a]; q < start[a + 1]; ++q) {
        const auto d = static_cast<std::size_t>(by_origin[q]);
        if (d != c && c_to[d] == b)
          throw std::invalid_argument("face " + std::to_string(std::max(c_face[c], c_face[d])) + ": edge " +
                                      std::to_string(a) + "-" + std::to_string(b) +
                                      " is used twice in the same direction (non-manifold or inconsistent "
                                      "orientation)");
      }
      for (std::int32_t q = start[b]; q < start[b + 1]; ++q)
        if (c_to[by_origin[q]] == a) opp[c] = by_origin[q];
    }
  }
  std::vector<std::int32_t>().swap(c_face);
  // exact_edges: one edge per corner without an opposite and per pair of opposite corners, the
  // half-edge arrays reserved at their size (a mesh built to be kept: a stitched patch); else
  // two half-edges per corner, room for the edges the SMT adds (a background: growing past the
  // reserve would copy every array once more at twice the size).
  std::size_t ne = nc;
  if (exact_edges) {
    ne = 0;
    for (std::size_t c = 0; c < nc; ++c) ne += opp[c] < 0 || static_cast<std::size_t>(opp[c]) > c ? 1 : 0;
    m.edge_deleted_.reserve(ne);
  }
  m.he_to_.reserve(2 * ne), m.he_next_.reserve(2 * ne), m.he_prev_.reserve(2 * ne),
      m.he_face_.reserve(2 * ne);
  m.face_he_.reserve(nf), m.face_size_.reserve(nf), m.face_deleted_.reserve(nf);
  std::vector<HalfedgeH> c_he(nc);
  for (std::size_t fi = 0; fi < nf; ++fi) {
    const int k = size(fi);
    std::array<HalfedgeH, 4> hs{};
    for (int i = 0; i < k; ++i) {
      const auto c = static_cast<std::size_t>(off[fi] + i);
      if (!c_he[c].is_valid()) {
        c_he[c] = m.new_edge(NodeH(c_from[c]), NodeH(c_to[c]));
        if (opp[c] >= 0) c_he[static_cast<std::size_t>(opp[c])] = opposite(c_he[c]);
      }
      hs[i] = c_he[c];
    }
    m.face_he_.emplace_back();
    m.face_size_.push_back(static_cast<std::uint8_t>(k));
    m.face_deleted_.push_back(0);
    ++m.n_live_faces_;
    if (k == 3) ++m.n_live_tris_;
    m.link_face(FaceH(static_cast<int>(fi)), std::span(hs.data(), static_cast<std::size_t>(k)));
  }
  // Boundary half-edges: link them along their loops; a node with two outgoing boundary
  // half-edges is a bow-tie (non-manifold vertex).
  std::vector<HalfedgeH> bnd_out(nnz);
  for (int h = 0; h < m.n_halfedges_allocated(); ++h) {
    if (m.he_face_[h].is_valid()) continue;
    const NodeH a = m.from_node(HalfedgeH(h));
    if (bnd_out[a.idx].is_valid())
      throw std::invalid_argument("node " + std::to_string(a.idx) +
                                  " is non-manifold (two boundary fans meet there)");
    bnd_out[a.idx] = HalfedgeH(h);
  }
  for (int h = 0; h < m.n_halfedges_allocated(); ++h) {
    if (m.he_face_[h].is_valid()) continue;
    const HalfedgeH hn = bnd_out[m.he_to_[h].idx];
    m.he_next_[h] = hn;
    m.he_prev_[hn.idx] = HalfedgeH(h);
  }
  std::vector<int> n_out(nnz, 0);
  for (int h = 0; h < m.n_halfedges_allocated(); ++h) {
    const NodeH a = m.from_node(HalfedgeH(h));
    ++n_out[a.idx];
    if (!m.node_he_[a.idx].is_valid()) m.node_he_[a.idx] = HalfedgeH(h);
  }
  for (int n = 0; n < nn; ++n) {
    if (bnd_out[n].is_valid()) m.node_he_[n] = bnd_out[n];
    const HalfedgeH h0 = m.node_he_[n];
    if (!h0.is_valid()) continue;
    // The fan through node_he_ must hold every outgoing half-edge (no allocation per node).
    int around = 0;
    HalfedgeH h = h0;
    do {
      ++around;
      h = m.ccw_rotated(h);
    } while (h != h0 && around <= n_out[n]);
    if (around != n_out[n])
      throw std::invalid_argument("node " + std::to_string(n) +
                                  " is non-manifold (its faces form several fans)");
  }
  return m;
}

Mesh Mesh::from_index_faces(std::vector<NodeData> nodes, std::span<const std::vector<int>> faces) {
  return build(
      std::move(nodes), faces.size(), [&](std::size_t f) { return static_cast<int>(faces[f].size()); },
      [&](std::size_t f, int i) { return faces[f][static_cast<std::size_t>(i)]; }, false);
}

Mesh Mesh::from_faces(std::vector<NodeData> nodes, std::span<const std::vector<NodeH>> faces) {
  return build(
      std::move(nodes), faces.size(), [&](std::size_t f) { return static_cast<int>(faces[f].size()); },
      [&](std::size_t f, int i) { return faces[f][static_cast<std::size_t>(i)].idx; }, false);
}

Mesh Mesh::from_triangles(std::vector<NodeData> nodes, std::span<const std::array<int, 3>> tris) {
  return build(
      std::move(nodes), tris.size(), [](std::size_t) { return 3; },
      [&](std::size_t f, int i) { return tris[f][static_cast<std::size_t>(i)]; }, false);
}

Mesh Mesh::from_face_array(std::vector<NodeData> nodes, std::span<const std::array<int, 4>> faces) {
  return build(
      std::move(nodes), faces.size(), [&](std::size_t f) { return faces[f][3] < 0 ? 3 : 4; },
      [&](std::size_t f, int i) { return faces[f][static_cast<std::size_t>(i)]; }, true);
}

HalfedgeH Mesh::find_halfedge(NodeH a, NodeH b) const {
  const HalfedgeH h0 = halfedge(a);
  if (!h0.is_valid()) return {};
  HalfedgeH h = h0;
  do {
    if (to_node(h) == b) return h;
    h = ccw_rotated(h);
  } while (h != h0);
  return {};
}

std::vector<HalfedgeH> Mesh::outgoing(NodeH n) const {
  std::vector<HalfedgeH> out;
  const HalfedgeH h0 = halfedge(n);
  if (!h0.is_valid()) return out;
  HalfedgeH h = h0;
  do {
    out.push_back(h);
    h = ccw_rotated(h);
    if (out.size() > static_cast<std::size_t>(n_halfedges_allocated())) break;  // corrupt loop guard
  } while (h != h0);
  return out;
}

std::vector<FaceH> Mesh::faces_around(NodeH n) const {
  std::vector<FaceH> out;
  for (HalfedgeH h : outgoing(n))
    if (face(h).is_valid()) out.push_back(face(h));
  return out;
}

int Mesh::valence(NodeH n) const {
  const HalfedgeH h0 = halfedge(n);
  if (!h0.is_valid()) return 0;
  int k = 0;
  HalfedgeH h = h0;
  do {
    ++k;
    h = ccw_rotated(h);
  } while (h != h0 && k <= n_halfedges_allocated());  // corrupt loop guard, as outgoing()
  return k;
}

std::vector<HalfedgeH> Mesh::face_halfedges(FaceH f) const {
  std::vector<HalfedgeH> out;
  HalfedgeH h = halfedge(f);
  for (int i = 0; i < face_size(f); ++i) {
    out.push_back(h);
    h = next(h);
  }
  return out;
}

void Mesh::repair_node_halfedge(NodeH n) {
  HalfedgeH h0 = node_he_[n.idx];
  if (!h0.is_valid() || is_deleted(h0)) return;
  HalfedgeH h = h0;
  do {
    if (is_boundary(h)) {
      node_he_[n.idx] = h;
      return;
    }
    h = ccw_rotated(h);
  } while (h != h0);
}

std::vector<FaceH> Mesh::replace_faces(std::span<const FaceH> old_faces,
                                       std::span<const std::vector<NodeH>> new_faces) {
  // The region's half-edges, both directions, keyed by (from, to) and sorted for lookup; the
  // edges the new faces create are appended after them (few: searched linearly). Scratch
  // vectors are members so that local operations do not allocate once warmed up.
  auto& local = scratch_he_;
  auto& touched = scratch_nodes_;
  local.clear();
  touched.clear();
  for (FaceH f : old_faces) {
    assert(!is_deleted(f));
    HalfedgeH h = face_he_[f.idx];
    for (int i = 0; i < face_size_[f.idx]; ++i, h = he_next_[h.idx]) {
      const NodeH a = from_node(h), b = to_node(h);
      local.push_back({key(a, b), h});
      local.push_back({key(b, a), opposite(h)});
      touched.push_back(a);
    }
  }
  std::sort(local.begin(), local.end(), [](const LocalHe& x, const LocalHe& y) { return x.key < y.key; });
  local.erase(std::unique(local.begin(), local.end(),
                          [](const LocalHe& x, const LocalHe& y) { return x.key == y.key; }),
              local.end());
  const auto n_old = static_cast<std::ptrdiff_t>(local.size());
  auto find = [&](std::uint64_t k) -> HalfedgeH {
    const auto end = local.begin() + n_old;
    const auto it =
        std::lower_bound(local.begin(), end, k, [](const LocalHe& x, std::uint64_t v) { return x.key < v; });
    if (it != end && it->key == k) return it->h;
    for (auto j = end; j != local.end(); ++j)
      if (j->key == k) return j->h;
    return {};
  };
  for (FaceH f : old_faces) {
    HalfedgeH h = face_he_[f.idx];
    for (int i = 0; i < face_size_[f.idx]; ++i, h = he_next_[h.idx]) he_face_[h.idx] = FaceH();
    face_deleted_[f.idx] = 1;
    --n_live_faces_;
    if (face_size_[f.idx] == 3) --n_live_tris_;
  }
  std::vector<FaceH> created;
  created.reserve(new_faces.size());
  for (const auto& nf : new_faces) {
    assert(nf.size() == 3 || nf.size() == 4);
    std::array<HalfedgeH, 4> hs{};
    for (std::size_t i = 0; i < nf.size(); ++i) {
      const NodeH a = nf[i];
      const NodeH b = nf[(i + 1) % nf.size()];
      HalfedgeH h = find(key(a, b));
      if (!h.is_valid()) {
        h = new_edge(a, b);
        local.push_back({key(a, b), h});
        local.push_back({key(b, a), opposite(h)});
      }
      assert(!he_face_[h.idx].is_valid());
      hs[i] = h;
      touched.push_back(a);
    }
    const FaceH f(n_faces_allocated());
    face_he_.emplace_back();
    face_size_.push_back(static_cast<std::uint8_t>(nf.size()));
    face_deleted_.push_back(0);
    ++n_live_faces_;
    if (nf.size() == 3) ++n_live_tris_;
    link_face(f, std::span(hs.data(), nf.size()));
    created.push_back(f);
  }
  // Edges of the region no face uses any more (interior ones, by the precondition) go.
  for (const LocalHe& x : local) {
    const int e = x.h.idx >> 1;
    if ((x.h.idx & 1) || edge_deleted_[e]) continue;
    if (!he_face_[x.h.idx].is_valid() && !he_face_[x.h.idx ^ 1].is_valid()) {
      edge_deleted_[e] = 1;
      --n_live_edges_;
    }
  }
  // Give every touched node a live outgoing half-edge, a boundary one if it has one; nodes
  // left with none are interior nodes the new faces dropped: delete them.
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  for (const NodeH n : touched) {
    const HalfedgeH cur = node_he_[n.idx];
    if (cur.is_valid() && !is_deleted(cur)) {
      repair_node_halfedge(n);
      continue;
    }
    HalfedgeH best;  // the smallest live one: deterministic
    for (const LocalHe& x : local)
      if (!edge_deleted_[x.h.idx >> 1] && from_node(x.h) == n && (!best.is_valid() || x.h < best)) best = x.h;
    if (best.is_valid()) {
      node_he_[n.idx] = best;
      repair_node_halfedge(n);
    } else if (!node_deleted_[n.idx]) {
      node_deleted_[n.idx] = 1;
      node_he_[n.idx] = HalfedgeH();
      --n_live_nodes_;
    }
  }
  return created;
}

CompactionMaps Mesh::compact() {
  CompactionMaps maps;
  maps.node_old2new.assign(uv_.size(), -1);
  maps.face_old2new.assign(face_he_.size(), -1);
  std::vector<std::int32_t> he_old2new(he_to_.size(), -1);
  int k = 0;
  for (int i = 0; i < n_nodes_allocated(); ++i)
    if (!node_deleted_[i]) maps.node_old2new[i] = k++;
  k = 0;
  for (int e = 0; e < n_edges_allocated(); ++e)
    if (!edge_deleted_[e]) {
      he_old2new[2 * e] = 2 * k;
      he_old2new[2 * e + 1] = 2 * k + 1;
      ++k;
    }
  k = 0;
  for (int f = 0; f < n_faces_allocated(); ++f)
    if (!face_deleted_[f]) maps.face_old2new[f] = k++;

  auto mh = [&](HalfedgeH h) { return h.is_valid() ? HalfedgeH(he_old2new[h.idx]) : h; };
  auto mn = [&](NodeH n) { return n.is_valid() ? NodeH(maps.node_old2new[n.idx]) : n; };
  auto mf = [&](FaceH f) { return f.is_valid() ? FaceH(maps.face_old2new[f.idx]) : f; };

  Mesh out;  // reserved at its size: a compacted mesh is mostly kept as it is
  const auto nn = static_cast<std::size_t>(n_live_nodes_), ne = static_cast<std::size_t>(n_live_edges_),
             nf = static_cast<std::size_t>(n_live_faces_);
  out.uv_.reserve(nn), out.xyz_.reserve(nn), out.M_.reserve(nn), out.cls_.reserve(nn), out.pole_.reserve(nn);
  out.node_he_.reserve(nn), out.node_deleted_.reserve(nn);
  out.he_to_.reserve(2 * ne), out.he_next_.reserve(2 * ne), out.he_prev_.reserve(2 * ne);
  out.he_face_.reserve(2 * ne), out.edge_deleted_.reserve(ne);
  out.face_he_.reserve(nf), out.face_size_.reserve(nf), out.face_deleted_.reserve(nf);
  for (int i = 0; i < n_nodes_allocated(); ++i) {
    if (node_deleted_[i]) continue;
    out.uv_.push_back(uv_[i]);
    out.xyz_.push_back(xyz_[i]);
    out.M_.push_back(M_[i]);
    out.cls_.push_back(cls_[i]);
    out.pole_.push_back(pole_[i]);
    out.node_he_.push_back(mh(node_he_[i]));
    out.node_deleted_.push_back(0);
  }
  for (int h = 0; h < n_halfedges_allocated(); ++h) {
    if (edge_deleted_[h >> 1]) continue;
    out.he_to_.push_back(mn(he_to_[h]));
    out.he_next_.push_back(mh(he_next_[h]));
    out.he_prev_.push_back(mh(he_prev_[h]));
    out.he_face_.push_back(mf(he_face_[h]));
    if ((h & 1) == 0) out.edge_deleted_.push_back(0);
  }
  for (int f = 0; f < n_faces_allocated(); ++f) {
    if (face_deleted_[f]) continue;
    out.face_he_.push_back(mh(face_he_[f]));
    out.face_size_.push_back(face_size_[f]);
    out.face_deleted_.push_back(0);
  }
  out.n_live_nodes_ = n_live_nodes_;
  out.n_live_edges_ = n_live_edges_;
  out.n_live_faces_ = n_live_faces_;
  out.n_live_tris_ = n_live_tris_;
  *this = std::move(out);
  return maps;
}

double face_area_uv(const Mesh& m, FaceH f) {
  // A fan from the first corner (relative coordinates: no cancellation far from the origin).
  const auto n = m.face_nodes(f);
  double a = signed_area(m.uv(n[0]), m.uv(n[1]), m.uv(n[2]));
  if (m.face_size(f) == 4) a += signed_area(m.uv(n[0]), m.uv(n[2]), m.uv(n[3]));
  return a;
}

bool is_face_valid_uv(const Mesh& m, FaceH f) {
  const auto n = m.face_nodes(f);
  const int k = m.face_size(f);
  for (int i = 0; i < k; ++i)
    if (signed_area(m.uv(n[(i + k - 1) % k]), m.uv(n[i]), m.uv(n[(i + 1) % k])) <= 0.0) return false;
  return true;
}

}  // namespace aniquad
