#include "fe_bridge/driver/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <numeric>
#include <optional>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/driver/mpi_pack.hpp"
#include "fe_bridge/driver/progress.hpp"
#include "fe_bridge/driver/report_util.hpp"
#include "mesher/core/refined_metric.hpp"
#include "mesher/core/stopwatch.hpp"

namespace aniquad {

std::vector<int> deal_patches(const std::vector<double>& cost, int n_ranks) {
  return deal_dynamically(cost, cost, n_ranks);
}

std::vector<int> patch_writers(const std::vector<double>& expected_quads, int n_ranks) {
  double total = 0.0;
  for (const double q : expected_quads) total += 1.0 + q;
  std::vector<int> w(expected_quads.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < expected_quads.size(); ++i) {
    const double mid = acc + 0.5 * (1.0 + expected_quads[i]);
    w[i] = std::min(n_ranks - 1, static_cast<int>(mid / total * n_ranks));
    acc += 1.0 + expected_quads[i];
  }
  return w;
}

namespace {

/// The items by decreasing cost (ties: item order): the order they are dealt or taken in.
std::vector<std::size_t> largest_first(const std::vector<double>& cost) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  return order;
}

}  // namespace

std::vector<int> deal_dynamically(const std::vector<double>& cost, const std::vector<double>& seconds,
                                  int n_ranks) {
  std::vector<double> busy(static_cast<std::size_t>(n_ranks), 0.0);  // each rank free from then on
  std::vector<int> owner(cost.size());
  for (const std::size_t i : largest_first(cost)) {
    const auto r = std::min_element(busy.begin(), busy.end()) - busy.begin();
    owner[i] = static_cast<int>(r);
    busy[r] += seconds[i];
  }
  return owner;
}

namespace {

class LocalTickets final : public Tickets {
 public:
  [[nodiscard]] long next() override { return next_++; }

 private:
  long next_ = 0;
};

}  // namespace

std::unique_ptr<Tickets> SerialTeam::tickets() const {
  return std::make_unique<LocalTickets>();
}

namespace {

/// One unit of stages 1 and 2: a whole patch (of == 1) or piece `piece` of `of`.
struct WorkItem {
  std::size_t patch;
  int piece;
  int of;
};

/// Every rank's item reports, by item index (every rank learns all).
std::vector<PatchReport> gather_item_reports(const Team& team, const std::vector<PatchWork>& work,
                                             const std::vector<std::size_t>& my_items, std::size_t n_items) {
  Packer pk;
  for (std::size_t k = 0; k < work.size(); ++k) {
    pk.put(static_cast<std::uint64_t>(my_items[k]));
    pack_report(pk, work[k].report);
  }
  std::vector<PatchReport> out(n_items);
  for (const auto& bytes : team.allgather(pk.bytes)) {
    Unpacker up(bytes.data(), bytes.size());
    while (!up.done()) {
      const auto j = static_cast<std::size_t>(up.get<std::uint64_t>());
      out[j] = unpack_report(up);
    }
  }
  return out;
}

/// Every rank's x, in rank order.
std::vector<double> all_ranks(const Team& team, double x) {
  Packer pk;
  pk.put(x);
  std::vector<double> all;
  for (const auto& bytes : team.allgather(pk.bytes)) {
    Unpacker up(bytes.data(), bytes.size());
    all.push_back(up.get<double>());
  }
  return all;
}

/// The largest of every rank's x.
double max_over_ranks(const Team& team, double x) {
  const std::vector<double> all = all_ranks(team, x);
  return *std::max_element(all.begin(), all.end());
}

/// Every rank's patch reports, in source order (every rank learns all).
std::vector<PatchReport> gather_reports(const Team& team, const std::vector<PatchWork>& mine,
                                        const std::vector<int>& tags) {
  Packer pk;
  pk.put(static_cast<std::uint64_t>(mine.size()));
  for (const PatchWork& w : mine) pack_report(pk, w.report);
  std::vector<PatchReport> out(tags.size());
  for (const auto& bytes : team.allgather(pk.bytes)) {
    Unpacker up(bytes.data(), bytes.size());
    const auto n = up.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < n; ++k) {
      PatchReport r = unpack_report(up);
      for (std::size_t i = 0; i < tags.size(); ++i)
        if (tags[i] == r.patch) out[i] = r;
    }
  }
  return out;
}

/// A stage takes as long as its slowest rank: the sum of that rank's patches.
template <class Seconds>
double slowest_rank(const std::vector<PatchReport>& patches, int n_ranks, Seconds seconds) {
  std::vector<double> per_rank(static_cast<std::size_t>(n_ranks), 0.0);
  for (const PatchReport& p : patches) per_rank[static_cast<std::size_t>(p.rank)] += seconds(p);
  return *std::max_element(per_rank.begin(), per_rank.end());
}

std::string on_ranks(std::size_t n_patches, std::size_t n_items, int size) {
  return fmt::format("{} patches{} on {} rank{}", n_patches,
                     n_items == n_patches ? "" : fmt::format(" ({} pieces)", n_items), size,
                     size > 1 ? "s" : "");
}

}  // namespace

void check_job_size(const CadModel& model, const MetricField& metric, const PipelineOptions& opt) {
  const double limit = opt.max_quads > 0.0 ? opt.max_quads : default_max_quads();
  const JobSize js = estimate_job_size(model, metric);
  if (!(js.quads <= limit) || !(js.curve_segments <= limit))
    throw std::invalid_argument(
        fmt::format("the metric ({}) asks for about {:.3g} quads and {:.3g} curve segments, more than "
                    "--max-quads {:.3g}{}: "
                    "give a coarser metric or a larger --max-quads",
                    metric.describe(), js.quads, js.curve_segments, limit,
                    opt.max_quads > 0.0 ? "" : " (half of this machine's memory at 1500 bytes a quad)"));
}

std::vector<int> ModelPatches::tags() const {
  std::vector<int> t;
  for (const PatchInfo& p : model_.patches) t.push_back(p.tag);
  return t;
}

void ModelPatches::prepare(StagesResult& out, const ProgressFn& say) {
  check_job_size(model_, metric_, opt_);
  MeshReport& report = out.report;
  say(stage_start("curves", fmt::format("{} curves", model_.curves.size())));
  const auto t0 = Clock::now();
  out.curves = discretise_curves(model_, metric_, opt_.background);
  curves_ = &out.curves;
  report.seconds_curves = seconds_since(t0);
  report.parity_added = out.curves.parity_added;
  say(stage_done("curves", report.seconds_curves,
                 fmt::format("{} discretised, {} got one more segment for parity", out.curves.curves.size(),
                             out.curves.parity_added.size())));
  cost_.clear();
  sub_.clear();
  for (const PatchInfo& p : model_.patches) {
    cost_.push_back(expected_quads(model_, p.tag, out.curves, metric_));
    SubPatches sp;
    if (opt_.subpatch_quads > 0.0 && cost_.back() > opt_.subpatch_quads)
      sp = on_patch(p.tag,
                    [&] { return decompose_patch(model_, p.tag, out.curves, metric_, opt_.subpatch_quads); });
    else
      sp.pieces.resize(1);  // whole (background() makes its loops)
    sub_.push_back(std::move(sp));
  }
}

PatchWork ModelPatches::background_piece(std::size_t i, int k) {
  if (sub_[i].pieces.size() <= 1) return background(i);
  return aniquad::background_piece(model_, sub_[i], static_cast<std::size_t>(k), metric_, opt_.background);
}

PatchWork ModelPatches::stitch(std::size_t, std::vector<PatchWork>& pieces) {
  const auto t0 = Clock::now();
  PatchWork w = stitch_patch(pieces, model_, metric_, opt_);
  // Measured from the pieces' far sides and its own near side, or else as a whole here.
  const bool measured = w.face_sj.size() == static_cast<std::size_t>(w.mesh.n_faces());
  finish_patch_report(w.report, w.mesh, metric_, {}, !measured, measured ? nullptr : &w.face_sj);
  // The stitch's seconds include the stitched patch's quality (on one rank, like the stitch).
  const double quality = seconds_since(t0) - w.report.seconds_seam;
  w.report.seconds_seam += quality;
  w.report.seconds_quads += quality;
  return w;
}

PatchWork PatchSource::stitch(std::size_t i, std::vector<PatchWork>&) {
  throw std::logic_error("patch index " + std::to_string(i) + ": this source cuts no patch into pieces");
}

PatchWork ModelPatches::background(std::size_t i) {
  return background_patch(model_, model_.patches[i].tag, *curves_, metric_, opt_.background);
}

ProgressEvent ModelPatches::background_event(std::size_t, const PatchReport& r) const {
  return aniquad::background_event(r);
}

void ModelPatches::quads(PatchWork& w) {
  quads_patch(w, model_, metric_, opt_);
  // A piece: the far side of its quality (the stitch measures the near side, stitch()).
  finish_patch_report(w.report, w.mesh, metric_, {}, w.piece < 0, w.piece < 0 ? &w.face_sj : nullptr);
  if (w.piece >= 0 && opt_.stage == Stage::Quads) measure_piece_far_side(w, metric_);
}

namespace {

/// Faces invalid on the surface, over every patch.
long bad_faces(const MeshReport& r) {
  long n = 0;
  for (const PatchReport& p : r.patches) n += p.surface.n_bad_faces();
  return n;
}

long triangles_left(const MeshReport& r) {
  long n = 0;
  for (const PatchReport& p : r.patches) n += p.quality.n_triangles;
  return n;
}

/// The spots of the next refinement round: the ones so far, and one per invalid face with its
/// sizes (already divided by `current` there) halved within two of them.
std::vector<RefinedNear::Spot> next_spots(const MeshReport& r, const MetricField& metric,
                                          const RefinedNear* current) {
  std::vector<RefinedNear::Spot> spots = current ? current->spots() : std::vector<RefinedNear::Spot>{};
  for (const PatchReport& p : r.patches) {
    int last = -1;
    for (const FaceDefect& d : p.surface.defects) {
      if (d.face == last || !d.at.allFinite()) continue;
      last = d.face;
      const double s = current ? current->scale(d.at) : 1.0;
      const double h = smallest_size(metric.at(d.at)) / s;
      spots.push_back({d.at, 2.0 * h, 2.0 * s});
    }
  }
  return spots;
}

/// A face smaller than the size has curves of one segment each whatever the metric there: a
/// patch with an invalid face and at most kSmallPatchSegments boundary segments gets twice the
/// segments on its curves (and its neighbours on the curves they share) in `min_segments`.
void split_small_patches(const CadModel& model, const StagesResult& s, std::map<int, int>& min_segments) {
  std::map<int, int> segments;  // curve tag → its segments now
  for (const CurveDiscretisation& cd : s.curves.curves) segments[cd.curve] = cd.n_segments();
  for (const PatchReport& p : s.report.patches) {
    if (p.surface.n_bad_faces() == 0) continue;
    std::vector<std::pair<int, int>> uses;  // (curve tag, its segments now)
    int total = 0;
    for (const auto& loop : model.patch(p.patch).loops)
      for (const CurveUse& u : loop) {
        const auto it = segments.find(u.curve);
        if (model.curve(u.curve).is_degenerate || it == segments.end()) continue;
        uses.emplace_back(u.curve, it->second);
        total += it->second;
      }
    if (total > kSmallPatchSegments) continue;
    for (const auto& [tag, n] : uses) {
      int& m = min_segments[tag];
      m = std::max(m, 2 * n);
    }
  }
}

/// a has fewer invalid faces than b, or as many and fewer triangles left.
bool fewer_defects(const MeshReport& a, const MeshReport& b) {
  const long fa = bad_faces(a), fb = bad_faces(b);
  return fa < fb || (fa == fb && triangles_left(a) < triangles_left(b));
}

}  // namespace

StagesResult run_stages(const CadModel& model, const MetricField& metric, const PipelineOptions& opt,
                        const Team& team, const ProgressFn& progress) {
  ModelPatches source(model, metric, opt);
  StagesResult best = run_stages(source, team, progress);
  if (opt.stage != Stage::Quads) return best;
  // The last repair: the whole job again with the sizes halved round the faces still invalid
  // (every rank has every patch's defects, so every rank builds the same metric). A round that
  // leaves no fewer invalid faces is not kept, but the next round refines on from it (its
  // spots and its invalid faces): a defect may need its sizes divided more than once before
  // the faces round it come out valid.
  std::shared_ptr<const RefinedNear> current;  // best's metric (null: the one given)
  std::shared_ptr<const RefinedNear> last;     // the last round's, kept or not
  StagesResult last_result;                    // its curves and report (not its meshes)
  last_result.curves = best.curves;
  last_result.report = best.report;
  const long bad_asked = bad_faces(best.report);
  std::string stopped;
  PipelineOptions refined_opt = opt;  // with the small faces' curves split (min_segments)
  std::size_t n_split = 0;            // curves split in best's round
  for (int round = 1; round <= opt.surface_refinements; ++round) {
    const long bad = bad_faces(last_result.report);
    if (bad_faces(best.report) == 0 || bad == 0 || bad > kMaxRefinedSpots) break;
    PipelineOptions round_opt = refined_opt;
    split_small_patches(model, last_result, round_opt.background.min_segments);
    auto refined =
        std::make_shared<const RefinedNear>(metric, next_spots(last_result.report, metric, last.get()));
    if (progress && team.rank() == 0)
      progress(
          stage_info("repair", fmt::format("{} face{} invalid on the surface: the job again with the sizes "
                                           "divided by 2 round them (round {} of {})",
                                           bad, bad == 1 ? "" : "s", round, opt.surface_refinements)));
    // Every rank ends a collective stage with the same exception (Team::collective), so every
    // rank takes the same branch here.
    auto attempt = [&](const PipelineOptions& o, bool last_word) -> std::optional<StagesResult> {
      ModelPatches again(model, *refined, o);
      try {
        return run_stages(again, team, progress);
      } catch (const InternalError&) {
        throw;
      } catch (const std::exception& e) {  // the finer sizes failed (memory, a boundary)
        if (last_word)
          stopped = fmt::format("round {} of the repair by finer sizes stopped: {}", round, e.what());
        return std::nullopt;
      }
    };
    std::optional<StagesResult> next = attempt(refined_opt, true);
    if (!next) break;  // keep what is at hand
    // The small faces' curves split too, tried only where the finer sizes alone leave faces
    // invalid (splitting them first can lead the rounds elsewhere), kept when better.
    bool split = false;
    if (round_opt.background.min_segments != refined_opt.background.min_segments &&
        bad_faces(next->report) > 0) {
      std::optional<StagesResult> alt = attempt(round_opt, false);
      if (alt && fewer_defects(alt->report, next->report)) {
        next = std::move(alt);
        split = true;
      }
    }
    if (split) refined_opt = std::move(round_opt);
    last = refined;
    last_result.curves = next->curves;
    last_result.report = next->report;
    if (triangles_left(next->report) > triangles_left(best.report) ||
        bad_faces(next->report) >= bad_faces(best.report))
      continue;  // not kept; the next round refines on from it
    best = std::move(*next);
    best.metric = refined;
    current = std::move(refined);
    n_split = refined_opt.background.min_segments.size() - opt.background.min_segments.size();
  }
  if (!current && !stopped.empty())
    best.report.warnings.push_back(
        fmt::format("{} face{} invalid on the surface: {}", bad_asked, bad_asked == 1 ? "" : "s", stopped));
  if (current) {
    const double f = current->max_factor();
    const long left = bad_faces(best.report);
    best.report.warnings.push_back(
        fmt::format("{} face{} invalid on the surface at the sizes asked: meshed again with the sizes "
                    "divided by up to {:g} round {} point{}{} ({} invalid left{})",
                    bad_asked, bad_asked == 1 ? "" : "s", f, current->spots().size(),
                    current->spots().size() == 1 ? "" : "s",
                    n_split == 0 ? ""
                                 : fmt::format(" and twice the segments on {} curve{} of small faces",
                                               n_split, n_split == 1 ? "" : "s"),
                    left, stopped.empty() ? "" : "; " + stopped));
  }
  return best;
}

StagesResult run_stages(PatchSource& source, const Team& team, const ProgressFn& progress) {
  const int rank = team.rank();
  const int size = team.size();
  const ProgressFn say = [&](const ProgressEvent& e) {
    if (progress && rank == 0) progress(e);
  };
  StagesResult out;
  MeshReport& report = out.report;
  report.n_ranks = size;
  team.collective([&] { source.prepare(out, say); });
  const std::vector<int> tags = source.tags();
  const auto n_patches = tags.size();
  // The work items: every patch, or each of its pieces (sub-patches), with their expected quads.
  std::vector<WorkItem> items;
  std::vector<double> item_cost;
  for (std::size_t i = 0; i < n_patches; ++i) {
    const int n = source.pieces(i);
    for (int k = 0; k < n; ++k) {
      items.push_back({i, k, n});
      item_cost.push_back(n == 1 ? source.cost(i) : source.piece_cost(i, k));
    }
  }
  out.owner.assign(n_patches, 0);
  const bool quads = source.makes_quads();
  const std::string first = source.first_stage();
  say(stage_start(first, on_ranks(n_patches, items.size(), size)));
  std::vector<PatchWork> work;        // this rank's items, in item order
  std::vector<std::size_t> my_items;  // their indices into items
  std::vector<PatchReport> item_reports;
  // The background of item j on this rank (rank 0 tells its own as it is done).
  const auto background = [&](std::size_t j) {
    PatchWork w = items[j].of == 1 ? source.background(items[j].patch)
                                   : source.background_piece(items[j].patch, items[j].piece);
    w.report.rank = rank;
    w.report.expected_quads = item_cost[j];
    if (items[j].piece == 0) say(source.background_event(items[j].patch, w.report));
    return w;
  };
  // The other ranks' backgrounds told, the stage's figures, and the next stage started.
  const auto background_done = [&] {
    long n_triangles = 0;
    for (std::size_t j = 0; j < items.size(); ++j) {
      if (item_reports[j].rank != 0 && items[j].piece == 0)
        say(source.background_event(items[j].patch, item_reports[j]));
      n_triangles += item_reports[j].n_background_triangles;
    }
    report.seconds_background =
        slowest_rank(item_reports, size, [](const PatchReport& p) { return p.seconds_background; });
    say(stage_done(first, report.seconds_background,
                   fmt::format("{} triangles (seconds: the slowest rank)", n_triangles),
                   {{"triangles", static_cast<double>(n_triangles)}}));
    if (quads) say(stage_start("quads", on_ranks(n_patches, items.size(), size)));
  };
  const auto quads_told = [&](const PatchWork& w) {
    say(quads_event(w.report));
    say(post_event(w.report));
  };

  double busy = 0.0;  // this rank's seconds on its items
  if (size == 1 || !source.dynamic_dealing()) {
    // Stage by stage over the items deal_patches gives this rank.
    const std::vector<int> item_owner = deal_patches(item_cost, size);
    team.collective([&] {
      const auto t0 = Clock::now();
      for (std::size_t j = 0; j < items.size(); ++j) {
        if (item_owner[j] != rank) continue;
        work.push_back(background(j));
        my_items.push_back(j);
      }
      busy = seconds_since(t0);
    });
    item_reports = gather_item_reports(team, work, my_items, items.size());
    background_done();
    team.collective([&] {
      const auto t1 = Clock::now();
      for (std::size_t k = 0; k < work.size(); ++k) {
        source.quads(work[k]);
        if (quads && items[my_items[k]].of == 1) quads_told(work[k]);
      }
      busy += seconds_since(t1);
    });
    item_reports = gather_item_reports(team, work, my_items, items.size());
  } else {
    // Dealt dynamically: the next item by ticket, largest expected cost first, background and
    // quads at once; a rank that fails an item goes on with the lower ones only, and the
    // lowest failing item's error is the one thrown (the same whatever rank met it).
    const std::vector<std::size_t> order = largest_first(item_cost);
    const std::unique_ptr<Tickets> tickets = team.tickets();
    const auto t0 = Clock::now();
    team.collective([&] {
      std::size_t failed = items.size();  // the lowest item this rank failed
      std::exception_ptr error;
      for (long t = tickets->next(); t < static_cast<long>(items.size()); t = tickets->next()) {
        const std::size_t j = order[static_cast<std::size_t>(t)];
        if (j > failed) continue;
        try {
          PatchWork w = background(j);
          source.quads(w);
          work.push_back(std::move(w));
          my_items.push_back(j);
        } catch (...) {
          failed = j;
          error = std::current_exception();
        }
      }
      busy = seconds_since(t0);
      Packer pk;
      pk.put(static_cast<std::uint64_t>(failed));
      std::size_t lowest = failed;
      for (const auto& bytes : team.allgather(pk.bytes)) {
        Unpacker up(bytes.data(), bytes.size());
        lowest = std::min(lowest, static_cast<std::size_t>(up.get<std::uint64_t>()));
      }
      if (error && failed == lowest) std::rethrow_exception(error);
    });
    // This rank's items in item order.
    std::vector<std::size_t> by_item(work.size());
    std::iota(by_item.begin(), by_item.end(), std::size_t{0});
    std::sort(by_item.begin(), by_item.end(),
              [&](std::size_t a, std::size_t b) { return my_items[a] < my_items[b]; });
    std::vector<PatchWork> sorted;
    std::vector<std::size_t> sorted_items;
    for (const std::size_t k : by_item) {
      sorted.push_back(std::move(work[k]));
      sorted_items.push_back(my_items[k]);
    }
    work = std::move(sorted);
    my_items = std::move(sorted_items);
    item_reports = gather_item_reports(team, work, my_items, items.size());
    background_done();
    if (quads)
      for (std::size_t k = 0; k < work.size(); ++k)
        if (items[my_items[k]].of == 1) quads_told(work[k]);
  }
  report.rank_item_seconds = all_ranks(team, busy);
  // Who keeps each patch: a whole one its maker; a cut one its writer, who stitches it (the
  // same on every rank).
  std::vector<double> patch_quads(n_patches, 0.0);
  for (std::size_t j = 0; j < items.size(); ++j) patch_quads[items[j].patch] += item_cost[j];
  out.writer = patch_writers(patch_quads, size);
  for (std::size_t j = 0; j < items.size(); ++j)
    out.owner[items[j].patch] = items[j].of == 1 ? item_reports[j].rank : out.writer[items[j].patch];
  const bool any_cut = items.size() != n_patches;
  double seam_seconds = 0.0;  // this rank's stitching
  std::vector<PatchWork>& mine = out.mine;
  if (!any_cut) {
    mine = std::move(work);
  } else {
    // The pieces of each cut patch to the rank that stitches it (every rank sends its pieces
    // of the patches it does not stitch), then the patches in source order.
    Packer pk;
    for (std::size_t k = 0; k < work.size(); ++k) {
      const WorkItem& it = items[my_items[k]];
      if (it.of == 1 || out.owner[it.patch] == rank) continue;
      pk.put(static_cast<std::uint64_t>(my_items[k]));
      pack_mesh(pk, work[k].mesh);
      pack_report(pk, work[k].report);
      pk.put(static_cast<char>(work[k].far_side_measured));
      pk.put_vec(work[k].seam);
      pk.put_vec(work[k].face_sj);
    }
    std::map<std::size_t, PatchWork> pieces;  // item index → its work, for the patches this rank stitches
    for (std::size_t k = 0; k < work.size(); ++k) pieces.emplace(my_items[k], std::move(work[k]));
    for (const auto& bytes : team.allgather(pk.bytes)) {
      Unpacker up(bytes.data(), bytes.size());
      while (!up.done()) {
        const auto j = static_cast<std::size_t>(up.get<std::uint64_t>());
        PatchWork w;
        w.patch = tags[items[j].patch];
        w.mesh = unpack_mesh(up);
        w.report = unpack_report(up);
        w.far_side_measured = up.get<char>() != 0;
        w.seam = up.get_vec<char>();
        w.face_sj = up.get_vec<double>();
        if (out.owner[items[j].patch] == rank) pieces.emplace(j, std::move(w));
      }
    }
    team.collective([&] {
      std::size_t j = 0;
      for (std::size_t i = 0; i < n_patches; ++i) {
        const int n = source.pieces(i);
        if (out.owner[i] == rank) {
          if (n == 1) {
            mine.push_back(std::move(pieces.at(j)));
          } else {
            std::vector<PatchWork> parts;
            for (int k = 0; k < n; ++k)
              parts.push_back(std::move(pieces.at(j + static_cast<std::size_t>(k))));
            PatchWork w = source.stitch(i, parts);
            w.report.rank = rank;
            seam_seconds += w.report.seconds_seam;
            if (quads) quads_told(w);
            mine.push_back(std::move(w));
          }
        }
        j += static_cast<std::size_t>(n);
      }
    });
  }
  report.patches = gather_reports(team, mine, tags);
  if (quads)
    for (const PatchReport& p : report.patches)
      if (p.rank != 0) {
        say(quads_event(p));
        say(post_event(p));
      }
  // The stage's seconds: the slowest rank's pieces, then the stitching (every rank waits for it).
  const double seam_max = any_cut ? max_over_ranks(team, seam_seconds) : 0.0;
  report.seconds_quads =
      slowest_rank(item_reports, size, [](const PatchReport& p) { return p.seconds_quads; }) + seam_max;
  finish_report(report);
  if (quads) {
    say(stage_done(
        "quads",
        slowest_rank(item_reports, size,
                     [](const PatchReport& p) { return p.smt.seconds_front + p.smt.seconds_fallback; }),
        fmt::format("{} quads, {} triangles left", report.quality.n_quads, report.quality.n_triangles),
        {{"quads", static_cast<double>(report.quality.n_quads)},
         {"triangles_left", static_cast<double>(report.quality.n_triangles)}}));
    say(stage_done(
        "post",
        slowest_rank(item_reports, size, [](const PatchReport& p) { return p.smt.seconds_post; }) + seam_max,
        !any_cut ? "clean-up and smoothing" : "clean-up and smoothing, the sub-patches' seams"));
  }
  return out;
}

}  // namespace aniquad
