#pragma once
// Pictures where a person would rather look (cairo, PNG or SVG by the file extension):
// the mesh with faces coloured by quality, and the histograms of the paper's Fig. 23
// (metric edge lengths; minimum and maximum metric angles per quad). Inputs are plain
// arrays, so drawing does not depend on how the quality was measured.
#include <string>
#include <vector>

#include "mesher/core/output_mesh.hpp"

namespace aniquad::io {

struct MeshPictureOptions {
  int width = 1200;  ///< pixels (PNG) or points (SVG)
  int height = 900;
  std::string title;
  std::string quality_label = "scaled Jacobian (metric)";
  double quality_lo = 0.0;  ///< colour scale: lo is red, hi is green
  double quality_hi = 1.0;
  bool draw_edges = true;
};

/// Draws the quads of `mesh` (its triangles when it has no quads), face i coloured by
/// face_quality[i] (NaN: grey) with a colour bar. Empty face_quality: mesh.quad_quality, or
/// one neutral colour. A mesh flat in z is drawn in (x, y) as it is; a 3D surface in an
/// oblique axonometric view (azimuth −35°, elevation 30°) with painter's ordering (far faces
/// first, ties on the face index). Writes `<path>.tmp` and renames. Throws IoError (bad
/// extension, size mismatch, cairo failure).
void draw_mesh_quality(const OutputMesh& mesh, const std::vector<double>& face_quality,
                       const std::string& path, const MeshPictureOptions& opts = {});

struct HistogramSeries {
  std::string label;           ///< legend entry
  std::vector<double> values;  ///< raw values; NaN skipped, values outside [lo, hi) counted apart
};

struct HistogramOptions {
  int width = 900;
  int height = 600;
  std::string title;
  std::string x_label;
  std::string y_label = "fraction [%]";
  double lo = 0.0;  ///< binning on [lo, hi)
  double hi = 3.0;
  int bins = 30;
  std::vector<double> markers;  ///< x positions drawn as dashed vertical lines (ideal values)
};

/// Histograms of one or more series on common axes: each series as a translucent bar
/// outline of its per-bin fraction (percent of its finite values), with axes, ticks, labels
/// and a legend (label, count, and how many fell outside [lo, hi)). Throws IoError.
void draw_histogram(const std::vector<HistogramSeries>& series, const std::string& path,
                    const HistogramOptions& opts);

/// Fig. 23a: metric edge lengths on [0, 3), 30 bins, with the ideal length 1 marked.
void draw_length_histogram(const std::vector<double>& edge_lengths, const std::string& path,
                           const std::string& title = "metric edge lengths");

/// Fig. 23b: per-quad minimum and maximum metric angles on [0°, 180°), 36 bins, 90° marked.
void draw_angle_histogram(const std::vector<double>& min_angles, const std::vector<double>& max_angles,
                          const std::string& path,
                          const std::string& title = "minimum and maximum metric angles per quad");

}  // namespace aniquad::io
