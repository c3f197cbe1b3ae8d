// Mountain Car (Sutton & Barto, Reinforcement Learning, 2nd ed., Example 10.1):
//   v' = clip(v + 0.001 a - 0.0025 cos(3 x), -0.07, 0.07),  x' = clip(x + v', -1.2, 0.5),
//   v' = 0 when x' hits the left bound; reward -1 per step; terminal when x' reaches 0.5.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mdp/classic/register.hpp"
#include "mdp/registry.hpp"

namespace mdp::classic {
namespace {

class MountainCar final : public Transition {
 public:
  MountainCar(const BuildContext& ctx, const ConfigNode& n) {
    x_ = ctx.state.index(n.string("position", "position"));
    v_ = ctx.state.index(n.string("velocity", "velocity"));
    a_ = ctx.actions.dim_index(n.string("throttle", "throttle"));
    force_ = n.number("force", 0.001, Range::positive());
    gravity_ = n.number("gravity", 0.0025, Range::at_least(0));
    goal_ = n.number("goal", 0.5);
    xmin_ = ctx.state[x_].min;
    xmax_ = ctx.state[x_].max;
    vmin_ = ctx.state[v_].min;
    vmax_ = ctx.state[v_].max;
    if (goal_ > xmax_) n.fail("goal", fmt::format("goal {} is beyond the position bound {}", goal_, xmax_));
  }
  void step(std::span<const double> s, std::span<const double> a, std::span<double> out, std::span<double>,
            Rng&) const override {
    double v = std::clamp(s[v_] + force_ * a[a_] - gravity_ * std::cos(3.0 * s[x_]), vmin_, vmax_);
    double x = std::clamp(s[x_] + v, xmin_, xmax_);
    if (x <= xmin_) v = 0.0;
    std::copy(s.begin(), s.end(), out.begin());
    out[x_] = x;
    out[v_] = v;
  }
  bool is_terminal(std::span<const double> s) const override { return s[x_] >= goal_; }

 private:
  std::size_t x_ = 0, v_ = 1, a_ = 0;
  double force_ = 0.001, gravity_ = 0.0025, goal_ = 0.5, xmin_ = -1.2, xmax_ = 0.5, vmin_ = -0.07, vmax_ = 0.07;
};

/// A fixed reward per step (Mountain Car's -1).
class StepCost final : public Reward {
 public:
  explicit StepCost(const ConfigNode& n) : cost_(n.number("per_step", -1.0)) {}
  std::vector<std::string> term_names() const override { return {"step"}; }
  double evaluate(std::span<const double>, std::span<const double>, std::span<const double>, std::span<const double>,
                  std::span<double> terms, std::span<double>) const override {
    terms[0] = cost_;
    return cost_;
  }
  double worst() const override { return cost_; }

 private:
  double cost_;
};

}  // namespace

void register_energy_pumping(Registry& r);  // (energy_pumping.cpp)

void register_plugins(Registry& r) {
  register_energy_pumping(r);
  r.add_transition("mountain-car", "Sutton & Barto Example 10.1 dynamics",
                   [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<MountainCar>(c, n); });
  r.add_reward("step-cost", "a constant reward per step (per_step, default -1)",
               [](const BuildContext&, const ConfigNode& n) { return std::make_unique<StepCost>(n); });
}

}  // namespace mdp::classic
