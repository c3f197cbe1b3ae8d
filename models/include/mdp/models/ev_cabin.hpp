#pragma once
/// @file
/// The EV cabin of issue 26 (docs/cabin-ev.md): the paper's air/mass network plus a windscreen
/// glass node whose outside conductance depends on the vehicle speed, fresh-air leakage, a coil
/// that may dehumidify, the cabin's moisture balance, a thermostatted windscreen heater and the
/// heat pump's electric power. Every input is held over a step; the step is exact:
///   * heat: dx/dt = A x + b with A, b fixed over the step, x' = x + dt phi1(A dt)(A x + b), the
///     phi1 series summed to a degree (and substeps) chosen once so that its remainder is below
///     the unit roundoff for every speed up to the declared maximum (no matrix exponential per step);
///   * moisture: a linear relaxation, stepped by its exponential solution.
/// Allocation-free; units SI except where named (humidity ratios in kg/kg here).

#include <cstddef>

#include "mdp/models/psychrometrics.hpp"

namespace mdp::models {

struct EvCabinParams {
  double density = 1.2;                   ///< rho, kg/m^3
  double specific_heat = 1005.0;          ///< c_p, J/(kg K)
  double air_volume = 2.5;                ///< V_c, m^3
  double capacity_factor = 8.0;           ///< k: cabin air node capacity V_c rho c_p k
  double mass_capacity = 70650.0;         ///< J/K
  double glass_capacity = 10000.0;        ///< J/K (1.0 m^2, 5 mm, 2500 kg/m^3, 800 J/(kg K))
  double g_cabin_ambient = 22.966507176;  ///< W/K (the paper's)
  double g_cabin_mass = 81.0;             ///< W/K (the paper's)
  double g_cabin_glass = 8.0;             ///< W/K (8 W/(m^2 K) x 1 m^2)
  double glass_area = 1.0;                ///< m^2
  double glass_h_scale = 1.163;           ///< h = scale (a + b sqrt(v)) W/(m^2 K)
  double glass_h_a = 4.0;
  double glass_h_b = 10.0;
  double leakage = 0.005;                   ///< fresh-air leakage, m^3/s
  double solar_cabin_area = 0.6;            ///< m^2 of I_sol onto the cabin air
  double solar_glass_absorptance = 0.1;     ///< fraction of I_sol x glass area onto the glass
  double occupant_heat = 120.0;             ///< W per occupant
  double occupant_moisture = 50.0 / 3.6e6;  ///< kg/s per occupant (50 g/h)
  double heater_power = 2470.0;             ///< W at u_def = 1
  double heater_cutoff = 40.0;              ///< degC: on only while T_g at the step's start is below it
  double dehum_coil = 5.0;                  ///< degC coil outlet with dehumidification on
  double latent_heat = 2.45e6;              ///< h_fg, J/kg
  double carnot_eta = 0.3;                  ///< Carnot effectiveness
  double cop_max = 6.0;
  double cop_min_lift = 5.0;       ///< K: the lift never counts below this
  double ptc_below = -10.0;        ///< degC: below it the heater is a PTC (COP_h = 1)
  double fan_power_per_lps = 2.0;  ///< W per l/s
  Psychrometrics psy{};

  [[nodiscard]] double cabin_capacity() const noexcept {
    return air_volume * density * specific_heat * capacity_factor;
  }
  [[nodiscard]] double air_mass() const noexcept { return density * air_volume; }
  [[nodiscard]] double glass_ambient(double speed) const noexcept;
  /// Throws mdp::Error naming the first non-physical value.
  void validate() const;
};

/// Everything held over one step.
struct EvCabinInput {
  double t_amb, rh_amb, i_sol, n_occ;  ///< degC, 0..1, W/m^2, occupants
  double speed;                        ///< v_car, m/s
  double flow, vent, recirculation;    ///< v_i (l/s), T_i (degC), A_r
  double defrost, dehum;               ///< u_def, dehum in {0, 1}
  double glass_conductance = -1.0;     ///< W/K glass to ambient; < 0: params' film law at `speed`
};

struct EvCabinState {
  double t_c, t_m, t_g, w_c;  ///< degC x 3, kg/kg
};

/// The start-of-step quantities the infos are (W; COP dimensionless).
struct EvCabinPowers {
  double q_cs, q_cl, q_hh, cop_h, cop_c, p_hvac, p_def, e;
  double t_coil, w_supply, w_amb;  ///< not infos: the coil outlet and humidities behind them
};

class EvCabinModel {
 public:
  /// `max_speed` (m/s) and `dt` fix the phi1 series' degree and substeps (exact up to rounding
  /// for speeds up to max_speed and flows up to `max_flow` l/s). `max_glass_conductance` >= 0
  /// (W/K) bounds a glass-ambient conductance given per step in EvCabinInput instead.
  EvCabinModel(EvCabinParams params, double dt, double max_speed, double max_flow, double max_glass_conductance = -1.0);
  [[nodiscard]] const EvCabinParams& params() const noexcept { return p_; }
  [[nodiscard]] int series_degree() const noexcept { return degree_; }
  [[nodiscard]] int substeps() const noexcept { return substeps_; }

  /// Coil, COPs and electric powers from the step's start state.
  [[nodiscard]] EvCabinPowers powers(const EvCabinState& x, const EvCabinInput& u) const noexcept;
  /// One exact step; writes the powers it used.
  void step(const EvCabinState& x, const EvCabinInput& u, EvCabinState& next, EvCabinPowers& pw) const noexcept;
  /// The same by classical RK4 with `substeps` equal substeps (coil and heater held as in step()).
  void step_rk4(const EvCabinState& x, const EvCabinInput& u, int substeps, EvCabinState& next,
                EvCabinPowers& pw) const noexcept;
  /// The heat equations' A (3 x 3, row-major over T_c, T_m, T_g) and b for inputs held.
  void heat_system(const EvCabinInput& u, double heater_w, double A[9], double b[3]) const noexcept;
  /// The moisture equation dW/dt = -k W + s for inputs held: k (1/s) and s (1/s, kg/kg).
  void moisture_system(const EvCabinInput& u, const EvCabinPowers& pw, double& k, double& s) const noexcept;

 private:
  EvCabinParams p_;
  double dt_ = 5.0;
  int degree_ = 12, substeps_ = 1;
  double c_[3] = {1, 1, 1};  ///< capacities
  double g_leak_ = 0.0;      ///< rho c_p leakage, W/K
  double air_c_ = 0.0;       ///< rho c_p / 1000, W/K per l/s
};

}  // namespace mdp::models
