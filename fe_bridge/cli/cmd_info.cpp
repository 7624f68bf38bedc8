// aniquad info: a model's surfaces and curves with their tags and names, and its physical
// groups — the numbers a solver's boundary conditions are written against.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "fe_bridge/cli/cli.hpp"
#include "fe_bridge/cli/commands.hpp"
#include "fe_bridge/driver/mpi_util.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/gmsh/load_geometry.hpp"
#include "mesher/gmsh/session.hpp"

namespace aniquad::cli {
namespace {

/// Arc length by 64 chords (a listing figure, not a measurement).
double curve_length(const CurveInfo& c) {
  if (!c.geom) return 0.0;
  const auto [t0, t1] = c.geom->range();
  constexpr int kN = 64;
  std::vector<double> t(kN + 1);
  for (int i = 0; i <= kN; ++i) t[i] = t0 + (t1 - t0) * i / kN;
  std::vector<Vec3> x(t.size());
  c.geom->evaluate(t, x, {});
  double len = 0.0;
  for (int i = 0; i < kN; ++i) len += (x[i + 1] - x[i]).norm();
  return len;
}

/// One listing line, without the padding a missing last column leaves.
void line(const std::string& s) {
  std::cout << s.substr(0, s.find_last_not_of(' ') + 1) << "\n";
}

std::string join(const std::vector<int>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ',';
    s += std::to_string(v[i]);
  }
  return s;
}

std::vector<int> curves_of(const PatchInfo& p) {
  std::vector<int> c;
  for (const auto& loop : p.loops)
    for (const CurveUse& u : loop) c.push_back(u.curve);
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

}  // namespace

int run_info_command(const InfoArgs& args, const CommonArgs& common, MPI_Comm comm) {
  if (mpi_rank(comm) != 0) return Done;
  if (args.case_name.empty() == args.geometry.empty())
    throw std::invalid_argument("give a geometry file or --case NAME (one of them)");
  GmshSession session;
  const CadModel model = args.case_name.empty() ? load_geometry(args.geometry, args.trust_geo)
                                                : make_case(args.case_name, args.case_params).model;
  std::vector<const ModelName*> groups, solids;
  for (const ModelName& n : model.names) {
    if (n.physical) groups.push_back(&n);
    if (!n.physical && n.dim == 3) solids.push_back(&n);
  }
  if (common.json) {
    nlohmann::json j;
    j["model"] = model.source;
    j["surfaces"] = nlohmann::json::array();
    for (const PatchInfo& p : model.patches)
      j["surfaces"].push_back(
          {{"tag", p.tag}, {"type", p.type}, {"curves", curves_of(p)}, {"name", model.name_of(2, p.tag)}});
    j["curves"] = nlohmann::json::array();
    for (const CurveInfo& c : model.curves)
      j["curves"].push_back({{"tag", c.tag},
                             {"surfaces", c.patches},
                             {"length", curve_length(c)},
                             {"degenerate", c.is_degenerate},
                             {"name", model.name_of(1, c.tag)}});
    j["solids"] = nlohmann::json::array();
    for (const ModelName* v : solids)
      j["solids"].push_back({{"tag", v->tag}, {"name", v->name}, {"surfaces", v->entities}});
    j["physical_groups"] = nlohmann::json::array();
    for (const ModelName* g : groups)
      j["physical_groups"].push_back(
          {{"dim", g->dim}, {"tag", g->tag}, {"name", g->name}, {"entities", g->entities}});
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return Done;
  }
  if (common.quiet) return Done;
  std::cout << fmt::format("{}: {} surfaces, {} curves, {} physical groups\n", model.source,
                           model.patches.size(), model.curves.size(), groups.size());
  std::cout << "surfaces (tag, type, curves, name)\n";
  for (const PatchInfo& p : model.patches)
    line(
        fmt::format("  {:>5}  {:<16} {:<24} {}", p.tag, p.type, join(curves_of(p)), model.name_of(2, p.tag)));
  std::cout << "curves (tag, surfaces, length, name)\n";
  for (const CurveInfo& c : model.curves)
    line(fmt::format("  {:>5}  {:<16} {:<12} {}", c.tag, join(c.patches),
                     c.is_degenerate ? std::string("(a point)") : fmt::format("{:.6g}", curve_length(c)),
                     model.name_of(1, c.tag)));
  if (!solids.empty()) {
    std::cout << "named solids (tag, name, surfaces)\n";
    for (const ModelName* v : solids)
      line(fmt::format("  {:>5}  {:<16} {}", v->tag, v->name, join(v->entities)));
  }
  if (!groups.empty()) {
    std::cout << "physical groups (dim, tag, name, entities)\n";
    for (const ModelName* g : groups)
      line(fmt::format("  {}  {:>5}  {:<16} {}", g->dim, g->tag, g->name.empty() ? "-" : g->name,
                       join(g->entities)));
  }
  return Done;
}

}  // namespace aniquad::cli
