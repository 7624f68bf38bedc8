#pragma once
// Discretisation of the CAD curves from the metric: every curve once, about unit metric length
// per segment, the same t values for every patch that shares the curve.
#include <vector>

#include "mesher/core/cad_model.hpp"
#include "mesher/core/metric_field.hpp"

namespace aniquad {

struct CurveDiscretisation {
  int curve = -1;              ///< CAD tag
  std::vector<double> t;       ///< node parameters, t.front() = t_min, t.back() = t_max, increasing
  double metric_length = 0.0;  ///< ∫ sqrt(r'ᵀ M3D r') dt
  [[nodiscard]] int n_segments() const { return static_cast<int>(t.size()) - 1; }
};

struct CurveOptions {
  int initial_samples = 16;        ///< uniform samples before adaptive refinement
  double max_sample_length = 0.1;  ///< refine sample intervals longer than this (metric units)
  double rel_tol = 1e-4;           ///< refine while Simpson and trapezoid differ by more
  int max_rounds = 40;             ///< refinement rounds (each halves the flagged intervals)
  int max_intervals = 1 << 16;     ///< beyond this many, only max_sample_length refines
};

/// Cumulative metric arc length s(t) sampled adaptively along one curve (piecewise linear).
struct CurveLengthTable {
  std::vector<double> t;
  std::vector<double> s;  ///< s.front() = 0, s.back() = metric length
  [[nodiscard]] double length() const { return s.empty() ? 0.0 : s.back(); }
};

/// Samples ∫ sqrt(r'ᵀ M3D r') dt along the curve. Degenerate curves give the table {t_min, t_max}
/// with length 0. Cost: O(samples) metric and curve evaluations.
[[nodiscard]] CurveLengthTable curve_length_table(const CurveInfo& c, const MetricField& field,
                                                  const CurveOptions& opt = {});

/// The n+1 parameters splitting the table into n pieces of equal metric length, ends exact.
/// Throws std::invalid_argument if n < 1.
[[nodiscard]] std::vector<double> equal_length_params(const CurveLengthTable& table, int n);

/// The default number of segments: max(n_min, round(L)), n_min = 3 for a closed curve (start
/// and end at the same point, or no point), 1 otherwise; 1 for a degenerate curve.
[[nodiscard]] int default_segments(const CurveInfo& c, double L);

}  // namespace aniquad
