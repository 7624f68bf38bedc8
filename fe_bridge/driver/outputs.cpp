#include "fe_bridge/driver/outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "fe_bridge/api/errors.hpp"
#include "fe_bridge/driver/assemble.hpp"
#include "fe_bridge/driver/mpi_util.hpp"
#include "fe_bridge/driver/staging.hpp"
#include "io/pictures.hpp"
#include "io/quality_report.hpp"
#include "io/read_mesh.hpp"
#include "io/write_h5.hpp"
#include "mesher/gmsh/msh_io.hpp"

namespace aniquad {
namespace {

std::string stem_of(const std::string& out) {
  const std::filesystem::path p(out);
  return (p.parent_path() / p.stem()).string();
}

/// A vector of trivially copyable values as bytes and back (for allgather_bytes).
template <class T>
std::vector<char> to_bytes(const std::vector<T>& v) {
  std::vector<char> b(v.size() * sizeof(T));
  if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}
template <class T>
std::vector<T> from_bytes(const std::vector<char>& b) {
  std::vector<T> v(b.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
  return v;
}

bool is_msh(const std::string& out) {
  return std::filesystem::path(out).extension() == ".msh";
}

std::map<std::string, std::string> provenance(const MeshJob& job, const ModelAndMetric& mm,
                                              const MetricField& metric) {
  std::map<std::string, std::string> a;
  a["program"] = version_string();
  a["input"] = job.case_name.empty() ? job.geometry : "case " + job.case_name;
  std::string params;
  for (const auto& [k, v] : mm.params) params += fmt::format("{}{}={}", params.empty() ? "" : " ", k, v);
  a["parameters"] = params;
  a["metric"] = metric.describe();
  a["stage"] = job.pipeline.stage == Stage::Quads ? "quads" : "background";
  a["base_selection"] = job.pipeline.smt.selection == BaseSelection::Level ? "level" : "h-value";
  if (!job.command_line.empty()) a["command_line"] = job.command_line;
  return a;
}

void write_report_and_pictures(const MeshJob& job, const MeshReport& report, OutputMesh local,
                               const std::vector<double>& lengths, const std::vector<double>& min_angles,
                               const std::vector<double>& max_angles, int n_ranks, const OutputStage& stage) {
  const std::string stem = stem_of(stage.path(job.output));
  const int size = n_ranks;
  std::vector<io::PatchQuality> pq;
  for (const PatchReport& p : report.patches) pq.push_back({p.patch, p.quality});
  io::write_quality_json(pq, stem + ".quality.json");
  if (!job.picture) return;
  // Under MPI rank 0 holds only its rows: it reads the file just written back.
  OutputMesh whole =
      size == 1 ? std::move(local) : io::read_h5_mesh(stage.path(job.output), {.watched = false});
  io::MeshPictureOptions po;
  po.title = (job.case_name.empty() ? job.geometry : job.case_name) +
             fmt::format(": {} quads, {} triangles", report.quality.n_quads, report.quality.n_triangles);
  io::draw_mesh_quality(whole, {}, stem + ".png", po);
  if (job.pipeline.stage == Stage::Quads) {
    io::draw_length_histogram(lengths, stem + ".lengths.png");
    io::draw_angle_histogram(min_angles, max_angles, stem + ".angles.png");
  }
}

}  // namespace

void check_output_target(const std::string& output, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(output).extension().string();
  if (ext != ".h5" && ext != ".msh")
    throw std::invalid_argument(output + ": unsupported output format '" + ext + "' (expected .h5 or .msh)");
  const fs::path folder = fs::path(output).parent_path();
  if (!folder.empty() && !fs::is_directory(folder))
    throw std::invalid_argument(output + ": the folder " + folder.string() + " does not exist");
  const std::string stem = stem_of(output);
  std::vector<std::string> targets{output, stem + ".quality.json", stem + ".png"};
  if (ext == ".h5") targets.insert(targets.end(), {stem + ".xdmf", stem + ".mesh.xdmf"});
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code ea, eb;
    const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
    return ea || eb ? fs::path(a).lexically_normal() == fs::path(b).lexically_normal() : ca == cb;
  };
  for (const std::string& t : targets) {
    for (const std::string& in : inputs)
      if (!in.empty() && same(t, in))
        throw std::invalid_argument(t + ": the output would overwrite the input " + in);
    std::error_code ec;
    const auto st = fs::status(t, ec);
    if (!ec && fs::exists(st) && !fs::is_regular_file(st))
      throw std::invalid_argument(t + ": exists and is not a regular file (an output replaces only files)");
  }
}

std::vector<std::string> output_files(const MeshJob& job) {
  std::vector<std::string> f{job.output};
  const std::string stem = stem_of(job.output);
  if (!is_msh(job.output)) f.insert(f.end(), {stem + ".xdmf", stem + ".mesh.xdmf"});
  f.push_back(stem + ".quality.json");
  if (job.picture) {
    f.push_back(stem + ".png");
    if (job.pipeline.stage == Stage::Quads) {
      f.push_back(stem + ".lengths.png");
      f.push_back(stem + ".angles.png");
    }
  }
  return f;
}

std::vector<CurvedDefect> write_outputs(const MeshJob& job, const ModelAndMetric& mm,
                                        const MetricField& metric, const CurveSet& curves,
                                        const MeshReport& report, const std::vector<Mesh>& to_write,
                                        const std::vector<int>& writer, MPI_Comm comm,
                                        const std::function<void(OutputMesh&)>& decorate,
                                        const std::vector<std::vector<double>>& face_sj) {
  const int rank = mpi_rank(comm);
  const int size = mpi_size(comm);
  if (is_msh(job.output) && size > 1)
    throw std::invalid_argument(job.output + ": .msh output is serial; use an .h5 output under MPI");
  const BoundaryNumbering numbering(mm.model, curves.curves);
  const bool order2 = job.pipeline.order == 2;
  // Offsets of this rank's rows: everything written by lower ranks comes first.
  std::int64_t surface_offset = first_surface_id(numbering, job.pipeline.order), quad_offset = 0,
               tri_offset = 0;
  std::vector<PatchOutput> outs;
  std::vector<double> lengths, min_angles, max_angles;
  QualityOptions qo;
  for (std::size_t i = 0; i < report.patches.size(); ++i) {
    const PatchReport& p = report.patches[i];
    if (writer[i] < rank) {
      surface_offset += p.n_surface_nodes + (order2 ? p.n_order2_nodes : 0);
      quad_offset += p.quality.n_quads;
      tri_offset += p.quality.n_triangles;
    } else if (writer[i] == rank) {
      outs.push_back({p.patch, mm.model.patch(p.patch).orientation, &to_write[i],
                      i < face_sj.size() ? &face_sj[i] : nullptr});
      if (job.picture) {
        const QualityReport q = measure_quality(to_write[i], qo);
        lengths.insert(lengths.end(), q.edge_lengths.begin(), q.edge_lengths.end());
        for (std::size_t f = 0; f < q.face_min_angle.size(); ++f) {
          if (!std::isfinite(q.face_aspect[f])) {  // quads only (triangles carry an aspect)
            min_angles.push_back(q.face_min_angle[f]);
            max_angles.push_back(q.face_max_angle[f]);
          }
        }
      }
    }
  }
  OutputMesh local;
  std::vector<CurvedDefect> curved;
  // Order 2's curve edges to straighten: every rank's, so every rank straightens the same.
  const auto unite = [&](const std::vector<std::size_t>& want) {
    std::vector<std::size_t> all;
    for (const std::vector<char>& b : allgather_bytes(comm, to_bytes(want))) {
      const std::vector<std::size_t> theirs = from_bytes<std::size_t>(b);
      all.insert(all.end(), theirs.begin(), theirs.end());
    }
    return all;
  };
  collective(comm, [&] {
    local = assemble_model(outs, numbering, &metric, surface_offset, rank == 0, job.pipeline.order, mm.model,
                           unite, curved);
    local.quad_offset = quad_offset;
    local.triangle_offset = tri_offset;
    local.edge_offset = rank == 0 ? 0 : static_cast<std::int64_t>(numbering.edges().size());
    local.attributes = provenance(job, mm, metric);
    local.names = mm.model.names;
    if (decorate) decorate(local);
  });
  // Every file into the stage; into place together once all are complete.
  OutputStage stage(output_files(job), comm);
  stage.write([&] {
    if (is_msh(job.output)) {
      write_msh(local, stage.path(job.output));
    } else {
      io::write_h5(local, stage.path(job.output), comm);
    }
  });
  // The report and the pictures come from rank 0.
  lengths = gather_doubles(comm, lengths);
  min_angles = gather_doubles(comm, min_angles);
  max_angles = gather_doubles(comm, max_angles);
  stage.write([&] {
    if (rank == 0)
      write_report_and_pictures(job, report, std::move(local), lengths, min_angles, max_angles, size, stage);
  });
  stage.commit();
  // Every rank learns every rank's curved defects (the report and the exit code are everyone's).
  std::vector<CurvedDefect> all;
  if (!order2) return all;
  std::vector<double> mine;
  for (const CurvedDefect& d : curved)
    mine.insert(mine.end(), {static_cast<double>(d.patch), static_cast<double>(d.quad), d.at.x(), d.at.y(),
                             d.at.z(), d.jacobian, d.straightened ? 1.0 : 0.0});
  for (const std::vector<char>& bytes : allgather_bytes(comm, to_bytes(mine))) {
    const std::vector<double> v = from_bytes<double>(bytes);
    for (std::size_t i = 0; i + 6 < v.size(); i += 7)
      all.push_back({static_cast<int>(v[i]), static_cast<std::int64_t>(v[i + 1]),
                     Vec3(v[i + 2], v[i + 3], v[i + 4]), v[i + 5], v[i + 6] != 0.0});
  }
  return all;
}

}  // namespace aniquad
