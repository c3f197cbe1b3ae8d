// The EV cabin's plugins (issue 26). The physics is mdp::models::EvCabinModel; this file binds it
// to the problem's state, actions and signals, and reads its constants from YAML.
#include "mdp/cabin/ev.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "mdp/cabin/et_yaml.hpp"
#include "mdp/error.hpp"

namespace mdp::cabin {
namespace {

std::size_t state_index(const BuildContext& ctx, const ConfigNode& node, const char* name) {
  const auto i = ctx.state.find(name);
  if (!i)
    node.fail(
        fmt::format("the EV cabin needs a state variable '{}' (state: {})", name, fmt::join(ctx.state.names(), ", ")));
  return *i;
}

std::size_t action_index(const BuildContext& ctx, const ConfigNode& node, const char* name) {
  const auto i = ctx.actions.find_dim(name);
  if (!i)
    node.fail(fmt::format("the EV cabin needs an action dimension '{}' (actions: {})", name,
                          fmt::join(ctx.actions.names(), ", ")));
  return *i;
}

std::size_t state_key(const BuildContext& ctx, const ConfigNode& n, const char* key, const char* def) {
  const auto name = n.string(key, def);
  const auto i = ctx.state.find(name);
  if (!i) n.fail(key, fmt::format("'{}' is not a state variable{}", name, did_you_mean(name, ctx.state.names())));
  return *i;
}

models::Psychrometrics read_psychrometrics(const ConfigNode& n) {
  models::Psychrometrics p;
  p.pressure = n.number("pressure", 101325.0, Range{1000, 1e6});
  return p;
}

models::EvCabinParams read_params(const ConfigNode& n, bool film_law) {
  models::EvCabinParams p;
  const Range pos = Range::positive(), nonneg = Range::at_least(0);
  p.density = n.number("density", 1.2, pos);
  p.specific_heat = n.number("specific_heat", 1005.0, pos);
  p.psy = read_psychrometrics(n);
  p.air_volume = n.number("air_volume", 2.5, pos);
  p.capacity_factor = n.number("capacity_factor", 8.0, pos);
  p.mass_capacity = n.number("mass_capacity", 70650.0, pos);
  p.glass_capacity = n.number("glass_capacity", 10000.0, pos);
  p.g_cabin_ambient = n.number("cabin_ambient_conductance", 22.966507176, nonneg);
  p.g_cabin_mass = n.number("cabin_mass_conductance", 81.0, nonneg);
  p.g_cabin_glass = n.number("cabin_glass_conductance", 8.0, nonneg);
  p.glass_area = n.number("glass_area", 1.0, nonneg);
  // The glass's outside film: h = scale (a + b sqrt(v_car)) W/(m^2 K), unless declared as an expression.
  if (film_law) {
    p.glass_h_scale = n.number("glass_film_scale", 1.163, nonneg);
    p.glass_h_a = n.number("glass_film_a", 4.0, nonneg);
    p.glass_h_b = n.number("glass_film_b", 10.0, nonneg);
  }
  p.leakage = n.number("leakage", 5.0, nonneg) / 1000.0;
  p.solar_cabin_area = n.number("solar_cabin_area", 0.6, nonneg);
  p.solar_glass_absorptance = n.number("solar_glass_absorptance", 0.1, Range::unit());
  p.occupant_heat = n.number("occupant_heat", 120.0, nonneg);
  p.occupant_moisture = n.number("occupant_moisture", 50.0, nonneg) / 3.6e6;  // g/h -> kg/s
  p.heater_power = n.number("heater_power", 2470.0, nonneg);
  p.heater_cutoff = n.number("heater_cutoff", 40.0, Range{-100, 200});
  p.dehum_coil = n.number("dehum_coil_temperature", 5.0, Range{-50, 50});
  p.latent_heat = n.number("latent_heat", 2.45e6, pos);
  p.carnot_eta = n.number("carnot_effectiveness", 0.3, Range{0, 1, true});
  p.cop_max = n.number("cop_max", 6.0, pos);
  p.cop_min_lift = n.number("cop_min_lift", 5.0, pos);
  p.ptc_below = n.number("ptc_below", -10.0, Range{-100, 100});
  p.fan_power_per_lps = n.number("fan_power_per_lps", 2.0, nonneg);
  return p;
}

double max_value(const ActionSet& a, std::size_t d) {
  const auto& v = a.dim(d).values;
  return *std::max_element(v.begin(), v.end());
}

/// The speed bound the phi1 degree is chosen for: the signal's declared maximum, or the constant.
double speed_bound(const BuildContext& ctx, const ConfigNode& n, std::size_t& signal, double& constant) {
  const auto text = n.peek("speed");
  if (text) {
    const auto it = std::find(ctx.signals.begin(), ctx.signals.end(), *text);
    if (it != ctx.signals.end() && ctx.signal_set) {
      n.string("speed");
      signal = static_cast<std::size_t>(it - ctx.signals.begin());
      if (ctx.signal_set->min(signal) < 0)
        n.fail("speed", fmt::format("signal '{}' may be negative (declared min {}): a speed is >= 0", *text,
                                    ctx.signal_set->min(signal)));
      return ctx.signal_set->max(signal);
    }
    double v = 0;
    const auto r = std::from_chars(text->data(), text->data() + text->size(), v);
    if (r.ec != std::errc() || r.ptr != text->data() + text->size())
      n.fail("speed", fmt::format("'{}' is neither a signal of the problem{} nor a constant speed in m/s", *text,
                                  did_you_mean(*text, ctx.signals)));
  }
  constant = n.number("speed", 0.0, Range{0, 200});
  return constant;
}

}  // namespace

EvLayout EvLayout::find(const BuildContext& ctx, const ConfigNode& n) {
  return {state_index(ctx, n, "T_c"),   state_index(ctx, n, "T_m"),   state_index(ctx, n, "T_g"),
          state_index(ctx, n, "W_c"),   state_index(ctx, n, "T_amb"), state_index(ctx, n, "RH_amb"),
          state_index(ctx, n, "I_sol"), state_index(ctx, n, "n_occ"), action_index(ctx, n, "v_i"),
          action_index(ctx, n, "T_i"),  action_index(ctx, n, "A_r"),  action_index(ctx, n, "u_def"),
          action_index(ctx, n, "dehum")};
}

namespace {
// `glass_ambient_conductance: {expr, max}` replaces the film law and the speed.
std::unique_ptr<SignalExpression> read_glass_expression(const BuildContext& ctx, const ConfigNode& n) {
  const char* key = "glass_ambient_conductance";
  if (!n.has(key)) return nullptr;
  for (const char* k : {"speed", "glass_film_scale", "glass_film_a", "glass_film_b"})
    if (n.has(k)) n.fail(k, fmt::format("'{}' and '{}' are alternatives: give one", k, key));
  if (!n.is_map_at(key)) n.fail(key, "expected {expr: \"...\", max: W/K}");
  const ConfigNode e = n.child(key);
  auto out = std::make_unique<SignalExpression>(e, ctx.signals);
  e.finish();
  return out;
}

models::EvCabinModel make_model(const BuildContext& ctx, const ConfigNode& n, const EvLayout& at,
                                const SignalExpression* glass, std::size_t& signal, double& constant) {
  auto params = read_params(n, glass == nullptr);
  const double vmax = glass ? 0.0 : speed_bound(ctx, n, signal, constant);
  try {
    return models::EvCabinModel(params, ctx.dt, vmax, max_value(ctx.actions, at.v_i), glass ? glass->max() : -1.0);
  } catch (const Error& e) {
    n.fail(e.what());
  }
}
}  // namespace

EvCabinTransition::EvCabinTransition(const BuildContext& ctx, const ConfigNode& n)
    : at_(EvLayout::find(ctx, n)),
      glass_expr_(read_glass_expression(ctx, n)),
      model_(make_model(ctx, n, at_, glass_expr_.get(), speed_signal_, constant_speed_)) {
  integrator_ = n.choice("integrator", {"exact", "rk4"}, "exact") == "rk4" ? Integrator::rk4 : Integrator::exact;
  rk4_substeps_ = static_cast<int>(n.integer("rk4_substeps", 20, Range{1, 100000}));
  for (std::size_t d : {at_.a_r, at_.u_def, at_.dehum})
    for (double v : ctx.actions.dim(d).values)
      if (v < 0 || v > 1) n.fail(fmt::format("action '{}' takes values in [0, 1], not {}", ctx.actions.dim(d).name, v));
  for (double v : ctx.actions.dim(at_.v_i).values)
    if (v < 0) n.fail(fmt::format("action 'v_i' is a flow (l/s >= 0), not {}", v));
  // E's bound over the box: every temperature in [lo, hi], both coil terms at most the span, the
  // latent term at most the saturated humidity at hi, each COP at least its value at the worst lift.
  const auto& p = model_.params();
  double lo = 1e300, hi = -1e300;
  for (std::size_t i : {at_.t_c, at_.t_amb}) lo = std::min(lo, ctx.state[i].min), hi = std::max(hi, ctx.state[i].max);
  for (double v : ctx.actions.dim(at_.t_i).values) lo = std::min(lo, v), hi = std::max(hi, v);
  lo = std::min(lo, p.dehum_coil);
  const double span = hi - lo, vmax = max_value(ctx.actions, at_.v_i) / 1000.0;
  const double cop_lo = std::min(1.0, p.carnot_eta * (lo + 273.15) / std::max(span, p.cop_min_lift));
  const double w_hi = std::max(ctx.state[at_.w_c].max * kHumidityScale, p.psy.saturation_ratio(hi));
  e_max_ = (2.0 * p.density * p.specific_heat * vmax * span + p.density * vmax * p.latent_heat * w_hi) /
               std::max(cop_lo, 1e-6) +
           p.fan_power_per_lps * vmax * 1000.0 + p.heater_power;
}

models::EvCabinInput EvCabinTransition::input(std::span<const double> x, std::span<const double> a,
                                              double speed) const noexcept {
  return {x[at_.t_amb], x[at_.rh_amb], x[at_.i_sol], x[at_.n_occ], speed,
          a[at_.v_i],   a[at_.t_i],    a[at_.a_r],   a[at_.u_def], a[at_.dehum]};
}

void EvCabinTransition::advance(std::span<const double> x, std::span<const double> a, double speed,
                                double glass_conductance, std::span<double> x_next,
                                std::span<double> info) const noexcept {
  auto u = input(x, a, speed);
  u.glass_conductance = glass_conductance;
  const models::EvCabinState s{x[at_.t_c], x[at_.t_m], x[at_.t_g], x[at_.w_c] * kHumidityScale};
  models::EvCabinState n;
  models::EvCabinPowers pw;
  if (integrator_ == Integrator::exact)
    model_.step(s, u, n, pw);
  else
    model_.step_rk4(s, u, rk4_substeps_, n, pw);
  if (x_next.data() != x.data()) std::copy(x.begin(), x.end(), x_next.begin());
  x_next[at_.t_c] = n.t_c;
  x_next[at_.t_m] = n.t_m;
  x_next[at_.t_g] = n.t_g;
  x_next[at_.w_c] = n.w_c / kHumidityScale;
  info[0] = pw.q_cs;
  info[1] = pw.q_cl;
  info[2] = pw.q_hh;
  info[3] = pw.cop_h;
  info[4] = pw.cop_c;
  info[5] = pw.p_hvac;
  info[6] = pw.p_def;
  info[7] = pw.e;
}

void EvCabinTransition::step(std::span<const double> x, std::span<const double> a, std::span<double> x_next,
                             std::span<double> info, Rng&) const {
  if (speed_signal_ != std::numeric_limits<std::size_t>::max() || (glass_expr_ && glass_expr_->uses_signals()))
    throw Error("the cabin-ev transition reads a signal: step it through Problem::step");
  advance(x, a, constant_speed_, glass_expr_ ? glass_expr_->evaluate({}) : -1.0, x_next, info);
}

void EvCabinTransition::step_with_signals(std::span<const double> x, std::span<const double> a,
                                          std::span<const double> signals, std::span<double> x_next,
                                          std::span<double> info, Rng&) const {
  const double speed =
      speed_signal_ == std::numeric_limits<std::size_t>::max() ? constant_speed_ : signals[speed_signal_];
  advance(x, a, speed, glass_expr_ ? glass_expr_->evaluate(signals) : -1.0, x_next, info);
}

ComfortEnergyFogReward::ComfortEnergyFogReward(const BuildContext& ctx, const ConfigNode& n) {
  const auto band = n.numbers("comfort_band", Range{-100, 200});
  if (band.size() != 2 || !(band[0] <= band[1])) n.fail("comfort_band", "expected [low, high] with low <= high");
  lo_ = band[0];
  hi_ = band[1];
  penalty_ = n.number("discomfort_penalty", 1.0, Range::at_least(0));
  weight_ = n.number("energy_weight", 10000.0, Range::positive());
  const auto fog = n.numbers("fog_band", Range{-100, 100});
  if (fog.size() != 2 || !(fog[0] < fog[1])) n.fail("fog_band", "expected [low, high] in K with low < high");
  fog_lo_ = fog[0];
  fog_hi_ = fog[1];
  fog_penalty_ = n.number("fog_penalty", 1.0, Range::at_least(0));
  air_ = state_key(ctx, n, "air", "T_c");
  radiant_ = state_key(ctx, n, "radiant", "T_m");
  glass_ = state_key(ctx, n, "glass", "T_g");
  humidity_ = state_key(ctx, n, "humidity", "W_c");
  humidity_scale_ = n.number("humidity_scale", 1e-3, Range::positive());
  psy_ = read_psychrometrics(n);
  const auto flow = n.string("flow", "v_i");
  const auto f = ctx.actions.find_dim(flow);
  if (!f) n.fail("flow", fmt::format("'{}' is not an action dimension", flow));
  flow_ = *f;
  const auto e = n.string("energy", "E");
  const auto it = std::find(ctx.transition_info.begin(), ctx.transition_info.end(), e);
  if (it == ctx.transition_info.end())
    n.fail("energy",
           fmt::format("'{}' is not an info of the transition ({})", e, fmt::join(ctx.transition_info, ", ")));
  energy_info_ = static_cast<std::size_t>(it - ctx.transition_info.begin());
  km_per_joule_ = 1.0 / (n.number("vehicle_consumption", 0.15, Range::positive()) * 3.6e6);  // kWh/km
  const auto et_node = n.optional_child("equivalent_temperature");
  et_ = read_et_model(et_node);
  et_node.finish();
  const auto* ev = dynamic_cast<const EvCabinTransition*>(ctx.transition);
  if (!ev) n.fail("type", "the comfort-energy-fog reward needs the cabin-ev transition (its E bound)");
  worst_ = -penalty_ - ev->max_energy() / weight_ - fog_penalty_;
}

double ComfortEnergyFogReward::evaluate(std::span<const double>, std::span<const double> action,
                                        std::span<const double> xn, std::span<const double> step_info,
                                        std::span<double> terms, std::span<double> info) const {
  const double te = et_(xn[air_], xn[radiant_], action[flow_]);
  const bool comfort = te >= lo_ && te <= hi_;
  const double margin = xn[glass_] - psy_.dew_point(xn[humidity_] * humidity_scale_);
  const double e = step_info[energy_info_];
  terms[0] = comfort ? 0.0 : -penalty_;
  terms[1] = -e / weight_;
  terms[2] = -fog_penalty_ * std::clamp((fog_hi_ - margin) / (fog_hi_ - fog_lo_), 0.0, 1.0);
  info[0] = te;
  info[1] = comfort ? 1.0 : 0.0;
  info[2] = margin;
  info[3] = margin < 0 ? 1.0 : 0.0;
  info[4] = margin < fog_lo_ ? 1.0 : 0.0;
  info[5] = e * km_per_joule_;
  return terms[0] + terms[1] + terms[2];
}

PsychrometricSensor::PsychrometricSensor(const BuildContext& ctx, const ConfigNode& n) {
  const auto q = n.choice("quantity", {"fog_margin", "relative_humidity", "dew_point"});
  q_ = q == "fog_margin" ? Quantity::fog_margin : q == "dew_point" ? Quantity::dew_point : Quantity::relative_humidity;
  humidity_ = state_key(ctx, n, "humidity", "W_c");
  humidity_scale_ = n.number("humidity_scale", 1e-3, Range::positive());
  if (q_ == Quantity::fog_margin) glass_ = state_key(ctx, n, "glass", "T_g");
  if (q_ == Quantity::relative_humidity) air_ = state_key(ctx, n, "air", "T_c");
  psy_ = read_psychrometrics(n);
}

double PsychrometricSensor::read(std::span<const double> x, std::span<const double>) const {
  const double w = x[humidity_] * humidity_scale_;
  switch (q_) {
    case Quantity::fog_margin:
      return x[glass_] - psy_.dew_point(w);
    case Quantity::dew_point:
      return psy_.dew_point(w);
    case Quantity::relative_humidity:
      return psy_.relative_humidity(x[air_], w);
  }
  return 0.0;
}

EvSoakStart::EvSoakStart(const BuildContext& ctx, const ConfigNode& n)
    : t_c_(state_index(ctx, n, "T_c")),
      t_m_(state_index(ctx, n, "T_m")),
      t_g_(state_index(ctx, n, "T_g")),
      w_c_(state_index(ctx, n, "W_c")),
      t_amb_(state_index(ctx, n, "T_amb")),
      rh_amb_(state_index(ctx, n, "RH_amb")),
      i_sol_(state_index(ctx, n, "I_sol")),
      n_occ_(state_index(ctx, n, "n_occ")) {
  auto pair = [&](const char* key, Range r) {
    const auto v = n.numbers(key, r);
    if (v.size() != 2 || !(v[0] <= v[1])) n.fail(key, "expected [min, max] with min <= max");
    return std::pair{v[0], v[1]};
  };
  std::tie(t_lo_, t_hi_) = pair("T_amb", Range{-100, 100});
  std::tie(i_lo_, i_hi_) = pair("I_sol", Range{0, 2000});
  std::tie(rh_cold_[0], rh_cold_[1]) = pair("RH_amb_cold", Range::unit());
  std::tie(rh_warm_[0], rh_warm_[1]) = pair("RH_amb_warm", Range::unit());
  split_ = n.number("cold_below", 15.0);
  const auto occ = n.numbers("n_occ", Range{0, 100});
  if (occ.size() != 2 || occ[0] > occ[1] || occ[0] != std::floor(occ[0]) || occ[1] != std::floor(occ[1]))
    n.fail("n_occ", "expected [min, max] integers");
  occ_lo_ = static_cast<std::int64_t>(occ[0]);
  occ_hi_ = static_cast<std::int64_t>(occ[1]);
  gain_ = n.number("soak_gain", 0.02, Range::at_least(0));
  humidity_scale_ = n.number("humidity_scale", 1e-3, Range::positive());
  psy_ = read_psychrometrics(n);
  // Every draw must be a legal start state: check the extremes once here.
  auto inside = [&](std::size_t i, double v, const char* what) {
    if (v < ctx.state[i].min || v > ctx.state[i].max)
      n.fail(fmt::format("{} can reach {} = {}, outside [{}, {}]", what, ctx.state[i].name, v, ctx.state[i].min,
                         ctx.state[i].max));
  };
  inside(t_amb_, t_lo_, "T_amb"), inside(t_amb_, t_hi_, "T_amb");
  inside(i_sol_, i_lo_, "I_sol"), inside(i_sol_, i_hi_, "I_sol");
  inside(t_c_, t_hi_ + gain_ * i_hi_, "the soak"), inside(t_m_, t_hi_ + gain_ * i_hi_, "the soak");
  inside(t_c_, t_lo_, "the soak"), inside(t_g_, t_lo_, "the soak"), inside(t_g_, t_hi_, "the soak");
  inside(rh_amb_, std::min(rh_cold_[0], rh_warm_[0]), "RH_amb"),
      inside(rh_amb_, std::max(rh_cold_[1], rh_warm_[1]), "RH_amb");
  inside(n_occ_, static_cast<double>(occ_lo_), "n_occ"), inside(n_occ_, static_cast<double>(occ_hi_), "n_occ");
  inside(w_c_, psy_.humidity_ratio(t_hi_, std::max(rh_cold_[1], rh_warm_[1])) / humidity_scale_, "W_amb");
}

void EvSoakStart::sample(Rng& rng, std::span<double> x) const {
  const double t = rng.uniform(t_lo_, t_hi_);
  const double* rh = t < split_ ? rh_cold_ : rh_warm_;
  const double phi = rng.uniform(rh[0], rh[1]);
  const double i = rng.uniform(i_lo_, i_hi_);
  const auto occ = occ_lo_ + static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(occ_hi_ - occ_lo_ + 1)));
  for (auto& v : x) v = 0.0;
  x[t_amb_] = t;
  x[rh_amb_] = phi;
  x[i_sol_] = i;
  x[n_occ_] = static_cast<double>(occ);
  x[t_c_] = x[t_m_] = t + gain_ * i;
  x[t_g_] = t;
  x[w_c_] = psy_.humidity_ratio(t, phi) / humidity_scale_;
}

void register_ev_plugins(Registry& r) {
  r.add_transition(
      "cabin-ev", "EV cabin: air, mass and windscreen glass, humidity, coil, heater, heat-pump power",
      [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<EvCabinTransition>(c, n); });
  r.add_reward(
      "comfort-energy-fog", "EV cabin: comfort band on T_e, electric energy, windscreen fog margin",
      [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<ComfortEnergyFogReward>(c, n); });
  r.add_sensor("psychrometric", "fog_margin, relative_humidity or dew_point of the cabin air",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<PsychrometricSensor>(c, n); });
  r.add_start("ev-soak", "EV cabin soaked start over ambient, humidity, sun and occupants",
              [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<EvSoakStart>(c, n); });
}

}  // namespace mdp::cabin
