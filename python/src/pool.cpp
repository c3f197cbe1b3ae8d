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

namespace {
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
// A step of a 1024-env batch takes ~100 us: a worker that has just finished spins this long for
// the next one before it sleeps (tens of microseconds), so back-to-back steps never pay a wake-up.
constexpr int kSpin = 4000;
}  // namespace

void Pool::worker_loop() {
  std::size_t seen = 0;
  for (;;) {
    for (int k = 0; k < kSpin && generation_.load(std::memory_order_acquire) == seen && !stop_.load(); ++k) relax();
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock lock(mu_);
      wake_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
    }
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    work();
    if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard lock(mu_);
      done_.notify_one();
    }
  }
}

void Pool::run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn) {
  if (n == 0) return;
  if (workers_.empty() || n < 2 * min_chunk) {
    fn(0, n);
    return;
  }
  const std::size_t parts = static_cast<std::size_t>(threads()) * 4;
  {
    std::lock_guard lock(mu_);
    fn_ = &fn;
    n_ = n;
    chunk_ = std::max(min_chunk, (n + parts - 1) / parts);
    next_ = 0;
    failed_ = false;
    error_ = nullptr;
    busy_ = static_cast<int>(workers_.size());
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  work();
  for (int k = 0; k < kSpin && busy_.load(std::memory_order_acquire) != 0; ++k) relax();
  std::unique_lock lock(mu_);
  done_.wait(lock, [&] { return busy_.load() == 0; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace mdp::python
