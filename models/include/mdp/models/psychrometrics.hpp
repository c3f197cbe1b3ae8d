#pragma once
/// @file
/// Moist-air psychrometrics with the Magnus form over water (WMO 2008 constants 611.2 Pa,
/// 17.62, 243.12 degC), used at every temperature: the EV cabin's humidity and fogging model
/// (docs/cabin-ev.md). Humidity ratios W are kg of water per kg of dry air; pressures in Pa.
/// All functions are inline and allocation-free (hot path).

#include <cmath>

namespace mdp::models {

struct Psychrometrics {
  double pressure = 101325.0;  ///< p, total pressure, Pa
  double magnus_e0 = 611.2;    ///< Pa
  double magnus_a = 17.62;     ///< -
  double magnus_b = 243.12;    ///< degC
  double molar_ratio = 0.622;  ///< M_w / M_a

  /// Saturation vapour pressure e_s(T) = 611.2 exp(17.62 T / (243.12 + T)), Pa.
  [[nodiscard]] double saturation_pressure(double t_c) const noexcept {
    return magnus_e0 * std::exp(magnus_a * t_c / (magnus_b + t_c));
  }
  /// W = 0.622 e / (p - e) for a vapour pressure e (Pa).
  [[nodiscard]] double humidity_ratio_from_pressure(double e) const noexcept {
    return molar_ratio * e / (pressure - e);
  }
  /// Vapour pressure of air with humidity ratio W: e = p W / (0.622 + W).
  [[nodiscard]] double vapour_pressure(double w) const noexcept { return pressure * w / (molar_ratio + w); }
  /// W_sat(T), the humidity ratio of saturated air at T.
  [[nodiscard]] double saturation_ratio(double t_c) const noexcept {
    return humidity_ratio_from_pressure(saturation_pressure(t_c));
  }
  /// W of air at T and relative humidity rh (0..1): 0.622 rh e_s / (p - rh e_s).
  [[nodiscard]] double humidity_ratio(double t_c, double rh) const noexcept {
    return humidity_ratio_from_pressure(rh * saturation_pressure(t_c));
  }
  /// Dew point of air with humidity ratio W > 0: gamma = ln(e / 611.2), T_dp = 243.12 gamma / (17.62 - gamma).
  [[nodiscard]] double dew_point(double w) const noexcept {
    const double g = std::log(vapour_pressure(w) / magnus_e0);
    return magnus_b * g / (magnus_a - g);
  }
  /// Relative humidity e / e_s(T) of air with humidity ratio W at T (may exceed 1: no condensation sink).
  [[nodiscard]] double relative_humidity(double t_c, double w) const noexcept {
    return vapour_pressure(w) / saturation_pressure(t_c);
  }
};

}  // namespace mdp::models
