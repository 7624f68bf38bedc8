#pragma once
// The pipeline, once: curves + parity → background triangles → SMT + post-processing → the
// surface check, over the patches dealt to the ranks of a Team. mesh_quads (serial, in
// memory) runs it on a SerialTeam and assembles the result; run_mesh (MPI, files) runs it on
// an MpiTeam (mpi_util.hpp) and writes the result collectively; convert_triangles (given
// triangles) runs it on its own PatchSource. Assembly: assemble.hpp.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/patch_work.hpp"

namespace aniquad {

/// The ranks a job runs on, as the pipeline sees them: one (SerialTeam) or an MPI
/// communicator's (MpiTeam). No MPI type crosses this seam.
/// Tickets 0, 1, 2, … shared by every rank of a Team: each ticket is handed out once, to the
/// rank that asks first (the work queue of the dynamic dealing).
class Tickets {
 public:
  virtual ~Tickets() = default;
  [[nodiscard]] virtual long next() = 0;
};

class Team {
 public:
  virtual ~Team() = default;
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int size() const = 0;
  /// Runs f on every rank; when it threw on any rank, every rank throws (MpiTeam: the lowest
  /// failing rank's error; SerialTeam: the error itself, its type kept).
  virtual void collective(const std::function<void()>& f) const = 0;
  /// Every rank's bytes, in rank order, on every rank.
  [[nodiscard]] virtual std::vector<std::vector<char>> allgather(const std::vector<char>& mine) const = 0;
  /// A fresh ticket counter at 0 (collective: every rank calls it, and every rank destroys it).
  [[nodiscard]] virtual std::unique_ptr<Tickets> tickets() const = 0;
};

/// One rank: the serial API's.
class SerialTeam final : public Team {
 public:
  [[nodiscard]] int rank() const override { return 0; }
  [[nodiscard]] int size() const override { return 1; }
  void collective(const std::function<void()>& f) const override { f(); }
  [[nodiscard]] std::vector<std::vector<char>> allgather(const std::vector<char>& mine) const override {
    return {mine};
  }
  [[nodiscard]] std::unique_ptr<Tickets> tickets() const override;
};

/// What the stages leave on a rank.
struct StagesResult {
  CurveSet curves;         ///< the model's discretised curves (empty for given triangles)
  std::vector<int> owner;  ///< per patch (source order): the rank that holds it (mine)
  /// Per patch: the rank that writes it (patch_writers on the expected quads); a cut patch is
  /// stitched there (owner == writer), so the largest meshes are not moved again to be written.
  std::vector<int> writer;
  std::vector<PatchWork> mine;  ///< this rank's patches (source order), compacted
  MeshReport report;            ///< every patch's report (source order), status, stage seconds
  /// The metric the meshes were made in when the surface repair refined it (null: the one
  /// given); the outputs' metric and quality use it.
  MetricFieldPtr metric;
};

/// The surface repair refines round at most this many invalid faces (more: the sizes do not
/// suit the model as a whole; the run stays Partial).
inline constexpr long kMaxRefinedSpots = 256;
/// A patch with an invalid face and at most this many boundary segments also gets its curves'
/// segments doubled in the next round (a CAD face smaller than the size).
inline constexpr int kSmallPatchSegments = 12;

/// Where a job's patches and their background triangles come from: a CAD model's curves and
/// patches meshed in the metric (ModelPatches, the mesh command), or a triangulation at hand
/// charted into each patch's (u,v) (convert.cpp). run_stages does the rest the same way.
class PatchSource {
 public:
  virtual ~PatchSource() = default;
  /// The patches' tags, in the order of the result (the model's, or ascending).
  [[nodiscard]] virtual std::vector<int> tags() const = 0;
  /// Before stage 1, on every rank alike (run_stages makes it collective): checks and what
  /// every patch's stage 1 needs (the curves and their parity, into out.curves and out.report).
  virtual void prepare(StagesResult& out, const ProgressFn& say) = 0;
  /// Patch i's expected quads: balances the ranks, never decides the result.
  [[nodiscard]] virtual double cost(std::size_t i) const = 0;
  /// Stage 1's name in progress events ("background", "chart").
  [[nodiscard]] virtual std::string first_stage() const = 0;
  /// Stage 1 on patch i: its background triangles (report: n_background_triangles, seconds).
  [[nodiscard]] virtual PatchWork background(std::size_t i) = 0;
  /// The progress event of a patch's stage 1 (i: its index).
  [[nodiscard]] virtual ProgressEvent background_event(std::size_t i, const PatchReport& r) const = 0;
  /// Stage 2 on a patch from background(): SMT + post-processing (when the job makes quads),
  /// surface check, compaction, finish_patch_report. Never throws for a patch that could not
  /// be finished (Partial).
  virtual void quads(PatchWork& w) = 0;
  /// Whether stage 2 makes quads (else the job stops at the background triangles).
  [[nodiscard]] virtual bool makes_quads() const = 0;
  /// Patch i is cut into this many pieces (sub-patches), each taken through stages 1 and 2 on
  /// its own (on any rank), then stitched (stitch) on the rank that owns the patch. 1: whole.
  [[nodiscard]] virtual int pieces(std::size_t) const { return 1; }
  /// Piece k's expected quads (balances the ranks; default: an equal share of cost(i)).
  [[nodiscard]] virtual double piece_cost(std::size_t i, int) const { return cost(i) / pieces(i); }
  /// Stage 1 on piece k of patch i (pieces(i) > 1).
  [[nodiscard]] virtual PatchWork background_piece(std::size_t i, int) { return background(i); }
  /// Patch i's pieces after stage 2, in piece order, stitched into the patch's work (report
  /// finished as quads() finishes it).
  [[nodiscard]] virtual PatchWork stitch(std::size_t i, std::vector<PatchWork>& pieces);
  /// Whether more than one rank take the items by tickets (PipelineOptions::dynamic_dealing),
  /// else stage by stage as dealt by deal_patches.
  [[nodiscard]] virtual bool dynamic_dealing() const { return true; }
};

/// A CAD model's patches: curves + parity, then Gmsh's background triangles in the metric.
class ModelPatches final : public PatchSource {
 public:
  ModelPatches(const CadModel& model, const MetricField& metric, const PipelineOptions& opt)
      : model_(model), metric_(metric), opt_(opt) {}
  [[nodiscard]] std::vector<int> tags() const override;
  void prepare(StagesResult& out, const ProgressFn& say) override;
  [[nodiscard]] double cost(std::size_t i) const override { return cost_[i]; }
  [[nodiscard]] std::string first_stage() const override { return "background"; }
  [[nodiscard]] PatchWork background(std::size_t i) override;
  [[nodiscard]] ProgressEvent background_event(std::size_t i, const PatchReport& r) const override;
  void quads(PatchWork& w) override;
  [[nodiscard]] bool makes_quads() const override { return opt_.stage == Stage::Quads; }
  [[nodiscard]] int pieces(std::size_t i) const override {
    return i < sub_.size() ? static_cast<int>(sub_[i].pieces.size()) : 1;
  }
  [[nodiscard]] double piece_cost(std::size_t i, int k) const override {
    return pieces(i) > 1 ? sub_[i].piece_cost[static_cast<std::size_t>(k)] : cost_[i];
  }
  [[nodiscard]] PatchWork background_piece(std::size_t i, int k) override;
  [[nodiscard]] PatchWork stitch(std::size_t i, std::vector<PatchWork>& pieces) override;
  [[nodiscard]] bool dynamic_dealing() const override { return opt_.dynamic_dealing; }

 private:
  const CadModel& model_;
  const MetricField& metric_;
  const PipelineOptions& opt_;
  const CurveSet* curves_ = nullptr;  ///< prepare()'s, in the StagesResult
  std::vector<double> cost_;
  std::vector<SubPatches> sub_;  ///< per patch (prepare()'s): its pieces (one: whole)
};

/// Refuses a job larger than opt.max_quads (or half of the machine's memory at 1500 bytes a
/// quad) before anything is allocated, naming the metric and the estimate.
void check_job_size(const CadModel& model, const MetricField& metric, const PipelineOptions& opt);

/// The dealing of work items to ranks: largest expected cost first, each to the least loaded
/// rank (ties: item order, then the lower rank). Per item, its rank.
[[nodiscard]] std::vector<int> deal_patches(const std::vector<double>& cost, int n_ranks);

/// The writing ranks: patches in source order in contiguous runs, one run per rank, each
/// about an equal share of the expected quads (a patch goes to the rank its middle falls in),
/// so that lower ranks write the lower rows. Per patch, its rank; non-decreasing.
[[nodiscard]] std::vector<int> patch_writers(const std::vector<double>& expected_quads, int n_ranks);

/// The dynamic dealing on more than one rank, as a model (the pipeline takes tickets instead,
/// Team::tickets): items taken largest expected cost first, each by the rank that is free
/// first, when item k takes seconds[k] (ties: the lower rank). Per item, its rank.
[[nodiscard]] std::vector<int> deal_dynamically(const std::vector<double>& cost,
                                                const std::vector<double>& seconds, int n_ranks);

/// Runs the stages on every rank of `team` (each must call it): the source prepared (for a
/// model: the job size checked, the curves discretised, on every rank, identical), then the
/// work items (whole patches and sub-patches). On one rank (or without
/// PipelineOptions::dynamic_dealing) they are taken stage by stage as deal_patches deals
/// them. On more, they are dealt dynamically: each rank takes the next item (largest expected quad
/// count first) from shared tickets as soon as it is free, and makes its background and its
/// quads at once, so the ranks' loads follow the items' real cost; a whole patch stays on the
/// rank that made it, a cut patch is stitched by the rank deal_patches gives it (by the
/// patches' expected quads). The result does not depend on the dealing: each item is made on
/// its own, the pieces are stitched in piece order. A failure names the lowest failing item
/// (the same error on every rank, whatever rank met it). Every rank learns every patch's
/// report. `progress` is told on rank 0: its own items as they are done, the others' when
/// every rank is done; stage seconds are the slowest rank's sum over its items.
[[nodiscard]] StagesResult run_stages(PatchSource& source, const Team& team, const ProgressFn& progress = {});

/// run_stages on a model's patches (ModelPatches), then, while faces are invalid on the
/// surface (at most kMaxRefinedSpots) and opt.surface_refinements allows, the last repair:
/// the whole job again in a metric whose sizes are halved round each invalid face (a plateau
/// of two local sizes, graded to 1 at four, RefinedNear); a round is kept only when it leaves
/// fewer invalid faces and no more triangles, and then the result's metric is the refined one
/// and the report warns; a round not kept is still where the next one starts (its spots, its
/// invalid faces and its split curves). Deterministic and the same on every rank (the defects are gathered).
[[nodiscard]] StagesResult run_stages(const CadModel& model, const MetricField& metric,
                                      const PipelineOptions& opt, const Team& team,
                                      const ProgressFn& progress = {});

}  // namespace aniquad
