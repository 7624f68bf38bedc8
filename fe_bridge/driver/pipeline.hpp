#pragma once
// The pipeline, once: curves + parity → background triangles → SMT + post-processing → the
// surface check, over the patches dealt to the ranks of a Team. mesh_quads (serial, in
// memory) runs it on a SerialTeam and assembles the result; run_mesh (MPI, files) runs it on
// an MpiTeam (mpi_util.hpp) and writes the result collectively. convert_triangles (given
// triangles) shares the patch stages (patch_work.hpp) and the reports (report_util.hpp).
#include <functional>
#include <string>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/patch_work.hpp"

namespace aniquad {

/// The ranks a job runs on, as the pipeline sees them: one (SerialTeam) or an MPI
/// communicator's (MpiTeam). No MPI type crosses this seam.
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
};

/// What the stages leave on a rank.
struct StagesResult {
  CurveSet curves;
  std::vector<int> owner;       ///< per patch (model order): the rank that meshed it
  std::vector<PatchWork> mine;  ///< this rank's patches (model order), compacted
  MeshReport report;            ///< every patch's report (model order), status, stage seconds
};

/// Refuses a job larger than opt.max_quads (or half of the machine's memory at 1500 bytes a
/// quad) before anything is allocated, naming the metric and the estimate.
void check_job_size(const CadModel& model, const MetricField& metric, const PipelineOptions& opt);

/// Runs the stages on every rank of `team` (each must call it): the job size checked, the
/// curves discretised (on every rank, identical), the patches dealt by expected quad count
/// (largest first, to the least loaded rank; the result does not depend on the dealing), each
/// rank's patches meshed stage by stage; every rank learns every patch's report. `progress`
/// is told on rank 0: its own patches as they are done, the others' when the stage is done
/// everywhere; stage seconds are the slowest rank's.
[[nodiscard]] StagesResult run_stages(const CadModel& model, const MetricField& metric,
                                      const PipelineOptions& opt, const Team& team,
                                      const ProgressFn& progress = {});

}  // namespace aniquad
