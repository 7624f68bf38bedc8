#include "fe_bridge/bench.hpp"

#include <fmt/format.h>

#include "fe_bridge/api.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad {

BenchResult run_bench(const BenchOptions& opt, const std::function<void(std::string_view)>& progress) {
  GmshSession session;
  BenchResult r;
  r.table = fmt::format("{:<10} {:>9} {:>9} {:>6} {:>6} {:>8} {:>8} {:>10} {:>7} {:>7} {:>7} {:>6}\n", "case", "NT",
                        "NQ", "tri", "inv", "bg s", "quad s", "quads/s", "len√2", "45-135", "minSJ", "irreg");
  for (const std::string& name : opt.cases) {
    if (progress) progress("bench: " + name);
    const Case c = make_case(name);
    const QuadMesh q = mesh_quads(c.model, *c.metric);
    long nt = 0;
    for (const auto& p : q.report.patches) nt += p.n_background_triangles;
    const QualityReport& Q = q.report.quality;
    r.table += fmt::format("{:<10} {:>9} {:>9} {:>6} {:>6} {:>8.3f} {:>8.3f} {:>10.0f} {:>7.3f} {:>7.3f} {:>7.3f} {:>6}\n",
                           name, nt, Q.n_quads, Q.n_triangles, Q.n_inverted, q.report.seconds_background,
                           q.report.seconds_quads, Q.n_quads / std::max(q.report.seconds_quads, 1e-9),
                           Q.fraction_length_in_sqrt2(), Q.fraction_quads_45_135(), Q.min_scaled_jacobian(),
                           Q.n_irregular_interior);
    r.json[name] = {{"NT", nt},
                    {"NQ", Q.n_quads},
                    {"triangles_left", Q.n_triangles},
                    {"inverted", Q.n_inverted},
                    {"seconds_background", q.report.seconds_background},
                    {"seconds_quads", q.report.seconds_quads},
                    {"fraction_length_sqrt2", Q.fraction_length_in_sqrt2()},
                    {"fraction_quads_45_135", Q.fraction_quads_45_135()},
                    {"min_scaled_jacobian", Q.min_scaled_jacobian()},
                    {"irregular", Q.n_irregular_interior}};
  }
  return r;
}

}  // namespace aniquad
