// The comparison table of `aniquad bench`: one block per case, aniquad's row then Gmsh's
// algorithms 0–3 on the same triangles; '*' marks the winner of each figure between aniquad
// and the best Gmsh algorithm for that figure.
#include <fmt/format.h>

#include <cmath>
#include <functional>

#include "fe_bridge/bench/bench.hpp"

namespace aniquad::bench_detail {
namespace {

struct Figure {
  const char* name;
  int width;
  int precision;  ///< digits after the point; 0 for integers
  int better;     ///< +1 higher wins, −1 lower wins, 0 no winner
  std::function<double(const MethodFigures&, const CaseRun&)> value;
};

double rate(const MethodFigures& m) {
  return m.seconds > 0 ? m.quality.n_quads / m.seconds : NAN;
}

const std::vector<Figure>& figures() {
  static const std::vector<Figure> f = {
      {"NQ", 9, 0, 0, [](const MethodFigures& m, const CaseRun&) { return double(m.quality.n_quads); }},
      {"tri", 6, 0, -1, [](const MethodFigures& m, const CaseRun&) { return double(m.quality.n_triangles); }},
      {"inv", 5, 0, -1, [](const MethodFigures& m, const CaseRun&) { return double(m.quality.n_inverted); }},
      {"sec", 8, 4, -1, [](const MethodFigures& m, const CaseRun&) { return m.seconds; }},
      {"quads/s", 9, 0, +1, [](const MethodFigures& m, const CaseRun&) { return rate(m); }},
      {"t/t_aq", 7, 2, 0,
       [](const MethodFigures& m, const CaseRun& c) {
         return m.seconds / std::max(c.aniquad.seconds, 1e-12);
       }},
      {"L√2", 6, 3, +1,
       [](const MethodFigures& m, const CaseRun&) { return m.quality.fraction_length_in_sqrt2(); }},
      {"L2", 6, 3, +1,
       [](const MethodFigures& m, const CaseRun&) { return m.quality.fraction_length_in_2(); }},
      {"45-135", 6, 3, +1,
       [](const MethodFigures& m, const CaseRun&) { return m.quality.fraction_quads_45_135(); }},
      {"60-120", 6, 3, +1,
       [](const MethodFigures& m, const CaseRun&) { return m.quality.fraction_quads_60_120(); }},
      {"minSJ", 6, 3, +1,
       [](const MethodFigures& m, const CaseRun&) { return m.quality.min_scaled_jacobian(); }},
      {"meanSJ", 6, 3, +1,
       [](const MethodFigures& m, const CaseRun&) { return m.quality.mean_scaled_jacobian(); }},
      {"irreg", 6, 0, -1,
       [](const MethodFigures& m, const CaseRun&) { return double(m.quality.n_irregular_interior); }},
      {"irr%", 6, 1, -1,
       [](const MethodFigures& m, const CaseRun&) {
         return 100.0 * m.quality.fraction_irregular_interior();
       }},
  };
  return f;
}

/// a is better than b for this figure (NaN is worst).
bool better(const Figure& f, double a, double b) {
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return f.better > 0 ? a > b : a < b;
}

/// Which rows win figure f: index 0 = aniquad, 1.. = the Gmsh rows.
std::vector<bool> winners(const Figure& f, const CaseRun& c) {
  std::vector<bool> win(1 + c.gmsh.size(), false);
  if (f.better == 0) return win;
  double best = NAN;
  for (const auto& g : c.gmsh)
    if (g.ran && better(f, f.value(g, c), best)) best = f.value(g, c);
  const double a = f.value(c.aniquad, c);
  if (!better(f, best, a)) {
    win[0] = !std::isnan(a);
    return win;
  }
  for (std::size_t i = 0; i < c.gmsh.size(); ++i) win[i + 1] = c.gmsh[i].ran && f.value(c.gmsh[i], c) == best;
  return win;
}

std::string cell(const Figure& f, double v, bool win) {
  std::string s = std::isnan(v) ? "-" : fmt::format("{:.{}f}", v, f.precision);
  if (win) s += "*";
  return fmt::format("{:>{}}", s, f.width + 1);
}

std::string block(const CaseRun& c, int& aq_wins, int& gmsh_wins) {
  std::string out = fmt::format(
      "{}: NT {}, CPU s: curves {:.4f}, background {:.4f}; SMT wall s (its own split): front {:.4f} fallback "
      "{:.4f} post {:.4f}\n",
      c.label, c.nt, c.s_curves, c.s_background, c.s_front, c.s_fallback, c.s_post);
  std::vector<std::vector<bool>> win;
  for (const Figure& f : figures()) {
    win.push_back(winners(f, c));
    if (f.better == 0) continue;
    aq_wins += win.back()[0];
    bool g = false;
    for (std::size_t i = 1; i < win.back().size(); ++i) g = g || win.back()[i];
    gmsh_wins += g;
  }
  auto row = [&](const MethodFigures& m, std::size_t r) {
    std::string s = fmt::format("  {:<8}", m.method);
    if (!m.ran) return s + "  " + m.note + "\n";
    for (std::size_t k = 0; k < figures().size(); ++k)
      s += cell(figures()[k], figures()[k].value(m, c), win[k][r]);
    return s + "\n";
  };
  out += row(c.aniquad, 0);
  for (std::size_t i = 0; i < c.gmsh.size(); ++i) out += row(c.gmsh[i], i + 1);
  return out;
}

}  // namespace

std::string format_cases(const std::vector<CaseRun>& runs) {
  std::string out = fmt::format("  {:<8}", "method");
  for (const Figure& f : figures()) out += fmt::format("{:>{}}", f.name, f.width + 1);
  out += "\n";
  int aq = 0, gm = 0;
  for (const CaseRun& c : runs) out += block(c, aq, gm);
  out += fmt::format(
      "'*' = winner of the figure between aniquad and the best Gmsh algorithm for it: aniquad {} , Gmsh {}\n"
      "sec: aniquad = CPU s of convert_to_quads (front + fallback + post); gmsh-k = the smaller of "
      "recombine()'s "
      "wall s (+ subdivision for 2, 3) and the CPU s of the whole gmsh_recombine call; "
      "t/t_aq = sec / aniquad's sec; L√2, L2 = fraction of metric edge lengths in [1/√2, √2], [0.5, 2]; "
      "45-135, 60-120 = fraction of quads with every metric angle in range; SJ = metric scaled Jacobian; "
      "irreg = interior vertices of valence ≠ 4 (irr% of interior vertices)\n",
      aq, gm);
  return out;
}

nlohmann::json cases_json(const std::vector<CaseRun>& runs) {
  nlohmann::json all = nlohmann::json::array();
  for (const CaseRun& c : runs) {
    nlohmann::json j = {{"case", c.label},
                        {"NT", c.nt},
                        {"seconds",
                         {{"curves", c.s_curves},
                          {"background", c.s_background},
                          {"smt_front", c.s_front},
                          {"smt_fallback", c.s_fallback},
                          {"smt_post", c.s_post}}}};
    auto method = [&](const MethodFigures& m) {
      nlohmann::json mj = {{"method", m.method}, {"ran", m.ran}};
      if (!m.ran) {
        mj["note"] = m.note;
        return mj;
      }
      for (const Figure& f : figures()) {
        const double v = f.value(m, c);
        mj[f.name] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
      }
      return mj;
    };
    j["methods"].push_back(method(c.aniquad));
    for (const auto& g : c.gmsh) j["methods"].push_back(method(g));
    nlohmann::json w;
    for (const Figure& f : figures()) {
      if (f.better == 0) continue;
      const auto win = winners(f, c);
      bool g = false;
      for (std::size_t i = 1; i < win.size(); ++i) g = g || win[i];
      w[f.name] = win[0] ? "aniquad" : (g ? "gmsh" : "none");
    }
    j["winner"] = w;
    all.push_back(j);
  }
  return all;
}

}  // namespace aniquad::bench_detail
