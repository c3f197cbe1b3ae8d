// The hot path allocates nothing: Transition::step and Problem::step under a counting allocator.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "cabin_fixture.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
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

using namespace cabin_test;

TEST(HotPath, SteppingAllocatesNothing) {
  for (const char* f : {"cabin/paper.yaml", "cabin/two-zone.yaml"}) {
    for (const char* integ : {"exact", "rk4"}) {
      auto P = load(example(f), {std::string("transition.integrator=") + integ});
      auto ep = P->make_episode(3);
      P->reset(ep, P->test_scenarios()[0]);
      std::vector<double> x = P->test_scenarios()[0], xn(x.size()), info(P->info_names().size());
      mdp::Rng rng(5);
      const long before = g_allocations.load();
      for (int t = 0; t < 1000; ++t) {
        const auto a = static_cast<std::size_t>(rng.below(P->actions().size()));
        P->transition().step(x, P->actions().values(a), xn, info, rng);
        const auto o = P->step(ep, a);
        if (o.truncated) P->reset(ep, P->test_scenarios()[1]);
        P->observe(ep);
      }
      EXPECT_EQ(g_allocations.load() - before, 0) << f << " " << integ;
    }
  }
}
