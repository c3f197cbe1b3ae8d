// The EV cabin (issue 26) against independent facts: a matrix exponential of the same network
// (models::ZohStepper), RK4, the glass node's closed-form steady state, the moisture balance
// integrated independently, the heater's thermostat, the COP identities and the reward's terms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cabin_fixture.hpp"
#include "mdp/cabin/ev.hpp"
#include "mdp/models/thermal_network.hpp"

using namespace cabin_test;

namespace {

const mdp::cabin::EvCabinTransition& ev(const Loaded& P) {
  return dynamic_cast<const mdp::cabin::EvCabinTransition&>(P->transition());
}

std::size_t index_of(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  EXPECT_NE(it, names.end()) << n;
  return static_cast<std::size_t>(it - names.begin());
}

TEST(EvCabin, LoadsWithTheIssuesSpaces) {
  const auto P = load(example("cabin/ev.yaml"));
  EXPECT_EQ(P->name(), "cabin-ev");
  EXPECT_EQ(P->actions().size(), 240u);
  EXPECT_EQ(P->dt(), 5.0);
  EXPECT_EQ(P->horizon(), 360);
  EXPECT_EQ(P->signals().names(), std::vector<std::string>({"v_car"}));
  EXPECT_EQ(P->info_names(),
            std::vector<std::string>({"Q_cs", "Q_cl", "Q_hh", "COP_h", "COP_c", "P_hvac", "P_def", "E"}));
  EXPECT_EQ(P->test_scenarios().size(), 200u);
  // The soak: T_c = T_m = T_amb + 0.02 I_sol, T_g = T_amb, W_c = W_amb; RH by temperature band.
  const auto& s = P->state_space();
  const mdp::models::Psychrometrics psy;
  int cycles[4] = {0, 0, 0, 0};
  for (const auto& x : P->test_scenarios()) {
    const double ta = x[*s.find("T_amb")], rh = x[*s.find("RH_amb")], is = x[*s.find("I_sol")];
    EXPECT_DOUBLE_EQ(x[*s.find("T_c")], ta + 0.02 * is);
    EXPECT_DOUBLE_EQ(x[*s.find("T_m")], ta + 0.02 * is);
    EXPECT_DOUBLE_EQ(x[*s.find("T_g")], ta);
    EXPECT_NEAR(x[*s.find("W_c")], 1000.0 * psy.humidity_ratio(ta, rh), 1e-12);
    EXPECT_TRUE(ta < 15 ? rh >= 0.5 && rh <= 0.95 : rh >= 0.2 && rh <= 0.7) << ta << " " << rh;
    EXPECT_GE(is, 0);
    EXPECT_LE(is, 800);
    const double n = x[*s.find("n_occ")];
    EXPECT_TRUE(n == 1 || n == 2 || n == 3 || n == 4);
    ++cycles[static_cast<int>(x[s.size()])];
    EXPECT_LT(x[s.size() + 1], P->signals().series(0, static_cast<std::size_t>(x[s.size()])).period());
  }
  for (int c : cycles) EXPECT_GT(c, 20);
  EXPECT_EQ(P->signals().series(0, 0).period(), 1800.0);  // WLTC 3b
}

// The phi1 series against an Eigen matrix exponential of the same network (ZohStepper).
TEST(EvCabin, ExactStepEqualsTheMatrixExponential) {
  const auto P = load(example("cabin/ev.yaml"));
  const auto& m = ev(P).model();
  const auto& p = m.params();
  mdp::Rng rng(17);
  for (int trial = 0; trial < 40; ++trial) {
    mdp::models::EvCabinInput u{rng.uniform(-20, 40),
                                rng.uniform(0, 1),
                                rng.uniform(0, 1000),
                                static_cast<double>(1 + rng.below(4)),
                                rng.uniform(0, 40),
                                P->actions().dim(0).values[rng.below(4)],
                                rng.uniform(7, 60),
                                rng.uniform(0, 1),
                                static_cast<double>(rng.below(2)),
                                static_cast<double>(rng.below(2))};
    const mdp::models::EvCabinState x{rng.uniform(-20, 60), rng.uniform(-20, 60), rng.uniform(-20, 60), 0.008};
    mdp::models::EvCabinState xn;
    mdp::models::EvCabinPowers pw;
    m.step(x, u, xn, pw);
    mdp::models::ThermalNetworkSpec spec;
    spec.air = {p.density, p.specific_heat};
    spec.add_dynamic_node("cabin", p.cabin_capacity())
        .add_dynamic_node("mass", p.mass_capacity)
        .add_dynamic_node("glass", p.glass_capacity)
        .add_boundary_node("ambient")
        .add_conductance("cabin", "ambient", p.g_cabin_ambient + p.density * p.specific_heat * p.leakage)
        .add_conductance("cabin", "mass", p.g_cabin_mass)
        .add_conductance("cabin", "glass", p.g_cabin_glass)
        .add_conductance("glass", "ambient", 1.0 * 1.163 * (4 + 10 * std::sqrt(u.speed)))
        .add_heat_source("cabin", 0.6 * u.i_sol + 120.0 * u.n_occ)
        .add_heat_source("glass", 0.1 * u.i_sol + (x.t_g < 40 ? 2470.0 * u.defrost : 0.0))
        .add_port("vent", "cabin", "ambient");
    const mdp::models::ZohStepper zoh(mdp::models::ThermalNetwork(spec), 5.0, {{u.flow}});
    const double xs[3] = {x.t_c, x.t_m, x.t_g}, tb[1] = {u.t_amb}, vent[1] = {u.vent};
    double ref[3];
    zoh.step(0, xs, tb, vent, ref);
    EXPECT_NEAR(xn.t_c, ref[0], 1e-10) << trial;
    EXPECT_NEAR(xn.t_m, ref[1], 1e-10) << trial;
    EXPECT_NEAR(xn.t_g, ref[2], 1e-10) << trial;
  }
  EXPECT_LE(m.series_degree(), 12);  // cheap: a dozen 3 x 3 matvecs at most
}

TEST(EvCabin, ExactAndRk4Agree) {
  const auto A = load(example("cabin/ev.yaml"));
  const auto B = load(example("cabin/ev.yaml"), {"transition.integrator=rk4", "transition.rk4_substeps=50"});
  mdp::Rng rng(3);
  auto ea = A->make_episode(1), eb = B->make_episode(1);
  for (std::size_t s = 0; s < 4; ++s) {
    A->reset(ea, A->test_scenarios()[s]);
    B->reset(eb, B->test_scenarios()[s]);
    for (int t = 0; t < 360; ++t) {
      const auto a = static_cast<std::size_t>(rng.below(A->actions().size()));
      const auto ra = A->step(ea, a), rb = B->step(eb, a);
      for (std::size_t i = 0; i < 4; ++i) ASSERT_NEAR(ea.x[i], eb.x[i], 1e-7) << s << " " << t << " " << i;
      ASSERT_NEAR(ra.reward, rb.reward, 1e-6);
    }
  }
}

// At a constant speed and held inputs the glass settles where its two conductances balance:
// T_g = (G_cg T_c + G_ga T_amb + Q_g) / (G_cg + G_ga), with T_m = T_c and the cabin's balance.
TEST(EvCabin, GlassSteadyStateClosedForm) {
  const auto P = load(example("cabin/ev.yaml"));
  const auto& m = ev(P).model();
  for (double speed : {0.0, 10.0, 30.0}) {
    const mdp::models::EvCabinInput u{-5.0, 0.8, 300.0, 2.0, speed, 67.0, 46.75, 0.5, 0.0, 0.0};
    mdp::models::EvCabinState x{-5, -5, -5, 0.002}, xn;
    mdp::models::EvCabinPowers pw;
    for (int k = 0; k < 40000; ++k) {
      m.step(x, u, xn, pw);
      x = xn;
    }
    const double rcp = 1.2 * 1005.0, I = rcp * 0.067, g_ca = 22.966507176 + rcp * 0.005, g_cg = 8.0;
    const double g_ga = 1.163 * (4.0 + 10.0 * std::sqrt(speed));
    const double q_c = 0.6 * 300.0 + 120.0 * 2.0, q_g = 0.1 * 300.0;
    // Cabin: g_ca (T_amb - T_c) + g_cg (T_g - T_c) + I (T_i - T_c) + q_c = 0 with T_g from the glass.
    const double a = g_cg / (g_cg + g_ga);  // dT_g/dT_c
    const double tg0 = (g_ga * u.t_amb + q_g) / (g_cg + g_ga);
    const double tc = (g_ca * u.t_amb + g_cg * tg0 + I * u.vent + q_c) / (g_ca + g_cg * (1.0 - a) + I);
    const double tg = a * tc + tg0;
    EXPECT_NEAR(x.t_c, tc, 1e-9) << speed;
    EXPECT_NEAR(x.t_m, tc, 1e-9) << speed;
    EXPECT_NEAR(x.t_g, tg, 1e-9) << speed;
  }
}

// Water in - water out = water stored, with in and out integrated by our own RK4 of the issue's
// moisture equation (supply humidity recovered from the Q_cl info), to 1e-9 of the throughput.
TEST(EvCabin, MoistureBalanceCloses) {
  const auto P = load(example("cabin/ev.yaml"));
  const auto& s = P->state_space();
  const std::size_t iw = *s.find("W_c"), ta = *s.find("T_amb"), rh = *s.find("RH_amb"), no = *s.find("n_occ");
  const std::size_t qcl = index_of(P->info_names(), "Q_cl");
  const mdp::models::Psychrometrics psy;
  const double rho = 1.2, ma = 3.0, L = 0.005, g = 50.0 / 3.6e6, hfg = 2.45e6;
  mdp::Rng rng(11);
  auto ep = P->make_episode(2);
  for (std::size_t sc = 0; sc < 6; ++sc) {
    P->reset(ep, P->test_scenarios()[sc * 7]);
    const double w0 = ep.x[iw] / 1000.0;
    double in = 0, out = 0, through = 0;
    for (int t = 0; t < 360; ++t) {
      const auto a = static_cast<std::size_t>(rng.below(P->actions().size()));
      const auto av = P->actions().values(a);
      const double v = av[0] / 1000.0, ar = av[2];
      const double w_amb = psy.humidity_ratio(ep.x[ta], ep.x[rh]);
      const double w_start = ep.x[iw] / 1000.0, n = ep.x[no];
      P->step(ep, a);
      const double w_mix = ar * w_start + (1 - ar) * w_amb;
      const double w_s = v > 0 ? w_mix - ep.info[qcl] / (rho * v * hfg) : w_mix;
      const double src = rho * v * w_s + rho * L * w_amb + n * g;  // kg/s in
      // RK4 of m_a dW/dt = src - rho (v + L) W, accumulating what leaves.
      const int sub = 50;
      const double h = 5.0 / sub;
      double w = w_start, left = 0;
      auto f = [&](double ww) { return (src - rho * (v + L) * ww) / ma; };
      for (int k = 0; k < sub; ++k) {
        const double k1 = f(w), k2 = f(w + 0.5 * h * k1), k3 = f(w + 0.5 * h * k2), k4 = f(w + h * k3);
        // out = rho (v + L) int W dt, with W along the same RK4 stages (Simpson-weighted)
        left += rho * (v + L) * h / 6.0 * (w + 2 * (w + 0.5 * h * k1) + 2 * (w + 0.5 * h * k2) + (w + h * k3));
        w += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      ASSERT_NEAR(ep.x[iw] / 1000.0, w, 1e-12 + 1e-9 * w) << sc << " " << t;
      in += src * 5.0;
      out += left;
      through += src * 5.0 + left;
    }
    const double stored = ma * (ep.x[iw] / 1000.0 - w0);
    EXPECT_NEAR(in - out, stored, 1e-9 * through) << sc;
  }
}

// The heater alone pushes the glass past its 40 degC cut-off, and the thermostat (on only while
// T_g at the step's start is below 40) keeps it under 41.5: scenarios whose cabin alone keeps the
// glass far below 40 (cold or mild, little sun), the heater on at every step, the vent idle.
TEST(EvCabin, HeaterThermostatHoldsGlassBelow41_5) {
  const auto P = load(example("cabin/ev.yaml"));
  const auto& s = P->state_space();
  const std::size_t ig = *s.find("T_g");
  const std::size_t pdef = index_of(P->info_names(), "P_def");
  const auto heat = *P->actions().find(std::vector<double>{1, 20.25, 1, 1, 0});
  auto ep = P->make_episode(4);
  double hottest = -1e9;
  int used = 0;
  for (const auto& x0 : P->test_scenarios()) {
    if (x0[*s.find("T_amb")] > 15 || x0[*s.find("I_sol")] > 400) continue;
    ++used;
    P->reset(ep, x0);
    for (int t = 0; t < 360; ++t) {
      const double before = ep.x[ig];
      P->step(ep, heat);
      EXPECT_EQ(ep.info[pdef], before < 40 ? 2470.0 : 0.0);
      hottest = std::max(hottest, ep.x[ig]);
    }
  }
  EXPECT_GT(used, 20);
  EXPECT_LT(hottest, 41.5);
  EXPECT_GT(hottest, 40.0);  // the heater did push the glass past its cut-off
}

TEST(EvCabin, CopIdentitiesAndInfos) {
  const auto P = load(example("cabin/ev.yaml"));
  const auto& m = ev(P).model();
  mdp::Rng rng(29);
  for (int trial = 0; trial < 500; ++trial) {
    const mdp::models::EvCabinInput u{rng.uniform(-20, 40),
                                      rng.uniform(0, 1),
                                      rng.uniform(0, 1000),
                                      static_cast<double>(1 + rng.below(4)),
                                      rng.uniform(0, 40),
                                      P->actions().dim(0).values[rng.below(4)],
                                      P->actions().dim(1).values[rng.below(5)],
                                      0.5 * static_cast<double>(rng.below(3)),
                                      static_cast<double>(rng.below(2)),
                                      static_cast<double>(rng.below(2))};
    const mdp::models::EvCabinState x{rng.uniform(-20, 60), rng.uniform(-20, 60), rng.uniform(-20, 60),
                                      rng.uniform(0.0005, 0.03)};
    const auto pw = m.powers(x, u);
    EXPECT_GE(pw.q_cs, 0);
    EXPECT_GE(pw.q_cl, 0);
    EXPECT_GE(pw.q_hh, 0);
    EXPECT_LE(pw.cop_h, 6.0);
    EXPECT_LE(pw.cop_c, 6.0);
    // COP_h: Carnot x 0.3 over the lift (at least 5 K), capped at 6; 1 (PTC) below -10 degC.
    const double carnot_h = 0.3 * (u.vent + 273.15) / std::max(u.vent - u.t_amb, 5.0);
    EXPECT_DOUBLE_EQ(pw.cop_h, u.t_amb >= -10 ? std::min(6.0, carnot_h) : 1.0);
    const double carnot_c = 0.3 * (pw.t_coil + 273.15) / std::max(u.t_amb - pw.t_coil, 5.0);
    EXPECT_DOUBLE_EQ(pw.cop_c, std::min(6.0, carnot_c));
    // The coil: below the mix, the vent temperature and (dehumidifying) 5 degC; supply never wetter.
    const double t_mix = u.recirculation * x.t_c + (1 - u.recirculation) * u.t_amb;
    EXPECT_DOUBLE_EQ(pw.t_coil, std::min({t_mix, u.vent, u.dehum > 0 ? 5.0 : 1e9}));
    // Energy: heat moved = electric x COP; E adds the fan and the delivered heater power.
    EXPECT_NEAR(pw.p_hvac * 1.0, pw.q_hh / pw.cop_h + (pw.q_cs + pw.q_cl) / pw.cop_c, 1e-9);
    EXPECT_NEAR(pw.e, pw.p_hvac + 2.0 * u.flow + pw.p_def, 1e-9);
    // Sensible heat across the coil and heater: rho c_p v (T_i - T_mix) = Q_hh - Q_cs.
    EXPECT_NEAR(pw.q_hh - pw.q_cs, 1.2 * 1005.0 * u.flow / 1000.0 * (u.vent - t_mix), 1e-8);
  }
}

TEST(EvCabin, RewardTermsOnTheEndState) {
  const auto P = load(example("cabin/ev.yaml"));
  const auto& s = P->state_space();
  const mdp::models::Psychrometrics psy;
  const mdp::models::EquivalentTemperatureModel et;
  mdp::Rng rng(31);
  auto ep = P->make_episode(5);
  P->reset(ep, P->test_scenarios()[3]);
  const auto e = index_of(P->info_names(), "E");
  for (int t = 0; t < 100; ++t) {
    const auto a = static_cast<std::size_t>(rng.below(P->actions().size()));
    const auto o = P->step(ep, a);
    const double te = et(ep.x[*s.find("T_c")], ep.x[*s.find("T_m")], ep.action[0]);
    const double m = ep.x[*s.find("T_g")] - psy.dew_point(ep.x[*s.find("W_c")] / 1000.0);
    EXPECT_DOUBLE_EQ(ep.terms[0], te >= 23 && te <= 25 ? 0.0 : -1.0);
    EXPECT_DOUBLE_EQ(ep.terms[1], -ep.info[e] / 10000.0);
    EXPECT_NEAR(ep.terms[2], -std::clamp((5.0 - m) / 3.0, 0.0, 1.0), 1e-12);
    EXPECT_NEAR(o.reward, ep.terms[0] + ep.terms[1] + ep.terms[2], 1e-12);
    const auto obs = P->observe(ep);
    EXPECT_NEAR(obs.sensors[*P->find_sensor("fog_margin")], m, 1e-12);
    EXPECT_NEAR(obs.sensors[*P->find_sensor("v_car")], ep.signals[0], 0);
  }
}

TEST(EvCabin, GlassConductanceFollowsTheSpeedSignal) {
  // Standing still the glass loses 4.65 W/K; at 10 m/s 41.4 W/K (the issue's figures).
  const mdp::models::EvCabinParams p;
  EXPECT_NEAR(p.glass_ambient(0.0), 4.652, 1e-9);
  EXPECT_NEAR(p.glass_ambient(10.0), 1.163 * (4 + 10 * std::sqrt(10.0)), 1e-12);
  EXPECT_NEAR(p.glass_ambient(10.0), 41.4, 0.05);
  // The episode's speed is the drawn cycle's, at the drawn offset plus 5 s per step.
  const auto P = load(example("cabin/ev.yaml"));
  auto ep = P->make_episode(1);
  const auto& x0 = P->test_scenarios()[0];
  P->reset(ep, x0);
  const auto& series = P->signals().series(0, static_cast<std::size_t>(x0[8]));
  for (int t = 0; t < 50; ++t) {
    EXPECT_DOUBLE_EQ(ep.signals[0], series.at(x0[9] + 5.0 * t));
    P->step(ep, 0);
  }
}

}  // namespace

namespace {

// A learner tiles the speed signal through a sensor feature (the tilings see what the observation
// shows) and trains on starts that carry their own cycle draws.
TEST(EvCabin, LearnerTilesTheSpeedSignal) {
  std::string text = read_text(example("cabin/ev.yaml"));
  text = text.substr(0, text.find("\nsolver:\n") + 1) +  // the file's own solver (its last section) replaced
         "solver:\n"
         "  type: sarsa-lambda\n"
         "  episodes: 3\n"
         "  eval_every: 1000\n"
         "  features: {speed: {sensor: v_car}}\n"
         "  tiles:\n"
         "    - name: cabin-and-speed\n"
         "      tilings: 4\n"
         "      variables:\n"
         "        T_c: {min: -30, max: 90, intervals: 12}\n"
         "        speed: {min: 0, max: 40, intervals: 4}\n"
         "        T_i: {min: 0, max: 60, intervals: 3}\n";
  mdp::Registry reg;
  mdp::register_all_plugins(reg);
  const auto p = mdp::Problem::load_string(text, "ev-rl.yaml", reg, {}, example("cabin"));
  mdp::SolveOptions so;
  so.eval_scenarios = &p->train_scenarios();
  const auto res = p->make_solver()->solve(*p, so, mdp::SolveHooks{});
  EXPECT_EQ(res.episodes, 3);
  EXPECT_EQ(res.env_steps, 3 * 360);
  ASSERT_TRUE(res.policy);
}

}  // namespace
