// The EV cabin's step (issue 26's normative equations; docs/cabin-ev.md).
#include "mdp/models/ev_cabin.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mdp/error.hpp"

namespace mdp::models {

double EvCabinParams::glass_ambient(double speed) const noexcept {
  return glass_area * glass_h_scale * (glass_h_a + glass_h_b * std::sqrt(std::max(speed, 0.0)));
}

void EvCabinParams::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(std::string("EV cabin: ") + what + " must be positive");
  };
  auto nonneg = [](double v, const char* what) {
    if (!(v >= 0) || !std::isfinite(v)) throw Error(std::string("EV cabin: ") + what + " must be >= 0");
  };
  positive(density, "density");
  positive(specific_heat, "specific_heat");
  positive(air_volume, "air_volume");
  positive(capacity_factor, "capacity_factor");
  positive(mass_capacity, "mass capacity");
  positive(glass_capacity, "glass capacity");
  positive(latent_heat, "latent heat");
  positive(carnot_eta, "Carnot effectiveness");
  positive(cop_max, "cop_max");
  positive(cop_min_lift, "cop_min_lift");
  nonneg(g_cabin_ambient, "cabin-ambient conductance");
  nonneg(g_cabin_mass, "cabin-mass conductance");
  nonneg(g_cabin_glass, "cabin-glass conductance");
  nonneg(glass_area, "glass area");
  nonneg(glass_h_scale, "glass film scale");
  nonneg(glass_h_a, "glass film constant");
  nonneg(glass_h_b, "glass film speed coefficient");
  nonneg(leakage, "leakage");
  nonneg(heater_power, "heater power");
  nonneg(occupant_moisture, "occupant moisture");
  nonneg(fan_power_per_lps, "fan power");
}

EvCabinModel::EvCabinModel(EvCabinParams params, double dt, double max_speed, double max_flow,
                           double max_glass_conductance)
    : p_(params), dt_(dt) {
  p_.validate();
  if (!(dt > 0) || !std::isfinite(dt)) throw Error("EV cabin: dt must be positive");
  c_[0] = p_.cabin_capacity();
  c_[1] = p_.mass_capacity;
  c_[2] = p_.glass_capacity;
  g_leak_ = p_.density * p_.specific_heat * p_.leakage;
  air_c_ = p_.density * p_.specific_heat / 1000.0;
  // The infinity norm of A dt over every held input bounds the phi1 series' remainder.
  const double g_ga_max = max_glass_conductance >= 0 ? max_glass_conductance : p_.glass_ambient(max_speed);
  const double rows[3] = {
      2.0 * (p_.g_cabin_ambient + g_leak_ + p_.g_cabin_mass + p_.g_cabin_glass + air_c_ * max_flow) / c_[0],
      2.0 * p_.g_cabin_mass / c_[1], 2.0 * (p_.g_cabin_glass + g_ga_max) / c_[2]};
  const double norm = *std::max_element(rows, rows + 3) * dt;
  substeps_ = std::max(1, static_cast<int>(std::ceil(norm / 0.5)));
  const double z = norm / substeps_;
  // Smallest degree m whose remainder z^(m+1)/(m+2)! e^z, relative to the increment, is below a
  // quarter of the unit roundoff.
  double term = z / 2.0;  // z^(m+1)/(m+2)! at m = 0
  degree_ = 0;
  while (term * std::exp(z) > 0x1.0p-55 && degree_ < 40) {
    ++degree_;
    term *= z / (degree_ + 2);
  }
}

EvCabinPowers EvCabinModel::powers(const EvCabinState& x, const EvCabinInput& u) const noexcept {
  EvCabinPowers pw;
  const auto& psy = p_.psy;
  pw.w_amb = psy.humidity_ratio(u.t_amb, u.rh_amb);
  const double t_mix = u.recirculation * x.t_c + (1.0 - u.recirculation) * u.t_amb;
  const double w_mix = u.recirculation * x.w_c + (1.0 - u.recirculation) * pw.w_amb;
  double t_coil = std::min(t_mix, u.vent);
  if (u.dehum > 0.5) t_coil = std::min(t_coil, p_.dehum_coil);
  pw.t_coil = t_coil;
  pw.w_supply = t_coil < t_mix ? std::min(w_mix, psy.saturation_ratio(t_coil)) : w_mix;
  const double v = u.flow / 1000.0;
  const double rc = p_.density * p_.specific_heat * v;
  pw.q_cs = rc * (t_mix - t_coil);
  pw.q_cl = p_.density * v * p_.latent_heat * (w_mix - pw.w_supply);
  pw.q_hh = rc * (u.vent - t_coil);
  constexpr double kKelvin = 273.15;
  pw.cop_h =
      u.t_amb >= p_.ptc_below
          ? std::min(p_.cop_max, p_.carnot_eta * (u.vent + kKelvin) / std::max(u.vent - u.t_amb, p_.cop_min_lift))
          : 1.0;
  pw.cop_c = std::min(p_.cop_max, p_.carnot_eta * (t_coil + kKelvin) / std::max(u.t_amb - t_coil, p_.cop_min_lift));
  pw.p_hvac = pw.q_hh / pw.cop_h + (pw.q_cs + pw.q_cl) / pw.cop_c;
  pw.p_def = x.t_g < p_.heater_cutoff ? p_.heater_power * u.defrost : 0.0;
  pw.e = pw.p_hvac + p_.fan_power_per_lps * u.flow + pw.p_def;
  return pw;
}

void EvCabinModel::heat_system(const EvCabinInput& u, double heater_w, double A[9], double b[3]) const noexcept {
  const double I = air_c_ * u.flow;
  const double g_ca = p_.g_cabin_ambient + g_leak_, g_cm = p_.g_cabin_mass, g_cg = p_.g_cabin_glass;
  const double g_ga = u.glass_conductance >= 0 ? u.glass_conductance : p_.glass_ambient(u.speed);
  const double cc = c_[0], cm = c_[1], cg = c_[2];
  A[0] = -(g_ca + g_cm + g_cg + I) / cc, A[1] = g_cm / cc, A[2] = g_cg / cc;
  A[3] = g_cm / cm, A[4] = -g_cm / cm, A[5] = 0.0;
  A[6] = g_cg / cg, A[7] = 0.0, A[8] = -(g_cg + g_ga) / cg;
  b[0] = (g_ca * u.t_amb + I * u.vent + p_.solar_cabin_area * u.i_sol + p_.occupant_heat * u.n_occ) / cc;
  b[1] = 0.0;
  b[2] = (g_ga * u.t_amb + p_.solar_glass_absorptance * p_.glass_area * u.i_sol + heater_w) / cg;
}

void EvCabinModel::moisture_system(const EvCabinInput& u, const EvCabinPowers& pw, double& k,
                                   double& s) const noexcept {
  const double ma = p_.air_mass(), v = u.flow / 1000.0;
  k = p_.density * (v + p_.leakage) / ma;
  s = (p_.density * v * pw.w_supply + p_.density * p_.leakage * pw.w_amb + u.n_occ * p_.occupant_moisture) / ma;
}

namespace {

inline void matvec3(const double* A, const double* x, double* y) noexcept {
  y[0] = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
  y[1] = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
  y[2] = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
}

}  // namespace

void EvCabinModel::step(const EvCabinState& x, const EvCabinInput& u, EvCabinState& next,
                        EvCabinPowers& pw) const noexcept {
  pw = powers(x, u);
  double A[9], b[3];
  heat_system(u, pw.p_def, A, b);
  const double h = dt_ / substeps_;
  double xs[3] = {x.t_c, x.t_m, x.t_g};
  for (int s = 0; s < substeps_; ++s) {
    // x' = x + h phi1(A h) f with f = A x + b, phi1 by Horner: y = f + (A h / j) y, j = m+1 .. 2.
    double f[3], y[3], t[3];
    matvec3(A, xs, f);
    for (int i = 0; i < 3; ++i) f[i] += b[i], y[i] = f[i];
    for (int j = degree_ + 1; j >= 2; --j) {
      matvec3(A, y, t);
      const double c = h / j;
      for (int i = 0; i < 3; ++i) y[i] = f[i] + c * t[i];
    }
    for (int i = 0; i < 3; ++i) xs[i] += h * y[i];
  }
  next.t_c = xs[0];
  next.t_m = xs[1];
  next.t_g = xs[2];
  double k, src;
  moisture_system(u, pw, k, src);
  // dW/dt = -k W + src with k > 0: W' = W_eq + (W - W_eq) e^(-k dt); k = 0: W' = W + src dt.
  if (k > 0) {
    const double w_eq = src / k;
    next.w_c = w_eq + (x.w_c - w_eq) * std::exp(-k * dt_);
  } else {
    next.w_c = x.w_c + src * dt_;
  }
}

void EvCabinModel::step_rk4(const EvCabinState& x, const EvCabinInput& u, int substeps, EvCabinState& next,
                            EvCabinPowers& pw) const noexcept {
  pw = powers(x, u);
  double A[9], b[3], k, src;
  heat_system(u, pw.p_def, A, b);
  moisture_system(u, pw, k, src);
  auto deriv = [&](const double* s, double* d) {
    matvec3(A, s, d);
    for (int i = 0; i < 3; ++i) d[i] += b[i];
    d[3] = -k * s[3] + src;
  };
  double s[4] = {x.t_c, x.t_m, x.t_g, x.w_c}, k1[4], k2[4], k3[4], k4[4], tmp[4];
  const double h = dt_ / substeps;
  for (int n = 0; n < substeps; ++n) {
    deriv(s, k1);
    for (int i = 0; i < 4; ++i) tmp[i] = s[i] + 0.5 * h * k1[i];
    deriv(tmp, k2);
    for (int i = 0; i < 4; ++i) tmp[i] = s[i] + 0.5 * h * k2[i];
    deriv(tmp, k3);
    for (int i = 0; i < 4; ++i) tmp[i] = s[i] + h * k3[i];
    deriv(tmp, k4);
    for (int i = 0; i < 4; ++i) s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  next = {s[0], s[1], s[2], s[3]};
}

}  // namespace mdp::models
