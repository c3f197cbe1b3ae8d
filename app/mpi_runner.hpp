#pragma once
// MPI scale-out of sweeps (docs/mpi.md). Under `mpirun -np N` (N > 1) rank 0 hands out job
// indices on request, every rank (rank 0 too, in a helper thread) runs one job at a time, and
// rank 0 gathers each job's done.json and writes the sweep's outputs. Without mpirun MPI is never
// initialised. Built without MPI (MDP_MPI off) the same functions exist and report one process.
#include <functional>
#include <string>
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

/// One unit of distributed work: its result as text (thrown errors end every rank's work).
using Task = std::function<std::string(std::size_t)>;
struct TaskProgress {
  std::string title = "tasks", unit = "tasks";
  bool show = true;  ///< (rank 0 only shows it)
};
/// Runs task(i), i in [0, count), over all ranks, each rank one task at a time (rank 0 too, in a
/// helper thread). Rank 0 returns the results in index order; other ranks return an empty vector.
/// Every rank must call it with the same count. Throws (on rank 0) the first task error.
std::vector<std::string> run_tasks(std::size_t count, const Task& task, const TaskProgress& progress);
/// The same, then rank 0's results (or its error, thrown everywhere) broadcast to every rank.
std::vector<std::string> run_tasks_everywhere(std::size_t count, const Task& task, const TaskProgress& progress);

/// Runs the jobs over all ranks. Rank 0 returns every result in job order; other ranks return
/// an empty vector. Every rank must call it with the same jobs. Throws (on rank 0) the first
/// job error after all ranks have stopped.
std::vector<JobResult> run_jobs(Context& ctx, const SweepSpec& spec, const std::vector<Job>& jobs);

}  // namespace mdp::app::mpi
