#pragma once
// A persistent pool of worker threads for the vector environment: one batch step wakes the
// workers once (no thread creation per step). Work is split into contiguous chunks handed out by an
// atomic counter; every index's result depends only on the index, so results do not depend on
// the thread count.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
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
  void work();
  void worker_loop();

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  std::atomic<std::size_t> generation_{0};  ///< written under mu_; read by spinning workers too
  std::atomic<int> busy_{0};
  std::atomic<bool> stop_{false};
  // The current job.
  const std::function<void(std::size_t, std::size_t)>* fn_ = nullptr;
  std::size_t n_ = 0, chunk_ = 1;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
};

}  // namespace mdp::python
