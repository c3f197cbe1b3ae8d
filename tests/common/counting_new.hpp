#pragma once
// A counting global operator new for allocation tests ("the hot path allocates nothing"). It
// replaces the program's operator new, so include it in exactly one source file of a test binary.
#include <atomic>
#include <cstdlib>
#include <new>

namespace mdp::test {
/// Every allocation since the program started (compare two readings around the code under test).
inline std::atomic<long> allocation_counter{0};
inline long allocation_count() { return allocation_counter.load(); }
}  // namespace mdp::test

void* operator new(std::size_t n) {
  mdp::test::allocation_counter.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// Our operator new above allocates with malloc, so free is the matching release; GCC cannot see
// through the replacement and warns (-Wmismatched-new-delete) when it inlines a delete.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
