// The cabin's fused planning step: the thermal network's step and the comfort-energy reward with
// every action resolved once, at build (ThermalNetworkTransition::drive and
// ComfortEnergyReward::zone_term), then the very same halves Problem::step runs (advance, score).
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "mdp/cabin/comfort_reward.hpp"
#include "mdp/cabin/thermal_transition.hpp"
#include "mdp/error.hpp"

namespace mdp::cabin {
namespace {

using FlowTerm = models::EquivalentTemperatureModel::FlowTerm;

class CabinPlanningStep final : public PlanningStep {
 public:
  CabinPlanningStep(const ThermalNetworkTransition& transition, const ComfortEnergyReward& reward,
                    const ActionSet& actions, const OutOfBoundsRule& rule)
      : transition_(transition),
        reward_(reward),
        oob_dims_(rule.dims.begin(), rule.dims.end()),
        penalty_(rule.penalty),
        zones_(reward.zones().size()),
        info_count_(transition.info_names().size()) {
    for (auto i : oob_dims_) {
      lo_.push_back(rule.state[i].min);
      hi_.push_back(rule.state[i].max);
    }
    for (std::size_t a = 0; a < actions.size(); ++a) {
      const auto v = actions.values(a);
      drives_.push_back(transition.drive(v));
      for (const auto& z : reward.zones()) flow_terms_.push_back(reward.zone_term(z, v[z.flow]));
      fans_.push_back(reward.fan_flow(v));
    }
  }

  double step(std::span<double> x, std::size_t a, bool& absorbed) const override { return advance(x, a, absorbed); }

  void hold(std::span<double> x, std::size_t a, int n, double gamma, std::span<const double> to_go, double floor,
            HoldRun& run) const override {
    hold_steps([this](std::span<double> s, std::size_t b, bool& abs) { return advance(s, b, abs); }, x, a, n, gamma,
               to_go, floor, run);
  }

 private:
  double advance(std::span<double> x, std::size_t a, bool& absorbed) const {
    double info[ThermalNetworkTransition::kMaxPorts + 1], terms[2];
    double reward_info[ComfortEnergyReward::kMaxZones + 4];
    transition_.advance(drives_[a], x, x, std::span<double>(info, info_count_));
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i])) non_finite("state", x[i]);
    for (std::size_t i = 0; i < info_count_; ++i)
      if (!std::isfinite(info[i])) non_finite("heat-pump power", info[i]);
    for (std::size_t k = 0; k < oob_dims_.size(); ++k) {
      const double v = x[oob_dims_[k]];
      if (v < lo_[k] || v > hi_[k]) {
        absorbed = true;
        return penalty_;
      }
    }
    const double r = reward_.score(flow_terms_.data() + a * zones_, fans_[a], x,
                                   std::span<const double>(info, info_count_), terms, reward_info);
    if (!std::isfinite(r)) non_finite("reward", r);
    return r;
  }

  [[noreturn]] static void non_finite(const char* what, double v) {
    throw NumericError(fmt::format("planning step: {} became {} — non-finite values are never used", what, v));
  }

  const ThermalNetworkTransition& transition_;
  const ComfortEnergyReward& reward_;
  std::vector<std::size_t> oob_dims_;
  std::vector<double> lo_, hi_;
  double penalty_;
  std::size_t zones_, info_count_;
  std::vector<ThermalNetworkTransition::Drive> drives_;  ///< per action index
  std::vector<FlowTerm> flow_terms_;                     ///< per action index, one per zone
  std::vector<double> fans_;                             ///< per action index: the fan flows' sum
};

}  // namespace

std::unique_ptr<PlanningStep> ThermalNetworkTransition::planning_step(const Reward& reward, const ActionSet& actions,
                                                                      const OutOfBoundsRule& rule) const {
  const auto* comfort = dynamic_cast<const ComfortEnergyReward*>(&reward);
  if (!comfort) return nullptr;
  return std::make_unique<CabinPlanningStep>(*this, *comfort, actions, rule);
}

}  // namespace mdp::cabin
