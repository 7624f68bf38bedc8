#include "mesher/smt/front.hpp"

#include <cmath>
#include <numbers>

#include "mesher/core/metric.hpp"
#include "mesher/smt/local_ops.hpp"

namespace aniquad::smt {
namespace {

bool is_tri(const Mesh& m, FaceH f) {
  return f.is_valid() && m.is_triangle(f);
}

}  // namespace

HalfedgeH next_segment(const Mesh& m, HalfedgeH h) {
  // Turn clockwise around to_node(h) through the triangles until the right side is not one.
  HalfedgeH g = m.next(h);
  for (int guard = 0; is_tri(m, m.face(Mesh::opposite(g))) && guard < 1 << 16; ++guard)
    g = m.next(Mesh::opposite(g));
  return g;
}

HalfedgeH prev_segment(const Mesh& m, HalfedgeH h) {
  HalfedgeH g = m.prev(h);
  for (int guard = 0; is_tri(m, m.face(Mesh::opposite(g))) && guard < 1 << 16; ++guard)
    g = m.prev(Mesh::opposite(g));
  return g;
}

double frontal_angle_end(const Mesh& m, HalfedgeH h) {
  const HalfedgeH n = next_segment(m, h);
  return mangle(m, m.to_node(h), m.to_node(n), m.from_node(h));
}

int loop_length(const Mesh& m, HalfedgeH h, int cap) {
  int k = 1;
  for (HalfedgeH g = next_segment(m, h); g != h && k < cap; g = next_segment(m, g)) ++k;
  return k;
}

bool is_front_node(const Mesh& m, NodeH n) {
  if (m.is_isolated(n)) return false;
  bool tri = false, other = false;
  const HalfedgeH h0 = m.halfedge(n);
  HalfedgeH h = h0;
  do {
    (is_tri(m, m.face(h)) ? tri : other) = true;
    h = m.ccw_rotated(h);
  } while (h != h0);
  return tri && other;
}

SegmentInfo segment_info(const Mesh& m, HalfedgeH h) {
  SegmentInfo s;
  s.h = h;
  const NodeH a = m.from_node(h), b = m.to_node(h);
  s.length = mlen(m, a, b);
  s.triangle = m.face(h);
  s.prev = prev_segment(m, h);
  s.next = next_segment(m, h);
  s.angle_to = mangle(m, b, m.to_node(s.next), a);
  s.angle_from = mangle(m, a, b, m.from_node(s.prev));
  s.h_value = metric::h_value(m.metric(a), m.metric(b));
  return s;
}

std::vector<std::vector<HalfedgeH>> front_loops(const Mesh& m) {
  std::vector<std::vector<HalfedgeH>> loops;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(m.n_halfedges_allocated()), 0);
  for (int i = 0; i < m.n_halfedges_allocated(); ++i) {
    const HalfedgeH h(i);
    if (seen[i] || !is_segment(m, h)) continue;
    std::vector<HalfedgeH> loop;
    HalfedgeH g = h;
    do {
      seen[g.idx] = 1;
      loop.push_back(g);
      g = next_segment(m, g);
    } while (g != h && !seen[g.idx]);
    loops.push_back(std::move(loop));
  }
  return loops;
}

double FrontQueue::key(HalfedgeH h) const {
  const SegmentInfo s = segment_info(m_, h);
  const double dev = (std::abs(s.angle_from - opt_.theta_rect) + std::abs(s.angle_to - opt_.theta_rect)) /
                     (0.5 * std::numbers::pi);
  return std::log(s.h_value) + opt_.angle_weight * dev;
}

void FrontQueue::grow(HalfedgeH h) {
  if (static_cast<std::size_t>(h.idx) >= pos_.size()) {
    const std::size_t n = std::max<std::size_t>(2 * pos_.size(), static_cast<std::size_t>(h.idx) + 1);
    pos_.resize(n, -1);
    level_.resize(n, -1);
  }
}

int FrontQueue::level(HalfedgeH h) const {
  if (static_cast<std::size_t>(h.idx) >= level_.size()) return -1;
  return level_[h.idx];
}

void FrontQueue::set_level(HalfedgeH h, int lv) {
  grow(h);
  level_[h.idx] = lv;
}

void FrontQueue::place(std::size_t i, const Entry& e) {
  heap_[i] = e;
  pos_[static_cast<std::size_t>(e.h)] = static_cast<std::int32_t>(i);
}

void FrontQueue::sift_up(std::size_t i) {
  const Entry e = heap_[i];
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (!e.before(heap_[parent])) break;
    place(i, heap_[parent]);
    i = parent;
  }
  place(i, e);
}

void FrontQueue::sift_down(std::size_t i) {
  const Entry e = heap_[i];
  const std::size_t n = heap_.size();
  for (;;) {
    std::size_t c = 2 * i + 1;
    if (c >= n) break;
    if (c + 1 < n && heap_[c + 1].before(heap_[c])) ++c;
    if (!heap_[c].before(e)) break;
    place(i, heap_[c]);
    i = c;
  }
  place(i, e);
}

void FrontQueue::push(HalfedgeH h) {
  grow(h);
  const int lv = opt_.selection == BaseSelection::Level ? std::max(level_[h.idx], 0) : 0;
  const Entry e{lv, key(h), h.idx};
  const std::int32_t at = pos_[h.idx];
  if (at < 0) {
    heap_.push_back(e);
    sift_up(heap_.size() - 1);
    return;
  }
  const std::size_t i = static_cast<std::size_t>(at);
  const bool up = e.before(heap_[i]);
  heap_[i] = e;
  if (up)
    sift_up(i);
  else
    sift_down(i);
}

HalfedgeH FrontQueue::pop() {
  while (!heap_.empty()) {
    const HalfedgeH h(heap_.front().h);
    pos_[h.idx] = -1;
    const Entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_.front() = last;
      sift_down(0);
    }
    if (is_segment(m_, h)) return h;
  }
  return {};
}

}  // namespace aniquad::smt
