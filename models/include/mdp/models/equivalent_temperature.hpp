#pragma once
/// @file
/// Equivalent temperature (Madsen 1978/1984) for sedentary occupants, as used in the
/// cabin-comfort paper ("State representation").

#include <cmath>
#include <cstddef>
#include <span>

namespace mdp::models {

/// Equivalent temperature T_e of an occupant:
///
///   v_air = flow_to_air_speed * v_i
///   T_e = 0.5 (T_c + T_r)                                                  if v_air <= threshold
///   T_e = 0.55 T_c + 0.45 T_r + (0.24 - 0.75 sqrt(v_air)) / (1 + I_cl) (36.5 - T_c)   otherwise
///
/// with T_c the air temperature, T_r the mean radiant temperature (the paper uses the
/// interior-mass temperature), v_i the vent flow in l/s and I_cl the clothing in clo.
/// The defaults are the paper's: I_cl = 0.7 clo, v_air = v_i / 10, threshold 0.1 m/s
/// (so 1 l/s -> 0.1 m/s takes the first branch).
struct EquivalentTemperatureModel {
  double clothing_clo = 0.7;       ///< I_cl, clo
  double flow_to_air_speed = 0.1;  ///< m/s of occupant air speed per l/s of vent flow
  double threshold = 0.1;          ///< m/s; at or below it the still-air branch applies
  double skin_temperature = 36.5;  ///< degC, the 36.5 in Madsen's formula

  /// What T_e takes from the vent flow: the branch, and the air-speed coefficient
  /// (0.24 - 0.75 sqrt(v_air)) / (1 + I_cl). Fixed per flow, so a caller may keep it per action.
  struct FlowTerm {  // no initialisers: the hot path keeps uninitialised arrays of them
    bool still_air;
    double coefficient;
  };
  [[nodiscard]] FlowTerm flow_term(double vent_flow_lps) const noexcept {
    const double v = vent_flow_lps * flow_to_air_speed;
    if (v <= threshold) return {true, 0.0};
    return {false, (0.24 - 0.75 * std::sqrt(v)) / (1.0 + clothing_clo)};
  }
  /// T_e in degC from a flow's term (the same arithmetic as operator()).
  [[nodiscard]] double operator()(double t_air, double t_radiant, FlowTerm flow) const noexcept {
    if (flow.still_air) return 0.5 * (t_air + t_radiant);
    return 0.55 * t_air + 0.45 * t_radiant + flow.coefficient * (skin_temperature - t_air);
  }
  /// T_e in degC. Hot path: inline, no checks.
  [[nodiscard]] double operator()(double t_air, double t_radiant, double vent_flow_lps) const noexcept {
    return (*this)(t_air, t_radiant, flow_term(vent_flow_lps));
  }

  /// Occupant air speed (m/s) for a vent flow (l/s).
  [[nodiscard]] double air_speed(double vent_flow_lps) const noexcept { return vent_flow_lps * flow_to_air_speed; }

  /// Throws mdp::Error unless clothing_clo >= 0, flow_to_air_speed >= 0,
  /// threshold >= 0 and all are finite.
  void validate() const;

  /// Element-wise T_e over equal-length spans (throws mdp::Error on a size mismatch).
  void evaluate(std::span<const double> t_air, std::span<const double> t_radiant, std::span<const double> vent_flow_lps,
                std::span<double> out) const;
};

}  // namespace mdp::models
