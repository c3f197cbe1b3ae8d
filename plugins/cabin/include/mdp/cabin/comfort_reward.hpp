#pragma once
// The `comfort-energy` reward (paper, "Reward function"): R = R_C - E/w.
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "mdp/box_bounds.hpp"
#include "mdp/models/equivalent_temperature.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"

namespace mdp::cabin {

class ComfortEnergyReward final : public Reward, public BoxReward {
 public:
  struct Zone {
    std::string name;
    std::size_t air = 0, radiant = 1, flow = 0;  ///< state, state, action indices
    /// The flow dimension's listed values and their T_e flow terms (computed once, not per step).
    std::vector<double> flows;
    std::vector<models::EquivalentTemperatureModel::FlowTerm> terms;
  };
  static constexpr std::size_t kMaxZones = 16;  ///< stack buffers of the allocation-free step
  ComfortEnergyReward(const BuildContext& ctx, const ConfigNode& node);

  std::vector<std::string> term_names() const override { return {"comfort", "energy"}; }
  std::vector<std::string> info_names() const override { return info_names_; }
  double evaluate(std::span<const double> x, std::span<const double> action, std::span<const double> x_next,
                  std::span<const double> step_info, std::span<double> terms, std::span<double> info) const override;
  double worst() const override { return worst_; }
  /// evaluate() in two halves, so a planner can resolve the action once (CabinPlanningStep):
  /// the T_e flow term of a zone's flow (the listed values' looked up), and the reward from each
  /// zone's term and the fan flows' sum (what evaluate() takes from the action).
  models::EquivalentTemperatureModel::FlowTerm zone_term(const Zone& zone, double flow) const noexcept;
  double score(const models::EquivalentTemperatureModel::FlowTerm* flow_terms, double fan,
               std::span<const double> x_next, std::span<const double> step_info, std::span<double> terms,
               std::span<double> info) const noexcept;
  /// The fan flows' sum (l/s) of an action, what the fan power is charged on.
  double fan_flow(std::span<const double> action) const noexcept;
  const std::vector<Zone>& zones() const { return zones_; }
  double max_energy() const { return e_max_; }  ///< E_max (W) behind worst()
  /// Over a box of end-of-step states: no discomfort penalty only where some action's T_e range
  /// over the box (T_e is affine in air and radiant temperature for a given flow, so its range
  /// is spanned by the corners) meets the band; energy at least the action's fan power.
  double max_over_box(std::span<const double> lo, std::span<const double> hi) const override;

 private:
  std::vector<Zone> zones_;
  std::vector<std::size_t> hvac_info_;  ///< transition info indices summed as |Q_h|
  std::vector<std::size_t> fan_dims_;   ///< action dims (l/s) charged fan power
  models::EquivalentTemperatureModel et_;
  double lo_ = 23, hi_ = 25, penalty_ = 1, weight_ = 30000, fan_w_ = 2, e_max_ = 0, worst_ = 0;
  std::vector<std::string> info_names_;
  /// Per distinct action as the box bound sees it: each zone's flow, then the fan flows' sum.
  std::vector<double> box_actions_;
  void prepare_boxes(const ActionSet& actions);
  bool comfort_possible(const Zone& zone, double flow, std::span<const double> lo, std::span<const double> hi) const;
};

// Inline, so a planner's fused step (CabinPlanningStep) compiles it into its own loop.
inline double ComfortEnergyReward::score(const models::EquivalentTemperatureModel::FlowTerm* flow_terms, double fan,
                                         std::span<const double> x_next, std::span<const double> step_info,
                                         std::span<double> terms, std::span<double> info) const noexcept {
  const std::size_t nz = zones_.size();
  double comfort = 0.0, discomfort = 0.0;
  for (std::size_t z = 0; z < nz; ++z) {
    const Zone& zone = zones_[z];
    const double te = et_(x_next[zone.air], x_next[zone.radiant], flow_terms[z]);
    info[z] = te;
    const bool ok = te >= lo_ && te <= hi_;
    comfort += ok ? 1.0 : 0.0;
    discomfort += ok ? 0.0 : (te < lo_ ? lo_ - te : te - hi_);
  }
  const double inv = 1.0 / static_cast<double>(nz);
  comfort *= inv;
  discomfort *= inv;
  double hvac = 0.0;
  for (auto i : hvac_info_) hvac += std::fabs(step_info[i]);
  const double energy = hvac + fan_w_ * fan;
  terms[0] = -penalty_ * (1.0 - comfort);
  terms[1] = -energy / weight_;
  info[nz] = energy;
  info[nz + 1] = hvac;
  info[nz + 2] = comfort;
  info[nz + 3] = discomfort;
  return terms[0] + terms[1];
}

}  // namespace mdp::cabin
