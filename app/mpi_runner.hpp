#pragma once
// MPI scale-out of sweeps, learner tunings and compares (docs/mpi.md). Under `mpirun -np N` (N > 1)
// rank 0 hands out task indices on request, every rank (rank 0 too, in helper threads) runs its
// tasks, and rank 0 gathers their results and writes the outputs. Without mpirun MPI is never
// initialised. Built without MPI (MDP_MPI off) the same functions exist and report one process.
#include <functional>
#include <string>
#include <vector>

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
/// More than one rank: sweeps, learner tunings and compares are distributed, other subcommands refuse to run.
inline bool distributed() { return size() > 1; }

/// One unit of distributed work: its result as text (thrown errors end every rank's work).
using Task = std::function<std::string(std::size_t)>;
struct TaskProgress {
  std::string title = "tasks", unit = "tasks";
  bool show = true;  ///< (rank 0 only shows it)
};
/// Which tasks wait for which, and how many tasks this rank runs at once (its lanes).
struct TaskGraph {
  std::vector<std::vector<std::size_t>> after;  ///< per task, the tasks that must finish first (none: empty)
  int lanes = 1;
};
/// Runs task(i), i in [0, count), over all ranks: each lane (every rank runs graph.lanes, rank 0
/// too, in helper threads) asks rank 0 for the first task, in index order, whose `after` tasks have
/// finished. Rank 0 returns the results in index order; other ranks return an empty vector. Every
/// rank must call it with the same count and `after`. Throws (on rank 0) the first task error.
std::vector<std::string> run_task_graph(std::size_t count, const Task& task, const TaskGraph& graph,
                                        const TaskProgress& progress);
/// Runs task(i), i in [0, count), over all ranks, each rank one task at a time (rank 0 too, in a
/// helper thread). Rank 0 returns the results in index order; other ranks return an empty vector.
/// Every rank must call it with the same count. Throws (on rank 0) the first task error.
std::vector<std::string> run_tasks(std::size_t count, const Task& task, const TaskProgress& progress);
/// The same, then rank 0's results (or its error, thrown everywhere) broadcast to every rank.
std::vector<std::string> run_tasks_everywhere(std::size_t count, const Task& task, const TaskProgress& progress);

/// Returns once every rank has called it; waits without spinning a core (a no-op without MPI).
void wait_for_all();

}  // namespace mdp::app::mpi
