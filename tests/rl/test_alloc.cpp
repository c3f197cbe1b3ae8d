// No allocation per learning step: a counting global operator new around whole training episodes.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "common.hpp"
#include "mdp/rl/td_learner.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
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

namespace mdp::rl {
namespace {

// Allocations during 5 training episodes of `l`, after one warm-up episode.
template <class Learner>
long allocations_in_episodes(const Problem& p, Learner& l, double epsilon) {
  Rng starts(1), rng(2);
  Episode ep = p.make_episode(3);
  std::vector<double> x0(p.state_space().size());
  p.sample_start(starts, x0);
  l.run_episode(ep, x0, epsilon, rng);  // warm-up
  allocations = 0;
  counting = true;
  for (int k = 0; k < 5; ++k) {
    p.sample_start(starts, x0);
    l.run_episode(ep, x0, epsilon, rng);
  }
  counting = false;
  return allocations.load();
}

long allocations_in_episodes(const Problem& p, TdAlgorithm a, double epsilon) {
  const auto cfg = test::solver_config(p);
  TdLearner l(p, TileCoder(cfg.tiles, p.state_space(), p.actions()), cfg.settings, a);
  return allocations_in_episodes(p, l, epsilon);
}

TEST(NoAllocation, MountainCarEpisodes) {
  auto p = test::mountain_car();
  EXPECT_EQ(allocations_in_episodes(*p, TdAlgorithm::sarsa, 0.0), 0);
  EXPECT_EQ(allocations_in_episodes(*p, TdAlgorithm::sarsa, 0.2), 0);
}

TEST(NoAllocation, CabinEpisodes) {
  auto p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", test::registry());
  EXPECT_EQ(allocations_in_episodes(*p, TdAlgorithm::sarsa, 0.16), 0);
}

TEST(NoAllocation, OtherLearnersMountainCarAndCabin) {
  auto mc = test::mountain_car();
  auto cabin = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", test::registry());
  for (auto a : {TdAlgorithm::q_lambda, TdAlgorithm::expected_sarsa, TdAlgorithm::true_online_sarsa}) {
    EXPECT_EQ(allocations_in_episodes(*mc, a, 0.2), 0) << algorithm_name(a);
    EXPECT_EQ(allocations_in_episodes(*cabin, a, 0.16), 0) << algorithm_name(a);
  }
}

}  // namespace
}  // namespace mdp::rl
