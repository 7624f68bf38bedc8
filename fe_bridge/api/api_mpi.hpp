#pragma once
// The MPI half of aniquad's public C++ API (api.hpp): a whole job, files included, run on
// every rank of a communicator. Kept apart so that api.hpp needs no MPI headers.
#include <mpi.h>

#include <functional>

#include "fe_bridge/api/api.hpp"

namespace aniquad {

/// Runs a job on every rank of `comm` (patches and pieces taken by the ranks as they are free,
/// largest expected quads first, or dealt beforehand: PipelineOptions::dynamic_dealing; output
/// written collectively); the same files whatever the number of ranks and the dealing. Every rank must call
/// it; every rank returns the same report, or every rank throws the same error. `progress` is
/// called on rank 0 only: its own patches as they are done, the other ranks' patches when the
/// stage is done everywhere.
[[nodiscard]] MeshReport run_mesh(const MeshJob& job, MPI_Comm comm, const ProgressFn& progress = {});

/// The same on a model already loaded (every rank holds the same mm). `decorate`, when given,
/// is applied to each rank's rows before they are written (e.g. fields transferred from a
/// prior mesh onto the new nodes).
[[nodiscard]] MeshReport run_mesh(const MeshJob& job, const ModelAndMetric& mm, MPI_Comm comm,
                                  const ProgressFn& progress = {},
                                  const std::function<void(OutputMesh&)>& decorate = {});

}  // namespace aniquad
