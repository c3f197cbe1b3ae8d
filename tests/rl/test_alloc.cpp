// No allocation per learning step: a counting global operator new around whole training episodes.
#include <gtest/gtest.h>

#include "../common/counting_new.hpp"
#include "common.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/td_learner.hpp"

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
  const long before = mdp::test::allocation_count();
  for (int k = 0; k < 5; ++k) {
    p.sample_start(starts, x0);
    l.run_episode(ep, x0, epsilon, rng);
  }
  return mdp::test::allocation_count() - before;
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

TEST(NoAllocation, DerivedFeaturesAndGroupScales) {
  // The cabin with a derived feature, a sensor feature (the et sensor, read every step) and a group
  // with alpha_scale: features are computed into the learner's buffer, nothing is allocated.
  auto p = Problem::load_string(
      [] {
        std::string t = read_file(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml");
        // Without the solver's search space (`tune:`, over the file's own tiles): the group added below comes first.
        if (const auto a = t.find("\n  tune:\n"); a != std::string::npos) {
          auto e = a + 9;
          while (t.compare(e, 4, "    ") == 0) e = t.find('\n', e) + 1;
          t.erase(a + 1, e - a - 1);
        }
        const std::string own = "  features:\n    et: {sensor: et}\n  tiles:\n";  // (the file's: replaced)
        t.replace(t.find(own), own.size(),
                  "  features:\n    dT: {expr: \"T_c - T_m\"}\n    et: {sensor: et}\n  tiles:\n"
                  "    - {tilings: 4, alpha_scale: 0.5, variables: {dT: {min: -20, max: 20, intervals: 8}, "
                  "et: {min: 0, max: 50, intervals: 10}, T_i: {intervals: 3}}}\n");
        return t;
      }(),
      "paper.yaml", test::registry(), {}, std::string(MDP_SOURCE_DIR) + "/examples/cabin");
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  for (auto a : {TdAlgorithm::sarsa, TdAlgorithm::true_online_sarsa}) {
    TdLearner l(*p, cfg.coder(*p), cfg.settings, a, cfg.features);
    EXPECT_EQ(allocations_in_episodes(*p, l, 0.16), 0) << algorithm_name(a);
  }
}

TEST(NoAllocation, TileMemoryGroups) {
  // An index table of 50 rows for 648 cells: insertions, then the full table's hashed rows.
  auto p =
      test::mountain_car({"solver.tiles=[{tilings: 8, memory: 150, variables: {position: {intervals: 8}, "
                          "velocity: {intervals: 8}, throttle: {intervals: 2}}}]"});
  const auto solver = p->make_solver();
  const auto& cfg = dynamic_cast<const TdSolver&>(*solver).config();
  for (auto a : {TdAlgorithm::sarsa, TdAlgorithm::true_online_sarsa}) {
    TdLearner l(*p, cfg.coder(*p), cfg.settings, a);
    EXPECT_EQ(allocations_in_episodes(*p, l, 0.2), 0) << algorithm_name(a);
    EXPECT_GT(l.memory().counts().at(0).collisions, 0u);
  }
}

}  // namespace
}  // namespace mdp::rl
