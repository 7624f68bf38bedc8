// smt_cases: the SMT on the built-in cases' background meshes (the real pipeline without I/O).
//   smt_cases [--level] [--verbose] [--worst N] [--repeat N] [--slw W1,W2..] [--passes N] [--post-passes N]
//   [--settle L] [--post-every-run] [--digest] [--paranoid]
//             [--w-len W] [--floor S] [--fast] [--no-optimize] [--no-untangle] [--no-rotate] [--no-post]
//             CASE[:k=v,...]
//             ... e.g. smt_cases plate nozzle cylinder:c=0.35 wing
// Prints per case: quads, lengths in [1/√2,√2], quads with all angles in [45°,135°], min
// scaled Jacobian, irregular interior nodes (count and %), inverted faces, triangles left and
// the conversion rate (quads/s, best of N repeats on fresh copies of the background).
// --digest adds a hash of the final meshes (node uv bits and face nodes): equal digests mean an
// optimisation left the meshes bit for bit unchanged.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "mesher/background/background.hpp"
#include "mesher/background/surface_metric.hpp"
#include "mesher/cases/case.hpp"
#include "mesher/core/ops.hpp"
#include "mesher/core/quality.hpp"
#include "mesher/core/surface_check.hpp"
#include "mesher/smt/smt.hpp"

using namespace aniquad;

namespace {

// The n worst quads by metric scaled Jacobian: value, corner, whether its node is fixed (on the
// boundary), its number of faces and the quad's metric angles (where to look for the cause).
void print_worst(const Mesh& m, int n, int patch) {
  std::vector<std::pair<double, int>> sj;
  m.for_each_face([&](FaceH f) { sj.emplace_back(scaled_jacobian(m, f), f.idx); });
  std::sort(sj.begin(), sj.end());
  for (int i = 0; i < n && i < static_cast<int>(sj.size()); ++i) {
    const FaceH f(sj[i].second);
    std::array<double, 4> deg{};
    const int k = metric_corner_angles(m, f, deg);
    const auto ns = m.face_nodes(f);
    std::printf("    patch %d face %d sj %.3f:", patch, f.idx, sj[i].first);
    for (int j = 0; j < k; ++j) {
      int nf = 0;
      const HalfedgeH h0 = m.halfedge(ns[j]);
      HalfedgeH h = h0;
      do {
        nf += m.face(h).is_valid() ? 1 : 0;
        h = m.ccw_rotated(h);
      } while (h != h0);
      std::printf(" [%d %s f%d %.1f°]", ns[j].idx, m.is_boundary(ns[j]) ? "B" : "I", nf, deg[j]);
    }
    std::printf("\n");
  }
}

// FNV-1a over the live nodes' uv bits and the live faces' node lists, in index order.
std::uint64_t digest(const Mesh& m, std::uint64_t h) {
  auto add = [&h](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  for (int i = 0; i < m.n_nodes_allocated(); ++i) {
    if (m.is_deleted(NodeH(i))) continue;
    const Vec2 p = m.uv(NodeH(i));
    add(&i, sizeof i), add(p.data(), 2 * sizeof(double));
  }
  m.for_each_face([&](FaceH f) {
    for (NodeH n : m.face_nodes(f)) add(&n.idx, sizeof n.idx);
  });
  return h;
}

void run_case(const std::string& spec, const SmtOptions& opt, int repeat, bool verbose, int worst, bool dig) {
  const std::size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  std::map<std::string, double> par;
  if (colon != std::string::npos) {
    std::string rest = spec.substr(colon + 1);
    for (std::size_t p = 0; p < rest.size();) {
      const std::size_t comma = std::min(rest.find(',', p), rest.size());
      const std::string kv = rest.substr(p, comma - p);
      const std::size_t eq = kv.find('=');
      par[kv.substr(0, eq)] = std::atof(kv.substr(eq + 1).c_str());
      p = comma + 1;
    }
  }
  const Case c = make_case(name, par);
  const BackgroundResult bg = mesh_background(c.model, *c.metric);
  QualityReport total;
  QualityOptions qo;
  qo.keep_values = false;
  double seconds = 0.0;
  long quads = 0, left = 0, bad = 0;
  std::string defects;
  std::uint64_t hash = 1469598103934665603ULL;
  for (const PatchMesh& pm : bg.patches) {
    const PatchInfo* info = nullptr;
    for (const PatchInfo& p : c.model.patches)
      if (p.tag == pm.patch) info = &p;
    const SurfaceMetric sm(*info->surface, *c.metric);
    double best = 1e300;
    Mesh out;
    SmtCounts k;
    std::array<double, 3> split{};
    for (int r = 0; r < repeat; ++r) {
      Mesh m = pm.mesh;
      const auto t0 = std::chrono::steady_clock::now();
      const SmtResult res = convert_to_quads(m, opt, &sm);
      if (r == 0) k = res.counts, split = {res.seconds_front, res.seconds_fallback, res.seconds_post};
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (r == 0) out = std::move(m);
    }
    seconds += best;
    quads += out.n_quads();
    left += out.n_triangles();
    combine(total, measure_quality(out, qo));
    const SurfaceCheck sc = check_on_surface(out, info->surface.get());
    bad += sc.n_bad_faces();
    if (!sc.ok()) defects += " [patch " + std::to_string(pm.patch) + ": " + sc.summary() + "]";
    if (dig) hash = digest(out, hash);
    if (worst > 0) print_worst(out, worst, pm.patch);
    if (verbose)
      std::printf(
          "  patch %d: tris %d, front %d closing %d pairing %d rings %d moves %d seams %d splits %d "
          "recoveries %d failed %d swaps %d transition seams %d front splits %d; s front %.3f fallback %.3f "
          "post %.3f (first repeat)\n",
          pm.patch, pm.mesh.n_triangles(), k.quads_front, k.quads_closing, k.quads_pairing, k.fallback_rings,
          k.fallback_moves, k.seams, k.splits, k.recoveries, k.failed_bases, k.swaps, k.transition_seams,
          k.front_splits, split[0], split[1], split[2]);
  }
  std::printf(
      "%-16s quads %6ld  L[.71,1.41] %5.1f%%  ang[45,135] %5.1f%%  minSJ %6.3f  irregular %5lld (%4.1f%%)  "
      "inverted %lld  tris %ld  %8.0f quads/s  invalid on the surface %ld%s\n",
      spec.c_str(), quads, 100.0 * total.fraction_length_in_sqrt2(), 100.0 * total.fraction_quads_45_135(),
      total.min_scaled_jacobian(), static_cast<long long>(total.n_irregular_interior),
      100.0 * total.fraction_irregular_interior(), static_cast<long long>(total.n_inverted), left,
      quads / std::max(seconds, 1e-12), bad, defects.c_str());
  if (dig) std::printf("%-16s digest %016llx\n", spec.c_str(), static_cast<unsigned long long>(hash));
}

}  // namespace

int main(int argc, char** argv) {
  SmtOptions opt;
  int repeat = 1;
  bool verbose = false;
  int worst = 0;
  bool dig = false;
  std::vector<std::string> cases;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--level"))
      opt.selection = BaseSelection::Level;
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--paranoid"))
      aniquad::set_paranoid(true);  // validate the whole mesh after every operation
    else if (!std::strcmp(argv[i], "--digest"))
      dig = true;
    else if (!std::strcmp(argv[i], "--verbose"))
      verbose = true;
    else if (!std::strcmp(argv[i], "--worst") && i + 1 < argc)
      worst = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--post-every-run"))
      opt.pick_before_post = false;
    else if (!std::strcmp(argv[i], "--settle") && i + 1 < argc)
      opt.post_options.settle_length = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--post-passes") && i + 1 < argc)
      opt.post_options.smoothing_passes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--w-len") && i + 1 < argc)
      opt.post_options.w_len = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--floor") && i + 1 < argc)
      opt.post_options.sine_floor = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-untangle"))
      opt.post_options.untangle = false;
    else if (!std::strcmp(argv[i], "--no-post"))
      opt.post = false;
    else if (!std::strcmp(argv[i], "--no-rotate"))
      opt.post_options.rotate_edges = false;
    else if (!std::strcmp(argv[i], "--fast"))
      use_fast_preset(opt);
    else if (!std::strcmp(argv[i], "--no-optimize"))
      opt.post_options.optimize = false;
    else if (!std::strcmp(argv[i], "--passes") && i + 1 < argc)
      opt.smoothing_passes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--slw") && i + 1 < argc) {  // comma-separated list
      opt.side_length_weights.clear();
      for (const char* q = argv[++i]; *q;) {
        char* end = nullptr;
        opt.side_length_weights.push_back(std::strtod(q, &end));
        q = *end ? end + 1 : end;
      }
    } else if (argv[i][0] == '-') {
      std::fprintf(
          stderr,
          "usage: smt_cases [--level] [--verbose] [--worst N] [--repeat N] [--slw W1,W2..] [--passes N] "
          "[--post-passes N] [--settle L] [--post-every-run] [--digest] [--w-len W] [--floor S] "
          "[--fast] [--no-optimize] [--no-untangle] [--no-rotate] [--no-post] CASE[:k=v,...] ...%s%s\n",
          std::strcmp(argv[i], "--help") != 0 ? "\nunknown option " : "",
          std::strcmp(argv[i], "--help") != 0 ? argv[i] : "");
      return std::strcmp(argv[i], "--help") != 0 ? 2 : 0;
    } else {
      cases.emplace_back(argv[i]);
    }
  }
  if (cases.empty()) cases = {"plate", "nozzle", "cylinder:c=0.35", "wing"};
  try {
    for (const std::string& s : cases) run_case(s, opt, repeat, verbose, worst, dig);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "smt_cases: %s\n", e.what());
    return 1;
  }
  return 0;
}
