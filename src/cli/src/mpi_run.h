#pragma once
// `mpirun -np N vbi run SCENE --out DIR`: rank 0 loads the study, analyses every case
// (the modes go to the mode cache, which the other ranks read instead of recomputing),
// hands out (case, realisation) tasks one by one as ranks finish, solves tasks itself in
// a second thread, receives every result (vbi/simulation/task_io.h) and writes all the
// outputs, exactly as a serial run would. Built when CMake finds MPI (VBI_WITH_MPI).
#include <filesystem>
#include <memory>

#include "vbi/simulation/study.h"

namespace vbi::cli::mpi {

/// True when this process was started by an MPI launcher (mpirun, srun with PMIx).
bool launched_by_mpi();

/// MPI for the lifetime of the object (MPI_Init_thread ... MPI_Finalize).
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Rank 0: an executor for run_study that spreads the tasks over every rank.
  /// `cache_dir`: the mode cache the workers read (rank 0 has filled it by then).
  simulation::TaskExecutor master(const simulation::StudySpec& study,
                                  std::filesystem::path cache_dir);
  /// Rank 0: tells workers still waiting that there is nothing to do (after a failure
  /// before the tasks were handed out). Safe to call more than once.
  void release_workers();
  /// Ranks > 0: solves the tasks rank 0 sends until told to stop.
  void serve(const simulation::StudySpec& study, const simulation::StudyOptions& options);

 private:
  int rank_ = 0, size_ = 1;
  bool released_ = false;
};

}  // namespace vbi::cli::mpi
