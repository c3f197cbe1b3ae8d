// The paper's cabin (examples/cabin/paper.yaml) against facts computed by hand from the paper's
// equations and table of constants.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "cabin_fixture.hpp"
#include "mdp/cabin/comfort_reward.hpp"

using namespace cabin_test;

namespace {

// The paper's table, typed independently of the YAML.
constexpr double rho = 1.2, cp = 1005.0, V = 2.5, k = 8.0;
constexpr double Cc = V * rho * cp * k;           // J/K, cabin air times k
constexpr double Rc = 1.0 / (5.741626794 * 4.0);  // K/W
constexpr double Rm = 1.0 / (75.0 * 1.08);        // K/W
constexpr double Cm = 450.0 * 0.02 * 7850.0;      // J/K
constexpr double Qsol = 150.0, Qocc = 120.0;
double I_of(double v) { return rho * cp * v / 1000.0; }

// Paper eqs. hb_x, hb_c, hb_m with T_x = T_i (the mixing chamber supplies air at the vent temperature).
std::array<double, 2> paper_rhs(double Tc, double Tm, double Tamb, double v, double Ti) {
  const double I = I_of(v);
  const double dTc = (I * (Ti - Tc) + Qsol + Qocc + (Tm - Tc) / Rm - (Tc - Tamb) / Rc) / Cc;
  const double dTm = (Tc - Tm) / Rm / Cm;
  return {dTc, dTm};
}

double madsen(double Tc, double Tr, double v_lps) {
  const double va = v_lps / 10.0;
  if (va <= 0.1) return 0.5 * (Tc + Tr);
  return 0.55 * Tc + 0.45 * Tr + (0.24 - 0.75 * std::sqrt(va)) / (1.0 + 0.7) * (36.5 - Tc);
}

const std::string kPaper = example("cabin/paper.yaml");

}  // namespace

TEST(PaperCabin, AssembledNetworkEqualsThePaperEquations) {
  auto P = load(kPaper);
  const auto& net = P.transition().network();
  ASSERT_EQ(net.dynamic_node_count(), 2u);
  mdp::Rng rng(7);
  for (int t = 0; t < 200; ++t) {
    const double Tc = rng.uniform(0, 50), Tm = rng.uniform(0, 50), Ta = rng.uniform(0, 40);
    const double v = std::array<double, 4>{1, 34, 67, 100}[rng.below(4)], Ti = rng.uniform(7, 60), Ar = rng.uniform();
    const std::array<double, 1> tb{Ta}, flows{v};
    const std::array<mdp::models::PortInput, 1> ports{{{v, Ti, Ar}}};
    const mdp::models::Inputs u{tb, ports};
    const auto A = net.A(flows);
    const auto b = net.b(u);
    const auto want = paper_rhs(Tc, Tm, Ta, v, Ti);
    const double x[2] = {Tc, Tm};
    for (int i = 0; i < 2; ++i) {
      const double got = A(i, 0) * x[0] + A(i, 1) * x[1] + b[i];
      EXPECT_NEAR(got, want[i], 1e-9 * (1 + std::fabs(want[i]))) << "seed 7 trial " << t;
    }
    double d[2];
    net.derivative(x, u, d);
    EXPECT_NEAR(d[0], want[0], 1e-12);
    EXPECT_NEAR(d[1], want[1], 1e-12);
  }
  // The matrix entries themselves.
  const std::array<double, 1> f100{100.0};
  const auto A = net.A(f100);
  EXPECT_NEAR(A(0, 0), -(I_of(100) + 1 / Rc + 1 / Rm) / Cc, 1e-15);
  EXPECT_NEAR(A(0, 1), 1 / Rm / Cc, 1e-15);
  EXPECT_NEAR(A(1, 0), 1 / Rm / Cm, 1e-15);
  EXPECT_NEAR(A(1, 1), -1 / Rm / Cm, 1e-15);
}

TEST(PaperCabin, TimeConstantsFromTheAssembledMatrix) {
  auto P = load(kPaper);
  const auto& net = P.transition().network();
  const std::array<double, 1> f1{1.0}, f100{100.0};
  const auto t1 = net.time_constants(f1), t100 = net.time_constants(f100);
  EXPECT_NEAR(t1[0], 189.0, 0.5);
  EXPECT_NEAR(t1[1], 4604.0, 2.0);
  EXPECT_NEAR(t100[0], 102.0, 0.5);
  EXPECT_NEAR(t100[1], 1430.0, 2.0);
  // And by hand from the 2x2 characteristic polynomial.
  for (double v : {1.0, 100.0}) {
    const double a = -(I_of(v) + 1 / Rc + 1 / Rm) / Cc, bb = 1 / Rm / Cc, c = 1 / Rm / Cm, d = -1 / Rm / Cm;
    const double tr = a + d, det = a * d - bb * c, disc = std::sqrt(tr * tr - 4 * det);
    const std::array<double, 1> f{v};
    const auto t = net.time_constants(f);
    EXPECT_NEAR(t[0], -2.0 / (tr - disc), 1e-6);
    EXPECT_NEAR(t[1], -2.0 / (tr + disc), 1e-6);
  }
}

TEST(PaperCabin, ConstantActionConvergesToTheClosedFormEquilibrium) {
  auto P = load(kPaper);
  for (auto act : std::vector<std::array<double, 3>>{{34, 33.5, 0.5}, {1, 60, 1}, {100, 7, 0}}) {
    const double Ta = 12.0, v = act[0], Ti = act[1];
    // Balances at rest: mass: (Tc - Tm)/Rm = 0; cabin: I(Ti - Tc) + Q + (Tm - Tc)/Rm - (Tc - Ta)/Rc = 0.
    // As a 2x2 system M [Tc, Tm] = r, solved by Cramer's rule.
    const double I = I_of(v);
    const double m11 = I + 1 / Rm + 1 / Rc, m12 = -1 / Rm, m21 = 1 / Rm, m22 = -1 / Rm;
    const double r1 = I * Ti + Qsol + Qocc + Ta / Rc, r2 = 0.0;
    const double det = m11 * m22 - m12 * m21;
    const double Tc = (r1 * m22 - m12 * r2) / det, Tm = (m11 * r2 - r1 * m21) / det;
    auto ep = P->make_episode(1);
    const std::vector<double> x0{25.0, 25.0, Ta};
    P->reset(ep, x0);
    const std::size_t a = action(*P, {act[0], act[1], act[2]});
    const auto taus = P.transition().network().time_constants(std::array<double, 1>{v});
    const long steps = static_cast<long>(30 * taus.back() / P->dt());  // 30 slow time constants
    for (long s = 0; s < steps; ++s) ASSERT_FALSE(P->step(ep, a).absorbed);
    EXPECT_NEAR(ep.x[0], Tc, 1e-6) << "v=" << v;
    EXPECT_NEAR(ep.x[1], Tm, 1e-6) << "v=" << v;
    EXPECT_EQ(ep.x[2], Ta);
  }
}

TEST(PaperCabin, ExactAndRk4IntegratorsAgreeOverAnEpisode) {
  auto E = load(kPaper), R = load(kPaper, {"transition.integrator=rk4"});
  ASSERT_EQ(R.transition().integrator(), mdp::cabin::ThermalNetworkTransition::Integrator::rk4);
  for (std::size_t sc = 0; sc < 5; ++sc) {
    auto e = E->make_episode(1), r = R->make_episode(1);
    E->reset(e, E->test_scenarios()[sc]);
    R->reset(r, R->test_scenarios()[sc]);
    mdp::Rng rng(100 + sc);
    for (int t = 0; t < E->horizon(); ++t) {
      const auto a = static_cast<std::size_t>(rng.below(E->actions().size()));
      const auto oe = E->step(e, a), orr = R->step(r, a);
      ASSERT_EQ(oe.absorbed, orr.absorbed);
      for (std::size_t i = 0; i < 3; ++i) ASSERT_NEAR(e.x[i], r.x[i], 1e-6) << "scenario " << sc << " step " << t;
      ASSERT_NEAR(e.info[0], r.info[0], 1e-6);
    }
  }
}

TEST(PaperCabin, HeatStoredEqualsHeatInMinusHeatOutEachStep) {
  auto P = load(kPaper);
  const auto& zoh = P.transition().stepper();
  mdp::Rng rng(11);
  for (int t = 0; t < 300; ++t) {
    const double x[3] = {rng.uniform(0, 50), rng.uniform(0, 50), rng.uniform(0, 40)};
    const auto a = static_cast<std::size_t>(rng.below(P->actions().size()));
    const auto av = P->actions().values(a);
    double xn[3], info[1];
    mdp::Rng step_rng(0);
    P->transition().step(x, av, xn, info, step_rng);
    // Exact mean state over the step (from the independent double integral Hd).
    const std::size_t k = P.transition().flow_index(av);
    const double tb = x[2], vent = av[1];
    double xm[2];
    zoh.mean_state(k, x, &tb, &vent, xm);
    const double I = I_of(av[0]);
    const double heat_in = P->dt() * (I * (av[1] - xm[0]) + Qsol + Qocc + (x[2] - xm[0]) / Rc);
    const double stored = Cc * (xn[0] - x[0]) + Cm * (xn[1] - x[1]);
    EXPECT_NEAR(stored, heat_in, 1e-7 * (1 + std::fabs(heat_in))) << "seed 11 trial " << t;
    // Mass node alone: what it stores is what the cabin conducts into it.
    EXPECT_NEAR(Cm * (xn[1] - x[1]), P->dt() * (xm[0] - xm[1]) / Rm, 1e-7 * (1 + std::fabs(Cm * (xn[1] - x[1]))));
  }
}

TEST(PaperCabin, HeatPumpPowerSignAndSize) {
  auto P = load(kPaper);
  auto ep = P->make_episode(1);
  const std::size_t qh = index_of(P->info_names(), "Q_h");
  struct Case {
    double Tc, Ta, v, Ti, Ar, want;
  };
  const double I = I_of(100);
  for (const Case c : {Case{30, 10, 100, 60, 0.5, I * (60 - 30) - 0.5 * I * (10 - 30)},  // heating: 4824 W
                       Case{30, 10, 100, 7, 1, I * (7 - 30)},                            // cooling, recirculating
                       Case{20, 20, 34, 20.25, 0, I_of(34) * 0.25},                      // fresh air at 20 degC
                       Case{40, 35, 67, 33.5, 0.5, I_of(67) * (33.5 - 40) - 0.5 * I_of(67) * (35 - 40)}}) {
    P->reset(ep, std::vector<double>{c.Tc, 25, c.Ta});
    P->step(ep, action(*P, {c.v, c.Ti, c.Ar}));
    EXPECT_NEAR(ep.info[qh], c.want, 1e-9);
    EXPECT_NEAR(ep.reward_info[index_of(P->reward_info_names(), "hvac_power")], std::fabs(c.want), 1e-9);
  }
  EXPECT_NEAR(I * 30 + 0.5 * I * 20, 4824.0, 1e-9);  // the first case's size
  EXPECT_GT(I * (60 - 30) - 0.5 * I * (10 - 30), 0);
}

TEST(PaperCabin, EquivalentTemperatureSensorOnBothBranchesAndTheBoundary) {
  auto P = load(kPaper);
  auto ep = P->make_episode(1);
  const std::size_t et = *P->find_sensor("et");
  P->reset(ep, std::vector<double>{30, 20, 10});
  // Before the first action: the initial action's 1 l/s -> 0.1 m/s, still-air branch.
  P->observe(ep);
  EXPECT_DOUBLE_EQ(ep.sensors[et], 25.0);
  EXPECT_DOUBLE_EQ(ep.sensors[*P->find_sensor("air")], 30.0);
  EXPECT_DOUBLE_EQ(ep.sensors[*P->find_sensor("avg")], 25.0);
  // After a 34 l/s action (3.4 m/s): the moving-air branch, on the end-of-step state.
  P->step(ep, action(*P, {34, 20.25, 1}));
  P->observe(ep);
  const double want = 0.55 * ep.x[0] + 0.45 * ep.x[1] + (0.24 - 0.75 * std::sqrt(3.4)) / 1.7 * (36.5 - ep.x[0]);
  EXPECT_NEAR(ep.sensors[et], want, 1e-12);
  EXPECT_NEAR(ep.reward_info[index_of(P->reward_info_names(), "T_e")], want, 1e-12);
  // Hand values: (30, 20) at 3.4 m/s.
  EXPECT_NEAR(madsen(30, 20, 34), 16.5 + 9.0 + (0.24 - 0.75 * std::sqrt(3.4)) / 1.7 * 6.5, 1e-12);
  // Just above 0.1 m/s the second branch applies (the formula is discontinuous there).
  auto Q = load(kPaper, {"sensors.et.flow_to_air_speed=0.1000001"});
  auto eq = Q->make_episode(1);
  Q->reset(eq, std::vector<double>{30, 20, 10});
  Q->observe(eq);
  const double va = 0.1000001;
  EXPECT_NEAR(eq.sensors[et], 16.5 + 9.0 + (0.24 - 0.75 * std::sqrt(va)) / 1.7 * 6.5, 1e-12);
  EXPECT_GT(std::fabs(eq.sensors[et] - 25.0), 0.5);
}

TEST(PaperCabin, RewardTermsAtHandComputedPoints) {
  auto P = load(kPaper);
  auto ep = P->make_episode(1);
  const auto& rn = P->reward_info_names();
  struct Case {
    double Tc, Tm, Ta, v, Ti, Ar;
  };
  for (const Case c : {Case{24, 24, 20, 1, 20.25, 1}, Case{45, 45, 20, 100, 7, 0}, Case{10, 12, 5, 67, 46.75, 0.5},
                       Case{23.5, 24.5, 30, 34, 33.5, 0}}) {
    P->reset(ep, std::vector<double>{c.Tc, c.Tm, c.Ta});
    const auto o = P->step(ep, action(*P, {c.v, c.Ti, c.Ar}));
    const double I = I_of(c.v);
    const double qh = I * (c.Ti - c.Tc) - (1 - c.Ar) * I * (c.Ta - c.Tc);
    const double E = std::fabs(qh) + 2 * c.v;
    const double te = madsen(ep.x[0], ep.x[1], c.v);  // end-of-step state, this step's flow
    const double rc = (te >= 23 && te <= 25) ? 0.0 : -1.0;
    EXPECT_NEAR(ep.terms[0], rc, 0);
    EXPECT_NEAR(ep.terms[1], -E / 30000.0, 1e-12);
    EXPECT_EQ(ep.terms[2], 0.0);
    EXPECT_NEAR(o.reward, rc - E / 30000.0, 1e-12);
    EXPECT_NEAR(ep.reward_info[index_of(rn, "energy")], E, 1e-9);
    EXPECT_NEAR(ep.reward_info[index_of(rn, "T_e")], te, 1e-12);
    EXPECT_EQ(ep.reward_info[index_of(rn, "comfort")], rc == 0 ? 1.0 : 0.0);
    EXPECT_NEAR(ep.reward_info[index_of(rn, "discomfort_K")], te < 23 ? 23 - te : (te > 25 ? te - 25 : 0), 1e-12);
  }
  // The first case is comfortable: still air, T_e = (24 + 24)/2 at the start, barely moving in 2 s.
  P->reset(ep, std::vector<double>{24, 24, 20});
  P->step(ep, action(*P, {1, 20.25, 1}));
  EXPECT_EQ(ep.terms[0], 0.0);
}

TEST(PaperCabin, WorstRewardFromActionsAndStateBox) {
  auto P = load(kPaper);
  // max |Q_h|: heating at 100 l/s, T_i = 60, from 0 degC return/fresh air: 120.6 W/K x 60 K.
  const double Emax = I_of(100) * 60.0 + 2 * 100;
  EXPECT_NEAR(P->reward().worst(), -1.0 - Emax / 30000.0, 1e-12);
  EXPECT_NEAR(P->reward().worst(), -1.248, 5e-4);
  EXPECT_EQ(P->out_of_bounds_penalty(), P->reward().worst());
  // energy_weight is read at reward.energy_weight.
  auto Q = load(kPaper, {"reward.energy_weight=10000"});
  EXPECT_NEAR(Q->reward().worst(), -1.0 - Emax / 10000.0, 1e-12);
}

TEST(PaperCabin, OutOfBoundsStateAbsorbsWithTheWorstReward) {
  auto P = load(kPaper);
  auto ep = P->make_episode(1);
  P->reset(ep, std::vector<double>{49.5, 49.9, 40});
  const std::size_t hot = action(*P, {100, 60, 1});
  int first = -1;
  for (int t = 0; t < P->horizon(); ++t) {
    const auto o = P->step(ep, hot);
    if (o.absorbed && first < 0) first = t;
    if (first >= 0) {
      EXPECT_TRUE(o.absorbed);
      EXPECT_EQ(o.reward, P->reward().worst());
      EXPECT_EQ(ep.terms.back(), P->reward().worst());
    }
  }
  ASSERT_GE(first, 0) << "the state never left [0, 50]";
  EXPECT_LT(first, 20);
  EXPECT_GT(ep.x[0], 50.0);  // frozen at the first illegal state
  const auto frozen = ep.x;
  P->step(ep, action(*P, {100, 7, 0}));
  EXPECT_EQ(ep.x, frozen);
}
