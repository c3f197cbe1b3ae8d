#pragma once
// The EV cabin's plugins (issue 26, docs/cabin-ev.md): the `cabin-ev` transition (thermal network
// with the windscreen glass, leakage, coil, moisture, heater thermostat and heat-pump power), the
// `comfort-energy-fog` reward, the `psychrometric` sensor and the `ev-soak` start distribution.
#include <cstddef>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/cabin/signal_expression.hpp"
#include "mdp/models/equivalent_temperature.hpp"
#include "mdp/models/ev_cabin.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"

namespace mdp::cabin {

/// State variables and action dimensions the EV cabin reads, by their fixed names.
struct EvLayout {
  std::size_t t_c, t_m, t_g, w_c, t_amb, rh_amb, i_sol, n_occ;  ///< state
  std::size_t v_i, t_i, a_r, u_def, dehum;                      ///< action
  static EvLayout find(const BuildContext& ctx, const ConfigNode& node);
};

class EvCabinTransition final : public Transition {
 public:
  enum class Integrator { exact, rk4 };
  static constexpr double kHumidityScale = 1e-3;  ///< W_c is in g/kg in the state

  EvCabinTransition(const BuildContext& ctx, const ConfigNode& node);
  std::vector<std::string> info_names() const override {
    return {"Q_cs", "Q_cl", "Q_hh", "COP_h", "COP_c", "P_hvac", "P_def", "E"};
  }
  /// Only with a constant `speed:`; a speed signal needs step_with_signals (Problem::step).
  void step(std::span<const double> x, std::span<const double> action, std::span<double> x_next, std::span<double> info,
            Rng& rng) const override;
  void step_with_signals(std::span<const double> x, std::span<const double> action, std::span<const double> signals,
                         std::span<double> x_next, std::span<double> info, Rng& rng) const override;
  const models::EvCabinModel& model() const noexcept { return model_; }
  const EvLayout& layout() const noexcept { return at_; }
  /// The held inputs of a step (the speed given).
  models::EvCabinInput input(std::span<const double> x, std::span<const double> action, double speed) const noexcept;
  /// Upper bound of E (W) over the state box and the action set, behind the reward's worst().
  double max_energy() const noexcept { return e_max_; }
  /// The declared `glass_ambient_conductance` expression, or null (the film law of the speed).
  const SignalExpression* glass_expression() const noexcept { return glass_expr_.get(); }

 private:
  void advance(std::span<const double> x, std::span<const double> action, double speed, double glass_conductance,
               std::span<double> x_next, std::span<double> info) const noexcept;
  EvLayout at_;
  std::unique_ptr<SignalExpression> glass_expr_;  ///< before model_: its max fixes the phi1 degree
  // Before model_: make_model sets them, and a member declared later would be re-initialised after.
  std::size_t speed_signal_ = std::numeric_limits<std::size_t>::max();  ///< max: a constant speed
  double constant_speed_ = 0.0;
  models::EvCabinModel model_;
  Integrator integrator_ = Integrator::exact;
  int rk4_substeps_ = 20;
  double e_max_ = 0.0;
};

/// r = r_comfort + r_energy + r_fog on the end-of-step state (issue 26):
/// r_comfort = -penalty [T_e outside the band], r_energy = -E / w, r_fog = -clip((hi - M)/(hi - lo), 0, 1).
class ComfortEnergyFogReward final : public Reward {
 public:
  ComfortEnergyFogReward(const BuildContext& ctx, const ConfigNode& node);
  std::vector<std::string> term_names() const override { return {"comfort", "energy", "fog"}; }
  std::vector<std::string> info_names() const override {
    return {"T_e", "comfort", "fog_margin", "fogged", "fog_risk", "range_rate"};
  }
  double evaluate(std::span<const double> x, std::span<const double> action, std::span<const double> x_next,
                  std::span<const double> step_info, std::span<double> terms, std::span<double> info) const override;
  double worst() const override { return worst_; }

 private:
  std::size_t air_ = 0, radiant_ = 1, glass_ = 2, humidity_ = 3, flow_ = 0, energy_info_ = 0;
  models::EquivalentTemperatureModel et_;
  models::Psychrometrics psy_;
  double lo_ = 23, hi_ = 25, penalty_ = 1, weight_ = 10000, fog_lo_ = 2, fog_hi_ = 5, fog_penalty_ = 1;
  double humidity_scale_ = 1e-3, km_per_joule_ = 0, worst_ = 0;
};

/// fog_margin (T_g - T_dp(W)), relative_humidity (of the cabin air) or dew_point of the state.
class PsychrometricSensor final : public Sensor {
 public:
  enum class Quantity { fog_margin, relative_humidity, dew_point };
  PsychrometricSensor(const BuildContext& ctx, const ConfigNode& node);
  double read(std::span<const double> x, std::span<const double> last_action) const override;

 private:
  Quantity q_ = Quantity::fog_margin;
  std::size_t air_ = 0, glass_ = 0, humidity_ = 0;
  double humidity_scale_ = 1e-3;
  models::Psychrometrics psy_;
};

/// The EV cabin's soaked start: T_amb, I_sol uniform, RH_amb uniform over a range that depends on
/// T_amb, n_occ uniform over integers; T_c = T_m = T_amb + gain I_sol, T_g = T_amb, W_c = W_amb.
class EvSoakStart final : public StartDistribution {
 public:
  EvSoakStart(const BuildContext& ctx, const ConfigNode& node);
  void sample(Rng& rng, std::span<double> x) const override;

 private:
  std::size_t t_c_, t_m_, t_g_, w_c_, t_amb_, rh_amb_, i_sol_, n_occ_;
  double t_lo_ = -20, t_hi_ = 40, split_ = 15, i_lo_ = 0, i_hi_ = 800, gain_ = 0.02;
  double rh_cold_[2] = {0.5, 0.95}, rh_warm_[2] = {0.2, 0.7};
  std::int64_t occ_lo_ = 1, occ_hi_ = 4;
  double humidity_scale_ = 1e-3;
  models::Psychrometrics psy_;
};

void register_ev_plugins(Registry& r);

}  // namespace mdp::cabin
