#pragma once
// A job's outputs are all-or-nothing: they are written into a hidden folder beside their
// targets and moved into place together once every one of them is complete.
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace aniquad {

/// Stages the files of one job. Until commit() no existing output changes: an exception (the
/// destructor), SIGINT, SIGTERM or SIGHUP remove the folder and everything in it; the signal
/// then goes to the handler that was there before (by default it ends the process, and the
/// exit status says which), and a signal the process ignores (nohup) stays ignored. commit() removes the old
/// XDMF sidecars first, then renames the HDF5 / .msh file and the report and pictures, the
/// XDMF last: a reader that opens the .xdmf sees the old pair or the new pair, never a new .h5
/// under an old .xdmf (killed with -9 in between, there is no .xdmf until the next run).
///
/// Every target is in one folder (they share the output's stem); the stage is
/// "<folder>/.<stem>.aniquad-<pid>", on the same file system, so the renames cannot fail for
/// space. Collective over `comm`: rank 0 makes, moves and removes the folder, every rank
/// learns its name (all ranks write the HDF5 file into it).
class OutputStage {
 public:
  /// `targets`: the files the job may write (extra sidecars that appear in the folder, such as
  /// OUT.background.xdmf, move with them). Throws std::runtime_error when the folder cannot be
  /// made (rank 0's message on every rank).
  OutputStage(const std::vector<std::string>& targets, MPI_Comm comm);
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;
  ~OutputStage();

  /// Where to write `target`: the file of the same name in the stage folder.
  [[nodiscard]] std::string path(const std::string& target) const;

  /// Runs f() (the writers), on every rank through collective(): an error names the target,
  /// not the staged file ("out/x.h5: …", not "out/.x.aniquad-42/x.h5: …").
  void write(const std::function<void()>& f) const;

  /// Moves every staged file into place (rank 0), then every rank returns. Throws on a
  /// failed rename, naming the file (what was moved before stays moved).
  void commit();

 private:
  std::string dir_;  ///< the stage folder
  std::string target_dir_;
  std::vector<std::string> targets_;
  MPI_Comm comm_;
  bool root_ = false, committed_ = false;
};

}  // namespace aniquad
