// MPI task distribution (sweeps, the learner tuning's trials): a request/answer protocol on
// MPI_COMM_WORLD. Worker -> 0 (TAG_ASK): int64 finished task index (-1 on the first ask), one
// status byte (0 ok, 1 error), then the finished task's result text (or the error message).
// 0 -> worker (TAG_GIVE): int64 next job index, or -1: stop. Rank 0 answers from its main
// thread (the only thread that calls MPI: MPI_THREAD_FUNNELED) and runs jobs in a helper thread.
#include "mpi_runner.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/progress.hpp"

#ifdef MDP_HAVE_MPI
// The C API only: without these mpi.h pulls in OpenMPI's (removed from MPI-3) C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace mdp::app::mpi {

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef MDP_HAVE_MPI

namespace {

constexpr int TAG_ASK = 1, TAG_GIVE = 2;

bool mpi_up() {
  int up = 0, down = 0;
  MPI_Initialized(&up);
  MPI_Finalized(&down);
  return up && !down;
}

// The result rank 0 keeps, from a job's done.json (the same fields run_job reads back).
JobResult result_from_done(const Job& job, const std::string& text) {
  auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("figures"))
    throw Error(fmt::format("{}: the job's done.json from its rank is not valid", job.dir.string()));
  JobResult r;
  r.point_label = job.point_label;
  r.settings = job.settings;
  r.seed_index = job.seed_index;
  r.seed = job.seed;
  r.dir = job.dir;
  r.figures = j["figures"];
  r.train_seconds = j.value("train_seconds", 0.0);
  r.env_steps = j.value("env_steps", 0L);
  return r;
}

// Runs task i here; returns (ok, its result text or the error message).
std::pair<bool, std::string> run_here(const Task& task, std::size_t i) {
  try {
    return {true, task(i)};
  } catch (const std::exception& e) {
    return {false, e.what()};
  }
}

void worker(std::size_t count, const Task& task) {
  std::int64_t finished = -1;
  std::pair<bool, std::string> outcome{true, {}};
  for (;;) {
    std::string msg(sizeof(std::int64_t) + 1, '\0');
    std::memcpy(msg.data(), &finished, sizeof finished);
    msg[sizeof finished] = outcome.first ? 0 : 1;
    msg += outcome.second;
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_BYTE, 0, TAG_ASK, MPI_COMM_WORLD);
    std::int64_t next = -1;
    MPI_Recv(&next, 1, MPI_INT64_T, 0, TAG_GIVE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (next < 0 || next >= static_cast<std::int64_t>(count)) return;
    outcome = run_here(task, static_cast<std::size_t>(next));
    finished = next;
  }
}

std::vector<std::string> coordinator(std::size_t count, const Task& task, const TaskProgress& p) {
  std::vector<std::string> results(count);
  std::mutex mu;  // guards next, finished, error and the bar
  std::size_t next = 0, finished = 0;
  std::string error;
  Progress bar(p.title, static_cast<long>(count), p.show);
  const std::string status = fmt::format("{} {} on {} ranks", count, p.unit, size());
  auto take = [&]() -> std::int64_t {
    std::lock_guard lock(mu);
    if (!error.empty() || next >= count) return -1;
    return static_cast<std::int64_t>(next++);
  };
  auto record = [&](std::size_t i, bool ok, const std::string& text, int from) {
    std::lock_guard lock(mu);
    if (ok)
      results[i] = text;
    else if (error.empty())
      error = fmt::format("rank {}: {}", from, text);
    bar.update(static_cast<long>(++finished), status);
  };
  // Rank 0 works too: one task at a time, like every other rank.
  std::thread local([&] {
    for (std::int64_t i; (i = take()) >= 0;) {
      auto [ok, text] = run_here(task, static_cast<std::size_t>(i));
      record(static_cast<std::size_t>(i), ok, text, 0);
    }
  });
  int active = size() - 1;
  std::string buf;
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_ASK, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {  // poll gently: a blocking receive would spin a core that a job could use
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    int n = 0;
    MPI_Get_count(&st, MPI_BYTE, &n);
    buf.assign(static_cast<std::size_t>(n), '\0');
    MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, TAG_ASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::int64_t done = -1;
    if (buf.size() > sizeof done) {
      std::memcpy(&done, buf.data(), sizeof done);
      if (done >= 0 && done < static_cast<std::int64_t>(count))
        record(static_cast<std::size_t>(done), buf[sizeof done] == 0, buf.substr(sizeof done + 1), st.MPI_SOURCE);
    }
    const std::int64_t give = take();
    MPI_Send(&give, 1, MPI_INT64_T, st.MPI_SOURCE, TAG_GIVE, MPI_COMM_WORLD);
    if (give < 0) --active;
  }
  local.join();
  bar.finish();
  if (!error.empty()) throw Error(error);
  return results;
}

/// Rank 0's texts to every rank, in order (each as its length, then its bytes).
void broadcast(std::vector<std::string>& texts) {
  std::string packed;
  if (rank() == 0)
    for (const auto& t : texts) {
      const auto n = static_cast<std::uint64_t>(t.size());
      packed.append(reinterpret_cast<const char*>(&n), sizeof n).append(t);
    }
  auto size = static_cast<std::uint64_t>(packed.size());
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  packed.resize(size);
  MPI_Bcast(packed.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD);
  texts.assign(texts.size(), {});
  std::size_t at = 0;
  for (auto& t : texts) {
    std::uint64_t n = 0;
    std::memcpy(&n, packed.data() + at, sizeof n);
    t = packed.substr(at + sizeof n, n);
    at += sizeof n + n;
  }
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpirun()) return;  // a plain run never touches MPI
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
}

Session::~Session() {
  if (initialised_ && mpi_up()) MPI_Finalize();
}

void Session::abort(int code) {
  if (initialised_ && mpi_up()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

int rank() {
  if (!mpi_up()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  if (!mpi_up()) return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

std::vector<std::string> run_tasks(std::size_t count, const Task& task, const TaskProgress& progress) {
  if (rank() == 0) return coordinator(count, task, progress);
  worker(count, task);
  return {};
}

std::vector<std::string> run_tasks_everywhere(std::size_t count, const Task& task, const TaskProgress& progress) {
  std::string error;
  std::vector<std::string> texts(count);
  try {
    if (auto r = run_tasks(count, task, progress); rank() == 0) texts = std::move(r);
  } catch (const std::exception& e) {
    error = e.what();  // (rank 0 only: the others learn of it below and stop with it)
  }
  std::vector<std::string> status{error};
  broadcast(status);
  if (!status.front().empty()) throw Error(status.front());
  broadcast(texts);
  return texts;
}

std::vector<JobResult> run_jobs(Context& ctx, const SweepSpec& spec, const std::vector<Job>& jobs) {
  const Task task = [&](std::size_t i) {
    try {
      run_job(ctx, spec, jobs[i], 1);
      return read_file(jobs[i].dir / "done.json");
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}: {}", jobs[i].dir.string(), e.what()));
    }
  };
  const auto texts = run_tasks(jobs.size(), task, {"sweep", "jobs", spec.progress});
  std::vector<JobResult> results;
  for (std::size_t i = 0; i < texts.size(); ++i) results.push_back(result_from_done(jobs[i], texts[i]));
  return results;
}

#else  // built without MPI

Session::Session(int&, char**&) {
  const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!n) n = std::getenv("PMI_SIZE");
  if (n && std::atoi(n) > 1) {
    // N copies of a one-process sweep would race on the same folders.
    std::fprintf(stderr, "error: this mdp was built without MPI (MDP_MPI off); run it without mpirun\n");
    std::exit(2);
  }
}
Session::~Session() = default;
void Session::abort(int code) { std::exit(code); }
int rank() { return 0; }
int size() { return 1; }
std::vector<JobResult> run_jobs(Context&, const SweepSpec&, const std::vector<Job>&) {
  throw Error("this mdp was built without MPI");
}
std::vector<std::string> run_tasks(std::size_t, const Task&, const TaskProgress&) {
  throw Error("this mdp was built without MPI");
}
std::vector<std::string> run_tasks_everywhere(std::size_t, const Task&, const TaskProgress&) {
  throw Error("this mdp was built without MPI");
}

#endif

}  // namespace mdp::app::mpi
