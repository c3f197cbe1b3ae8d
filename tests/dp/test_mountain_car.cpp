// Terminal states: on Mountain Car (reach the goal, -1 per step) the DP policy reaches the goal from
// every start and at least as fast as the classic energy-pumping rule (push along the velocity).
#include <gtest/gtest.h>

#include "mdp/dp/oracle.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/plugins/all.hpp"

namespace mdp::dp {
namespace {

class Pump final : public Controller {
 public:
  std::size_t act(const Observation& obs) override { return obs.state[1] >= 0 ? 2 : 0; }  // throttle +1 / -1
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Pump>(); }
};

TEST(MountainCar, ReachesTheGoalAtLeastAsFastAsEnergyPumping) {
  Registry registry;
  register_all_plugins(registry);
  auto p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml", registry,
                         {parse_override("horizon=400")});
  DpOptions o;
  o.grid = {{"position", 101}, {"velocity", 101}};
  o.hold = 1;
  const auto r = solve_optimal(*p, o, 2);
  const auto pump = evaluate(*p, Pump(), "pump", p->test_scenarios(), 2);
  for (std::size_t i = 0; i < p->test_scenarios().size(); ++i) {
    const auto& f = r.rollout.scenarios[i].values;
    EXPECT_LT(f[r.rollout.index("steps")], 400) << "start " << i;  // terminated: reached the goal
    EXPECT_LE(f[r.rollout.index("steps")], pump.scenarios[i].values[pump.index("steps")]) << "start " << i;
  }
  // Seen: rollout -101.1 steps, grid -102.9 (the estimate is pessimistic, as interpolation smears the goal edge).
  const double ret = r.rollout.at("return").mean, grid = aggregate(r.grid_value).mean;
  EXPECT_NEAR(grid, ret, 0.05 * std::abs(ret));
  EXPECT_GT(ret, -130.0);
}

}  // namespace
}  // namespace mdp::dp
