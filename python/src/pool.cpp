#include "pool.hpp"

#include <algorithm>

#include "mdp/parallel.hpp"

namespace mdp::python {
namespace {

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
// A step of a 1024-env batch takes ~100 us: a worker that has just finished spins this long for
// the next one before it sleeps (tens of microseconds), so back-to-back steps rarely pay a wake-up.
constexpr int kSpin = 4000;

}  // namespace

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

bool Pool::claim(std::uint64_t gen, std::size_t& chunk, std::size_t& count) {
  std::uint64_t cur = cursor_.load(std::memory_order_acquire);
  for (;;) {
    if ((cur >> kGenShift) != (gen & ((std::uint64_t{1} << 24) - 1))) return false;
    if ((cur & kField) >= ((cur >> kCountShift) & kField)) return false;
    if (cursor_.compare_exchange_weak(cur, cur + 1, std::memory_order_acq_rel)) {
      chunk = static_cast<std::size_t>(cur & kField);
      count = static_cast<std::size_t>((cur >> kCountShift) & kField);
      return true;
    }
  }
}

void Pool::work(std::uint64_t gen) {
  std::size_t c = 0, count = 0;
  while (claim(gen, c, count)) {
    if (!failed_.load(std::memory_order_relaxed)) {
      try {
        (*fn_)(c * chunk_, std::min(n_, (c + 1) * chunk_));
      } catch (...) {
        std::lock_guard lock(mu_);
        if (!error_) error_ = std::current_exception();
        failed_ = true;
      }
    }
    if (completed_.fetch_add(1, std::memory_order_acq_rel) + 1 == count) {
      std::lock_guard lock(mu_);
      done_.notify_one();
    }
  }
}

void Pool::worker_loop() {
  std::uint64_t seen = 0;
  for (;;) {
    for (int k = 0; k < kSpin && generation_.load(std::memory_order_acquire) == seen && !stop_.load(); ++k) relax();
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock lock(mu_);
      wake_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
    }
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    work(seen);
  }
}

void Pool::run(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn) {
  if (n == 0) return;
  if (workers_.empty() || n < 2 * min_chunk) {
    fn(0, n);
    return;
  }
  const std::size_t parts = static_cast<std::size_t>(threads()) * 4;
  std::uint64_t gen = 0;
  {
    std::lock_guard lock(mu_);
    fn_ = &fn;
    n_ = n;
    chunk_ = std::max({min_chunk, (n + parts - 1) / parts, (n + kField - 1) / kField});
    chunks_ = (n + chunk_ - 1) / chunk_;
    completed_ = 0;
    failed_ = false;
    error_ = nullptr;
    gen = generation_.load() + 1;
    const std::uint64_t g24 = gen & ((std::uint64_t{1} << 24) - 1);
    cursor_.store((g24 << kGenShift) | (static_cast<std::uint64_t>(chunks_) << kCountShift), std::memory_order_release);
    generation_.store(gen, std::memory_order_release);
  }
  wake_.notify_all();
  work(gen);
  for (int k = 0; k < kSpin && completed_.load(std::memory_order_acquire) != chunks_; ++k) relax();
  std::unique_lock lock(mu_);
  done_.wait(lock, [&] { return completed_.load() == chunks_; });
  fn_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

}  // namespace mdp::python
