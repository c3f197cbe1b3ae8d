#pragma once
// A persistent pool of worker threads for the vector environment: one batch step wakes the
// workers once (no thread creation per step). Work is split into contiguous chunks claimed from an
// atomic cursor; every index's result depends only on the index, so results do not depend on the
// thread count. The caller works too and waits only for chunks that were claimed, never for a
// worker that the OS has not scheduled yet (on a loaded machine it would wait a time slice).
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mdp::python {

class Pool {
 public:
  /// `threads` <= 0: all cores. The calling thread is one of the workers.
  explicit Pool(int threads);
  ~Pool();
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Fewest indices a chunk has: smaller batches run on the calling thread alone (waking a worker
  /// costs more than stepping a few dozen cabins).
  static constexpr std::size_t min_chunk = 64;
  /// Calls fn(begin, end) over [0, n) in chunks on every worker; rethrows the first exception.
  void run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn);

 private:
  // cursor_: job generation (bits 40..63), chunk count (20..39), next chunk (0..19).
  static constexpr int kCountShift = 20, kGenShift = 40;
  static constexpr std::uint64_t kField = (std::uint64_t{1} << 20) - 1;
  /// Claims the next chunk of job `gen`; `count` is that job's chunk count (read from the cursor).
  bool claim(std::uint64_t gen, std::size_t& chunk, std::size_t& count);
  void work(std::uint64_t gen);
  void worker_loop();

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  std::atomic<std::uint64_t> generation_{0};  ///< bumped per job (under mu_), read by spinning workers
  std::atomic<std::uint64_t> cursor_{0};
  std::atomic<std::size_t> completed_{0};  ///< chunks finished in the current job
  std::atomic<bool> stop_{false};
  // The current job: written before its generation is published, stable until every chunk is done.
  const std::function<void(std::size_t, std::size_t)>* fn_ = nullptr;
  std::size_t n_ = 0, chunk_ = 1, chunks_ = 0;
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
};

}  // namespace mdp::python
