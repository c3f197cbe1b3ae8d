// The DP policy on the paper's cabin (coarse grid, short horizon): it beats constant actions and
// a greedy one-step controller that knows the model, and is deterministic for any thread count.
#include <gtest/gtest.h>

#include <limits>

#include "mdp/controller_spec.hpp"
#include "mdp/dp/oracle.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"

namespace mdp::dp {
namespace {

/// Picks the action with the best immediate reward, simulating each one step in the exact model.
class Greedy final : public Controller {
 public:
  explicit Greedy(const Problem& p) : p_(&p), ep_(p.make_episode()) {}
  std::size_t act(const Observation& obs) override {
    if (!p_->state_space().contains(obs.state)) return 0;
    double best = -std::numeric_limits<double>::infinity();
    std::size_t best_a = 0;
    for (std::size_t a = 0; a < p_->actions().size(); ++a) {
      p_->reset(ep_, obs.state);
      const double r = p_->step(ep_, a).reward;
      if (r > best) {
        best = r;
        best_a = a;
      }
    }
    return best_a;
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Greedy>(*p_); }

 private:
  const Problem* p_;
  Episode ep_;
};

struct Cabin : ::testing::Test {
  Registry registry;
  std::shared_ptr<const Problem> p;
  std::vector<std::vector<double>> S;
  void SetUp() override {
    register_all_plugins(registry);
    p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry,
                      {parse_override("horizon=60")});
    S.assign(p->test_scenarios().begin(), p->test_scenarios().begin() + 8);
  }
  DpOptions options() const {
    DpOptions o;
    o.grid = {{"T_c", 26}, {"T_m", 26}};
    o.hold = 5;
    return o;
  }
  double mean_reward(const Controller& c) const { return evaluate(*p, c, "c", S, 2).at("mean_reward").mean; }
};

TEST_F(Cabin, BeatsConstantAndGreedyControllers) {
  const auto r = solve_optimal(*p, options(), S, 2);
  const double dp = r.rollout.at("mean_reward").mean;
  const double greedy = mean_reward(Greedy(*p));
  const double idle = mean_reward(ConstantController(p->initial_action_index()));
  const double full_cool = mean_reward(*make_controller(*p, "constant:v_i=100,T_i=7,A_r=1").controller);
  // Seen: dp -0.444, estimate -0.464, greedy -0.744, idle -1.000, full cooling -1.043.
  SCOPED_TRACE(::testing::Message() << "dp " << dp << " greedy " << greedy << " idle " << idle << " cool "
                                    << full_cool);
  EXPECT_GT(dp, idle + 0.05);
  EXPECT_GT(dp, full_cool + 0.05);
  EXPECT_GE(dp, greedy);
  // The grid's estimate is close to what its policy achieves.
  EXPECT_NEAR(r.grid_estimate_mean.mean, dp, 0.05);
  // No policy beats 0 (no discomfort and no energy) nor loses more than the worst reward.
  EXPECT_LE(dp, 0.0);
  EXPECT_GE(dp, p->reward().worst());
}

TEST_F(Cabin, DeterministicForAnyThreadCount) {
  auto o = options();
  const auto one = solve_optimal(*p, o, S, 1), two = solve_optimal(*p, o, S, 2);
  EXPECT_EQ(one.grid_value, two.grid_value);
  for (std::size_t i = 0; i < S.size(); ++i)
    EXPECT_EQ(one.rollout.scenarios[i].values, two.rollout.scenarios[i].values);
}

}  // namespace
}  // namespace mdp::dp
