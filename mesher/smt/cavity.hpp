#pragma once
// Cavity re-quadrangulation on the surface (beyond the paper): the last local repair of a face
// left invalid on the surface (folded, an edge collapsed, at a doublet) after the fold repair
// has moved what it could. The face and the faces round it (one ring, then two, then three)
// are taken out when they form a disk whose boundary loop has at most 24 nodes and nothing
// inside but free surface nodes; the loop is filled again with the best of
//   - a quadrangulation with no node inside (dynamic programming over the loop's chords: the
//     4 + 1 pattern a tiny CAD face gets becomes its one quad);
//   - a fan of n/2 quads round one new node, placed by a compass search in (u,v);
//   - with `ring` (the repair of a cavity invalid now, when no filling without inner nodes is
//     valid; loops of at most 12 nodes): a ring of n quads inside the loop and the inner
//     polygon filled without nodes, the n new nodes placed by a compass search in (u,v) — the
//     filling of a CAD face smaller than the size whose loop has a straight corner (a
//     triangular face with one side in two segments: its one quad has a corner of 180°, a fan
//     of two quads shares two edges; the ring gives 4 + 1);
// where best means the largest smallest score of its quads: corner sines on the surface and
// in the metric, edge metric length / 0.4. Every new quad is convex in (u,v), turns with the
// surface normal at each corner (check_on_surface's test) and has no collapsed edge; no chord
// reuses an edge outside the cavity, no interior node is left with two faces. The loop's
// edges and every node outside stay as they were. A cavity with no valid filling is left
// untouched. The caller checks the whole patch again (check_on_surface) and keeps the result
// only when it has fewer bad faces.
#include <span>

#include "mesher/core/mesh.hpp"
#include "mesher/core/patch_metric.hpp"
#include "mesher/core/surface.hpp"

namespace aniquad {

/// Re-fills the cavity round each face listed (indices into the mesh; those removed by an
/// earlier cavity are skipped). `metric` (may be null: no fan, no ring) gives a new node's
/// metric; `ring`: the ring filling is tried where a cavity is invalid now (at most 24 searches
/// a call). Returns the
/// cavities re-filled. Deterministic; O(faces · 24⁴) in the worst case.
int requad_cavities(Mesh& mesh, const Surface& surface, const PatchMetric* metric, std::span<const int> faces,
                    bool ring = false);

/// The same for the star of each node listed (the faces round it, then one ring more): an
/// interior node of a bad valence whose quads are slivers gets its star re-filled, with no
/// node inside (the node is gone) or round one new node, when that raises the star's smallest
/// score. Boundary, curve and deleted nodes are skipped. Returns the stars re-filled.
int requad_node_stars(Mesh& mesh, const Surface& surface, const PatchMetric* metric,
                      std::span<const int> nodes);

}  // namespace aniquad
