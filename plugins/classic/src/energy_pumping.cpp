// An energy-pumping law for Mountain Car: push the way the car moves, so every swing adds energy,
// with a phase term that switches the push earlier or later along the valley:
//   throttle = max if v + gain (x - centre) >= 0, else min.
// gain 0 is pure pumping (push along the velocity); the gain is the parameter `mdp tune` (and
// compare's tuning) moves. Reads the state directly (a textbook problem: fully observed).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "mdp/classic/register.hpp"
#include "mdp/param_config.hpp"
#include "mdp/problem.hpp"

namespace mdp::classic {
namespace {

class EnergyPumping final : public Controller {
 public:
  EnergyPumping(const Problem& p, const ConfigNode& n) : actions_(&p.actions()) {
    x_ = p.state_space().index(n.string("position", "position"));
    v_ = p.state_space().index(n.string("velocity", "velocity"));
    a_ = p.actions().dim_index(n.string("throttle", "throttle"));
    centre_ = n.number("centre", -std::numbers::pi / 6);  // the valley floor of height sin(3x)
    gain_ = declare_param(
        params_, n,
        {"gain", 0.01, -0.05, 0.05, false, "phase term: velocity units per unit of position from the centre"});
    const auto& values = p.actions().dim(a_).values;
    push_ = *std::max_element(values.begin(), values.end());
    pull_ = *std::min_element(values.begin(), values.end());
    chosen_.assign(p.actions().dim_count(), 0.0);
  }

  std::size_t act(const Observation& o) override {
    std::copy(o.last_action.begin(), o.last_action.end(), chosen_.begin());  // (other dimensions held)
    const double s = o.state[v_] + params_.value(gain_) * (o.state[x_] - centre_);
    chosen_[a_] = s >= 0 ? push_ : pull_;
    return actions_->nearest(chosen_);
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<EnergyPumping>(*this); }
  ParameterSet parameters() const override { return params_; }
  void set_parameters(std::span<const double> values) override {
    for (std::size_t i = 0; i < params_.size(); ++i) params_[i].value = params_[i].admit(values[i]);
  }

 private:
  const ActionSet* actions_;
  std::size_t x_ = 0, v_ = 1, a_ = 0, gain_ = 0;
  double centre_ = 0, push_ = 1, pull_ = -1;
  ParameterSet params_;
  std::vector<double> chosen_;  ///< the action's values (sized once: act allocates nothing)
};

}  // namespace

void register_energy_pumping(Registry& r) {
  r.add_controller("energy-pumping",
                   "Mountain Car: full throttle along v + gain (x - centre), so each swing adds energy (tunable gain)",
                   [](const Problem& p, const ConfigNode& n) { return std::make_unique<EnergyPumping>(p, n); });
}

}  // namespace mdp::classic
