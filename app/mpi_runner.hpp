#pragma once
// MPI scale-out of sweeps (docs/mpi.md). Under `mpirun -np N` (N > 1) rank 0 hands out job
// indices on request, every rank (rank 0 too, in a helper thread) runs one job at a time, and
// rank 0 gathers each job's done.json and writes the sweep's outputs. Without mpirun MPI is never
// initialised. Built without MPI (MDP_MPI off) the same functions exist and report one process.
#include <vector>

#include "sweep.hpp"

namespace mdp::app::mpi {

/// True when an MPI launcher started this process (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK set).
bool launched_by_mpirun();

/// Initialises MPI once for the process when launched by mpirun (and finalises it on scope exit).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  /// Ends every rank at once (a failed rank must not leave the others waiting for it).
  [[noreturn]] void abort(int code);

 private:
  bool initialised_ = false;
};

/// This process's rank and the number of ranks (0 and 1 when MPI is not initialised).
int rank();
int size();
/// More than one rank: sweeps are distributed, other subcommands refuse to run.
inline bool distributed() { return size() > 1; }

/// Runs the jobs over all ranks. Rank 0 returns every result in job order; other ranks return
/// an empty vector. Every rank must call it with the same jobs. Throws (on rank 0) the first
/// job error after all ranks have stopped.
std::vector<JobResult> run_jobs(Context& ctx, const SweepSpec& spec, const std::vector<Job>& jobs);

}  // namespace mdp::app::mpi
