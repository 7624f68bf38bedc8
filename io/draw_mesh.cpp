// draw_mesh_quality: faces filled by quality, projected flat (xy) or axonometric, with a
// colour bar. Painter's ordering handles the hidden faces of a 3D surface.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "io/canvas.hpp"
#include "io/io_error.hpp"
#include "io/pictures.hpp"

namespace aniquad::io {

namespace {
struct Projected {
  std::vector<Vec2> p;        // screen-plane coordinates, y up
  std::vector<double> depth;  // larger is farther from the viewer
};

Projected project(const std::vector<Vec3>& x) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& q : x) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double diag = x.empty() ? 0.0 : (hi - lo).norm();
  Projected out;
  out.p.reserve(x.size());
  out.depth.reserve(x.size());
  const bool flat = x.empty() || hi.z() - lo.z() <= 1e-9 * diag;
  const double az = -35.0 * M_PI / 180.0, el = 30.0 * M_PI / 180.0;
  for (const Vec3& q : x) {
    if (flat) {
      out.p.emplace_back(q.x(), q.y());
      out.depth.push_back(0.0);
      continue;
    }
    const double x1 = q.x() * std::cos(az) - q.y() * std::sin(az);
    const double y1 = q.x() * std::sin(az) + q.y() * std::cos(az);
    out.p.emplace_back(x1, q.z() * std::cos(el) + y1 * std::sin(el));
    out.depth.push_back(y1 * std::cos(el) - q.z() * std::sin(el));
  }
  return out;
}

void colour_bar(cairo_t* cr, double x, double y0, double y1, const MeshPictureOptions& o) {
  const int steps = 100;
  const double w = 18, h = (y1 - y0) / steps;
  for (int k = 0; k < steps; ++k) {
    const draw::Rgb c = draw::quality_colour((k + 0.5) / steps);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x, y1 - (k + 1) * h, w, h + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, y0, w, y1 - y0);
  cairo_stroke(cr);
  for (double t : draw::nice_ticks(o.quality_lo, o.quality_hi, 5)) {
    const double y = y1 - (t - o.quality_lo) / (o.quality_hi - o.quality_lo) * (y1 - y0);
    cairo_move_to(cr, x + w, y);
    cairo_line_to(cr, x + w + 5, y);
    cairo_stroke(cr);
    draw::text(cr, x + w + 8, y + 4, draw::tick_label(t), 12);
  }
  draw::vtext(cr, x + w + 58, 0.5 * (y0 + y1), o.quality_label, 13);
}
}  // namespace

void draw_mesh_quality(const OutputMesh& mesh, const std::vector<double>& face_quality,
                       const std::string& path, const MeshPictureOptions& o) {
  const bool quads = !mesh.quads.empty() || mesh.triangles.empty();
  const std::size_t nf = quads ? mesh.quads.size() : mesh.triangles.size();
  const std::vector<double>& q = !face_quality.empty() ? face_quality
                                 : quads               ? mesh.quad_quality
                                                       : face_quality;
  if (!q.empty() && q.size() != nf)
    throw IoError(fmt::format("{}: {} quality values for {} faces", path, q.size(), nf));
  if (!(o.quality_hi > o.quality_lo))
    throw IoError(fmt::format("{}: empty quality range [{}, {}]", path, o.quality_lo, o.quality_hi));
  const auto nn = static_cast<std::int64_t>(mesh.nodes.size());
  auto corners = [&](std::size_t f) {
    std::vector<std::int64_t> c =
        quads ? std::vector<std::int64_t>(mesh.quads[f].begin(), mesh.quads[f].end())
              : std::vector<std::int64_t>(mesh.triangles[f].begin(), mesh.triangles[f].end());
    for (std::int64_t id : c)
      if (id < 0 || id >= nn)
        throw IoError(fmt::format("{}: face {} references node {}, mesh has {} nodes", path, f, id, nn));
    return c;
  };

  draw::Canvas canvas(path, o.width, o.height);
  cairo_t* cr = canvas.cr();
  const double ml = 30, mr = 110, mt = o.title.empty() ? 40 : 60, mb = 30;
  const double aw = o.width - ml - mr, ah = o.height - mt - mb;
  const Projected pr = project(mesh.nodes);
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec2& p : pr.p) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec2 ext = (hi - lo).cwiseMax(1e-300);
  const double s = std::min(aw / ext.x(), ah / ext.y());
  const Vec2 c = 0.5 * (lo + hi);
  auto px = [&](std::int64_t id) {
    const Vec2& p = pr.p[static_cast<std::size_t>(id)];
    return Vec2(ml + 0.5 * aw + s * (p.x() - c.x()), mt + 0.5 * ah - s * (p.y() - c.y()));
  };

  // Painter's order: farthest face centroid first; ties on the face index.
  std::vector<double> depth(nf, 0.0);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::int64_t id : corners(f)) depth[f] += pr.depth[static_cast<std::size_t>(id)];
  std::vector<std::size_t> order(nf);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });

  const double lw = nf < 3000 ? 0.8 : nf < 30000 ? 0.4 : 0.2;
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (std::size_t f : order) {
    const std::vector<std::int64_t> ids = corners(f);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const Vec2 p = px(ids[k]);
      k == 0 ? cairo_move_to(cr, p.x(), p.y()) : cairo_line_to(cr, p.x(), p.y());
    }
    cairo_close_path(cr);
    const draw::Rgb col = q.empty()
                              ? draw::Rgb{0.55, 0.72, 0.9}
                              : draw::quality_colour((q[f] - o.quality_lo) / (o.quality_hi - o.quality_lo));
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    if (o.draw_edges) {
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
      cairo_set_line_width(cr, lw);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!o.title.empty()) draw::text(cr, o.width / 2.0, 30, o.title, 18, draw::Align::Centre, true);
  draw::text(cr, o.width / 2.0, o.title.empty() ? 25 : 50,
             fmt::format("{} {}, {} nodes", nf, quads ? "quads" : "triangles", mesh.nodes.size()), 13,
             draw::Align::Centre);
  if (!q.empty()) colour_bar(cr, o.width - mr + 15, mt + 0.1 * ah, mt + 0.9 * ah, o);
  canvas.finish();
}

}  // namespace aniquad::io
