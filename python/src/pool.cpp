#include "pool.hpp"

#include "mdp/parallel.hpp"

namespace mdp::python {

Pool::Pool(int threads) {
  if (threads <= 0) threads = hardware_threads();
  for (int w = 1; w < threads; ++w) workers_.emplace_back([this] { worker_loop(); });
}

Pool::~Pool() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void Pool::work() {
  for (;;) {
    if (failed_.load(std::memory_order_relaxed)) return;
    const std::size_t begin = next_.fetch_add(chunk_);
    if (begin >= n_) return;
    try {
      (*fn_)(begin, std::min(n_, begin + chunk_));
    } catch (...) {
      std::lock_guard lock(mu_);
      if (!error_) error_ = std::current_exception();
      failed_ = true;
    }
  }
}

void Pool::worker_loop() {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mu_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    work();
    {
      std::lock_guard lock(mu_);
      if (--busy_ == 0) done_.notify_one();
    }
  }
}

void Pool::run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn) {
  if (n == 0) return;
  if (workers_.empty() || n < 2) {
    fn(0, n);
    return;
  }
  const std::size_t parts = static_cast<std::size_t>(threads()) * 4;
  {
    std::lock_guard lock(mu_);
    fn_ = &fn;
    n_ = n;
    chunk_ = std::max<std::size_t>(1, (n + parts - 1) / parts);
    next_ = 0;
    failed_ = false;
    error_ = nullptr;
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  work();
  std::unique_lock lock(mu_);
  done_.wait(lock, [&] { return busy_ == 0; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace mdp::python
