#pragma once
// Writing a job's results: OUT.h5 + OUT.xdmf (collective) or OUT.msh (serial), then on
// rank 0 OUT.quality.json and, with --picture, OUT.png and the Fig. 23 histograms.
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include "fe_bridge/api/api.hpp"
#include "fe_bridge/driver/order2.hpp"

namespace aniquad {

/// Refuses an output before any work: a format its extension does not name (.h5 with its .xdmf,
/// or .msh), a folder that does not exist, a target that is one of the inputs (or whose .xdmf /
/// .quality.json / .png beside it is), or one that exists and is not a regular file (a device, a
/// directory). Throws std::invalid_argument naming the file.
void check_output_target(const std::string& output, const std::vector<std::string>& inputs);

/// The files a job writes (in the order written).
[[nodiscard]] std::vector<std::string> output_files(const MeshJob& job);

/// to_write[i] holds patch i's mesh on the rank writer[i] (empty elsewhere), face_sj[i] (when
/// face_sj has that entry and it has one value per face) its faces' scaled Jacobians on the
/// surface as the report measured them (else they are measured here); every rank of comm
/// calls it. `metric`: the one the meshes were made in (mm's, or the surface repair's
/// refinement of it). Throws on failure (the caller agrees on it collectively). With order 2,
/// returns (on every rank) the quads whose curved geometry is folded on the surface.
std::vector<CurvedDefect> write_outputs(const MeshJob& job, const ModelAndMetric& mm,
                                        const MetricField& metric, const CurveSet& curves,
                                        const MeshReport& report, const std::vector<Mesh>& to_write,
                                        const std::vector<int>& writer, MPI_Comm comm,
                                        const std::function<void(OutputMesh&)>& decorate = {},
                                        const std::vector<std::vector<double>>& face_sj = {});

}  // namespace aniquad
