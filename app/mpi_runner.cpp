// MPI task distribution (sweeps, the learner tuning's trials, compare's pool): a request/answer
// protocol on MPI_COMM_WORLD. Each rank runs one or more lanes, each asking for one task at a time.
// Worker -> 0 (TAG_ASK): int64 finished task index (-1: none), int32 the rank's lane count, one
// status byte (0 ok, 1 error), then the finished task's result text (or the error message).
// 0 -> worker (TAG_GIVE): int64 next task index, -1: stop (the lane ends), or -2: wait (every task
// left waits for a running one; ask again). Rank 0 answers from its main thread and each worker
// rank talks from its main thread (the only threads that call MPI: MPI_THREAD_FUNNELED); the
// lanes are helper threads.
#include "mpi_runner.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "mdp/io.hpp"
#include "mdp/progress.hpp"
#include "sweep.hpp"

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
  r.diverged = j.value("diverged", false);  // (as run_job reads it back: a diverged job has no figures)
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

// Rank 0's answers besides a task index.
constexpr std::int64_t STOP = -1;  // nothing left to hand out: the asking lane ends
constexpr std::int64_t WAIT = -2;  // tasks remain but wait for others: ask again soon

// Waits for a message without spinning a core (a blocking receive busy-polls in OpenMPI, and a
// rank may wait long: while rank 0 evaluates, or for a task's dependencies).
void gentle_wait(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Every rank's MPI_Barrier, waited for gently.
void barrier() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  gentle_wait(request);
}

// A worker rank's lanes share its one MPI thread (MPI_THREAD_FUNNELED): each lane hands its ask to
// the main thread, which sends it and passes the answer back; one ask in flight at a time.
class Pump {
 public:
  explicit Pump(int lanes) : alive_(lanes) {}
  std::int64_t exchange(std::string ask) {  // (a lane)
    std::lock_guard turn(turn_);
    std::unique_lock lock(mu_);
    ask_ = std::move(ask);
    asked_ = true;
    cv_.notify_all();
    cv_.wait(lock, [&] { return answered_; });
    answered_ = false;
    return answer_;
  }
  void lane_done() {
    std::lock_guard lock(mu_);
    --alive_;
    cv_.notify_all();
  }
  void serve() {  // (the main thread) until every lane has ended
    for (std::unique_lock lock(mu_);;) {
      cv_.wait(lock, [&] { return asked_ || alive_ == 0; });
      if (!asked_) return;
      asked_ = false;
      const std::string ask = std::move(ask_);
      lock.unlock();
      MPI_Send(ask.data(), static_cast<int>(ask.size()), MPI_BYTE, 0, TAG_ASK, MPI_COMM_WORLD);
      std::int64_t give = STOP;
      MPI_Request request;
      MPI_Irecv(&give, 1, MPI_INT64_T, 0, TAG_GIVE, MPI_COMM_WORLD, &request);
      gentle_wait(request);
      lock.lock();
      answer_ = give;
      answered_ = true;
      cv_.notify_all();
    }
  }

 private:
  std::mutex turn_, mu_;
  std::condition_variable cv_;
  std::string ask_;
  std::int64_t answer_ = STOP;
  bool asked_ = false, answered_ = false;
  int alive_;
};

// An ask: the finished task's index (-1: none), this rank's lane count, its status byte, its text.
std::string ask_message(std::int64_t finished, std::int32_t lanes, const std::pair<bool, std::string>& outcome) {
  std::string msg(sizeof finished + sizeof lanes + 1, '\0');
  std::memcpy(msg.data(), &finished, sizeof finished);
  std::memcpy(msg.data() + sizeof finished, &lanes, sizeof lanes);
  msg[sizeof finished + sizeof lanes] = outcome.first ? 0 : 1;
  return msg += outcome.second;
}

void worker(std::size_t count, const Task& task, int lanes) {
  Pump pump(lanes);
  const auto lane = [&] {
    std::int64_t finished = -1;
    std::pair<bool, std::string> outcome{true, {}};
    for (;;) {
      const std::int64_t next = pump.exchange(ask_message(finished, lanes, outcome));
      finished = -1;
      outcome = {true, {}};
      if (next == WAIT) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      if (next < 0 || next >= static_cast<std::int64_t>(count)) break;
      outcome = run_here(task, static_cast<std::size_t>(next));
      finished = next;
    }
    pump.lane_done();
  };
  std::vector<std::thread> threads;
  for (int k = 0; k < lanes; ++k) threads.emplace_back(lane);
  pump.serve();
  for (auto& t : threads) t.join();
}

// Rank 0's book of the tasks: which have started and finished, the results, the first error.
class Ledger {
 public:
  Ledger(std::size_t count, const TaskGraph& graph, const TaskProgress& p)
      : graph_(graph),
        started_(count, 0),
        finished_(count, 0),
        results_(count),
        bar_(p.title, static_cast<long>(count), p.show),
        status_(fmt::format("{} {} on {} ranks", count, p.unit, size())) {}
  /// The first task, in index order, whose dependencies have finished: its index, or WAIT or STOP.
  std::int64_t take() {
    std::lock_guard lock(mu_);
    return take_locked();
  }
  /// take(), but waiting here while the answer would be WAIT (rank 0's own lanes).
  std::int64_t take_waiting() {
    std::unique_lock lock(mu_);
    std::int64_t i;
    while ((i = take_locked()) == WAIT) changed_.wait(lock);
    return i;
  }
  void record(std::size_t i, bool ok, const std::string& text, int from) {
    std::lock_guard lock(mu_);
    if (ok)
      results_[i] = text;
    else if (error_.empty())
      error_ = fmt::format("rank {}: {}", from, text);
    finished_[i] = 1;
    bar_.update(static_cast<long>(++done_), status_);
    changed_.notify_all();
  }
  std::vector<std::string> finish() {
    bar_.finish();
    if (!error_.empty()) throw Error(error_);
    return std::move(results_);
  }

 private:
  std::int64_t take_locked() {
    if (!error_.empty()) return STOP;
    bool pending = false;
    for (std::size_t i = 0; i < started_.size(); ++i) {
      if (started_[i]) continue;
      pending = true;
      if (ready(i)) return started_[i] = 1, static_cast<std::int64_t>(i);
    }
    return pending ? WAIT : STOP;
  }
  bool ready(std::size_t i) const {
    if (i >= graph_.after.size()) return true;
    for (std::size_t d : graph_.after[i])
      if (!finished_[d]) return false;
    return true;
  }
  const TaskGraph& graph_;
  std::mutex mu_;
  std::condition_variable changed_;
  std::vector<char> started_, finished_;
  std::vector<std::string> results_;
  std::string error_;
  std::size_t done_ = 0;
  Progress bar_;
  std::string status_;
};

std::vector<std::string> coordinator(std::size_t count, const Task& task, const TaskGraph& graph,
                                     const TaskProgress& p) {
  Ledger book(count, graph, p);
  // Rank 0 works too: its lanes, like every other rank's.
  std::vector<std::thread> local;
  for (int k = 0; k < std::max(1, graph.lanes); ++k)
    local.emplace_back([&] {
      for (std::int64_t i; (i = book.take_waiting()) >= 0;) {
        auto [ok, text] = run_here(task, static_cast<std::size_t>(i));
        book.record(static_cast<std::size_t>(i), ok, text, 0);
      }
    });
  // Each other rank's lanes still asking (-1: not heard from yet; its asks say how many it runs).
  std::vector<long> lanes(static_cast<std::size_t>(size()), -1);
  lanes[0] = 0;
  const auto asking = [&] { return std::any_of(lanes.begin(), lanes.end(), [](long n) { return n != 0; }); };
  std::string buf;
  while (asking()) {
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
    std::int32_t its_lanes = 1;
    constexpr std::size_t head = sizeof done + sizeof its_lanes + 1;
    if (buf.size() >= head) {
      std::memcpy(&done, buf.data(), sizeof done);
      std::memcpy(&its_lanes, buf.data() + sizeof done, sizeof its_lanes);
      if (done >= 0 && done < static_cast<std::int64_t>(count))
        book.record(static_cast<std::size_t>(done), buf[head - 1] == 0, buf.substr(head), st.MPI_SOURCE);
    }
    auto& left = lanes[static_cast<std::size_t>(st.MPI_SOURCE)];
    if (left < 0) left = std::max<std::int32_t>(1, its_lanes);
    const std::int64_t give = book.take();
    MPI_Send(&give, 1, MPI_INT64_T, st.MPI_SOURCE, TAG_GIVE, MPI_COMM_WORLD);
    if (give == STOP && left > 0) --left;
  }
  for (auto& t : local) t.join();
  barrier();  // (the ranks that stopped first are waiting there: see run_task_graph)
  return book.finish();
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

std::vector<std::string> run_task_graph(std::size_t count, const Task& task, const TaskGraph& graph,
                                        const TaskProgress& progress) {
  if (rank() == 0) return coordinator(count, task, graph, progress);
  worker(count, task, std::max(1, graph.lanes));
  // A rank whose lanes stopped waits here until rank 0 has heard the last lane of every rank: its
  // next asks (for the next distributed step) must not reach this step's coordinator.
  barrier();
  return {};
}

std::vector<std::string> run_tasks(std::size_t count, const Task& task, const TaskProgress& progress) {
  return run_task_graph(count, task, {}, progress);
}

void wait_for_all() {
  if (mpi_up()) barrier();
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
std::vector<std::string> run_task_graph(std::size_t, const Task&, const TaskGraph&, const TaskProgress&) {
  throw Error("this mdp was built without MPI");
}
void wait_for_all() {}
std::vector<std::string> run_tasks_everywhere(std::size_t, const Task&, const TaskProgress&) {
  throw Error("this mdp was built without MPI");
}

#endif

}  // namespace mdp::app::mpi
