#pragma once
// The `comfort-energy` reward (paper, "Reward function"): R = R_C - E/w.
#include <cstddef>
#include <string>
#include <vector>

#include "mdp/models/equivalent_temperature.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"

namespace mdp::cabin {

class ComfortEnergyReward final : public Reward {
 public:
  struct Zone {
    std::string name;
    std::size_t air = 0, radiant = 1, flow = 0;  ///< state, state, action indices
  };
  ComfortEnergyReward(const BuildContext& ctx, const ConfigNode& node);

  std::vector<std::string> term_names() const override { return {"comfort", "energy"}; }
  std::vector<std::string> info_names() const override { return info_names_; }
  double evaluate(std::span<const double> x, std::span<const double> action, std::span<const double> x_next,
                  std::span<const double> step_info, std::span<double> terms, std::span<double> info) const override;
  double worst() const override { return worst_; }
  double max_energy() const { return e_max_; }  ///< E_max (W) behind worst()

 private:
  std::vector<Zone> zones_;
  std::vector<std::size_t> hvac_info_;  ///< transition info indices summed as |Q_h|
  std::vector<std::size_t> fan_dims_;   ///< action dims (l/s) charged fan power
  models::EquivalentTemperatureModel et_;
  double lo_ = 23, hi_ = 25, penalty_ = 1, weight_ = 30000, fan_w_ = 2, e_max_ = 0, worst_ = 0;
  std::vector<std::string> info_names_;
};

}  // namespace mdp::cabin
