// Tests of mdp::models::ThermalNetwork / ZohStepper against facts derived by hand from the
// paper's three heat balances (eqs. hb_x, hb_c, hb_m) and its model-constants table.
#include "mdp/models/thermal_network.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>
#include "mdp/error.hpp"

namespace {

using namespace mdp::models;

// Paper constants.
constexpr double kRho = 1.2;
constexpr double kCp = 1005.0;
constexpr double kCc = 2.5 * kRho * kCp * 8.0;  // cabin air, V_c rho c_p k
constexpr double kCm = 450.0 * 0.02 * 7850.0;   // interior mass
constexpr double kGc = 5.741626794 * 4.0;       // 1/R_c, cabin air -- ambient
constexpr double kGm = 75.0 * 1.08;             // 1/R_m, cabin air -- mass
constexpr double kQ = 150.0 + 120.0;            // Q_sol + Q_occ

double fan(double v) { return kRho * kCp * v / 1000.0; }

ThermalNetwork paper_cabin() {
  ThermalNetworkSpec s;
  s.add_dynamic_node("cabin", kCc)
      .add_dynamic_node("mass", kCm)
      .add_boundary_node("ambient")
      .add_conductance("cabin", "ambient", kGc)
      .add_conductance("cabin", "mass", kGm)
      .add_heat_source("cabin", 150.0)
      .add_heat_source("cabin", 120.0)
      .add_port("vent", "cabin", "ambient");
  return ThermalNetwork(std::move(s));
}

struct PaperInputs {
  std::array<double, 1> amb{};
  std::array<PortInput, 1> port{};
  PaperInputs(double t_amb, double v, double t_i, double a_r) : amb{t_amb}, port{{{v, t_i, a_r}}} {}
  [[nodiscard]] Inputs view() const { return Inputs{amb, port}; }
};

// ---------------------------------------------------------------------------------------------

TEST(ThermalNetwork, CountsAndLookup) {
  const ThermalNetwork net = paper_cabin();
  EXPECT_EQ(net.dynamic_node_count(), 2u);
  EXPECT_EQ(net.boundary_node_count(), 1u);
  EXPECT_EQ(net.port_count(), 1u);
  EXPECT_EQ(net.dynamic_index("cabin"), 0u);
  EXPECT_EQ(net.dynamic_index("mass"), 1u);
  EXPECT_EQ(net.boundary_index("ambient"), 0u);
  EXPECT_EQ(net.port_index("vent"), 0u);
  EXPECT_FALSE(net.find_dynamic_index("ambient").has_value());
  EXPECT_THROW((void)net.dynamic_index("nope"), mdp::Error);
  EXPECT_THROW((void)net.dynamic_node_name(net.dynamic_node_count()), mdp::Error);  // not std::out_of_range
  EXPECT_EQ(net.dynamic_node_name(1), "mass");
  EXPECT_DOUBLE_EQ(net.capacity(0), kCc);
}

TEST(ThermalNetwork, AssembledMatricesMatchPaperEquations) {
  const ThermalNetwork net = paper_cabin();
  for (double v : {0.0, 1.0, 37.5, 100.0}) {
    const double I = fan(v);
    const std::array<double, 1> f{v};
    const Matrix A = net.A(f);
    // dTc/dt = [I(Ti-Tc) + Q + (Tm-Tc)/Rm - (Tc-Tamb)/Rc] / (Cc k);  dTm/dt = (Tc-Tm)/(Rm Cm)
    EXPECT_NEAR(A(0, 0), -(I + kGm + kGc) / kCc, 1e-9);
    EXPECT_NEAR(A(0, 1), kGm / kCc, 1e-9);
    EXPECT_NEAR(A(1, 0), kGm / kCm, 1e-9);
    EXPECT_NEAR(A(1, 1), -kGm / kCm, 1e-9);
    const PaperInputs u(13.0, v, 42.0, 0.3);
    const std::vector<double> b = net.b(u.view());
    ASSERT_EQ(b.size(), 2u);
    EXPECT_NEAR(b[0], (I * 42.0 + kQ + kGc * 13.0) / kCc, 1e-9);
    EXPECT_NEAR(b[1], 0.0, 1e-9);

    // derivative() (edge-by-edge from the graph) equals A x + b.
    const std::array<double, 2> x{31.0, 17.0};
    const std::vector<double> d = net.derivative(x, u.view());
    EXPECT_NEAR(d[0], A(0, 0) * x[0] + A(0, 1) * x[1] + b[0], 1e-12);
    EXPECT_NEAR(d[1], A(1, 0) * x[0] + A(1, 1) * x[1] + b[1], 1e-12);
  }
}

TEST(ThermalNetwork, TimeConstants) {
  const ThermalNetwork net = paper_cabin();
  struct Case {
    double v, fast, slow;
  };
  for (const Case c : {Case{1.0, 189.0, 4604.0}, Case{100.0, 102.5, 1430.0}}) {
    const std::array<double, 1> f{c.v};
    const Matrix A = net.A(f);
    // Eigenvalues of the assembled 2x2 matrix by the quadratic formula.
    const double tr = A(0, 0) + A(1, 1);
    const double det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    const double disc = std::sqrt(tr * tr - 4.0 * det);
    const double tau_fast = -1.0 / ((tr - disc) / 2.0);
    const double tau_slow = -1.0 / ((tr + disc) / 2.0);
    EXPECT_NEAR(tau_fast, c.fast, 0.01 * c.fast) << "v=" << c.v;
    EXPECT_NEAR(tau_slow, c.slow, 0.01 * c.slow) << "v=" << c.v;
    const std::vector<double> tau = net.time_constants(f);
    ASSERT_EQ(tau.size(), 2u);
    EXPECT_NEAR(tau[0], tau_fast, 1e-9 * tau_fast);
    EXPECT_NEAR(tau[1], tau_slow, 1e-9 * tau_slow);
    std::printf("[ time constants ] v=%g l/s: %.3f s, %.3f s\n", c.v, tau_fast, tau_slow);
  }
}

TEST(ThermalNetwork, SteadyStateMatchesHandSolution) {
  const ThermalNetwork net = paper_cabin();
  for (double v : {1.0, 100.0}) {
    const PaperInputs u(20.0, v, 7.0, 0.5);
    // hb_m at steady state: T_m = T_c.  hb_c: I(Ti - Tc) + Q + Gc(Tamb - Tc) = 0.
    const double I = fan(v);
    const double tc = (I * 7.0 + kQ + kGc * 20.0) / (I + kGc);
    const std::vector<double> xs = net.steady_state(u.view());
    EXPECT_NEAR(xs[0], tc, 1e-9);
    EXPECT_NEAR(xs[1], tc, 1e-9);
  }
}

TEST(ZohStepper, ConstantActionConvergesToHandEquilibrium) {
  const ThermalNetwork net = paper_cabin();
  const ZohStepper zoh(net, 10.0, {{1.0}, {100.0}});
  ASSERT_EQ(zoh.flow_count(), 2u);
  for (double v : {1.0, 100.0}) {
    const std::array<double, 1> fv{v};
    const std::size_t k = zoh.flow_index(fv);
    const PaperInputs u(20.0, v, 7.0, 0.0);
    const double I = fan(v);
    // Hand 2x2 solve of hb_c, hb_m with dT/dt = 0:
    //   [-(I+Gc+Gm)  Gm ] [Tc]   [-(I Ti + Q + Gc Tamb)]
    //   [   Gm      -Gm ] [Tm] = [          0          ]
    const double a = -(I + kGc + kGm), b = kGm, c = kGm, d = -kGm;
    const double r0 = -(I * 7.0 + kQ + kGc * 20.0), r1 = 0.0;
    const double det = a * d - b * c;
    const double tc = (r0 * d - b * r1) / det;
    const double tm = (a * r1 - c * r0) / det;
    const double slow = v < 50 ? 4604.0 : 1430.0;
    std::array<double, 2> x{45.0, 45.0};
    const int steps = static_cast<int>(std::ceil(12.0 * slow / zoh.dt()));
    for (int s = 0; s < steps; ++s) zoh.step(k, x.data(), u.view(), x.data());
    EXPECT_NEAR(x[0], tc, 1e-3) << "v=" << v;
    EXPECT_NEAR(x[1], tm, 1e-3) << "v=" << v;
    // The exact equilibrium is a fixed point of the discrete map to round-off.
    std::array<double, 2> xe{tc, tm}, xn{};
    zoh.step(k, xe.data(), u.view(), xn.data());
    EXPECT_NEAR(xn[0], tc, 1e-10);
    EXPECT_NEAR(xn[1], tm, 1e-10);
  }
}

TEST(ZohStepper, AgreesWithRk4Over500Steps) {
  const ThermalNetwork net = paper_cabin();
  const std::vector<std::vector<double>> flows{{0.0}, {1.0}, {25.0}, {100.0}, {100.0}};
  const ZohStepper zoh(net, 2.0, flows);
  EXPECT_EQ(zoh.flow_count(), 4u);  // duplicate merged
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 3);
  std::uniform_real_distribution<double> vent(7.0, 60.0), amb(0.0, 40.0), ar(0.0, 1.0);
  std::array<double, 2> xz{45.0, 40.0};
  std::vector<double> xr{45.0, 40.0};
  double max_err = 0.0;
  for (int s = 0; s < 500; ++s) {
    const std::size_t k = static_cast<std::size_t>(pick(rng));
    const PaperInputs u(amb(rng), zoh.flows(k)[0], vent(rng), ar(rng));
    zoh.step(k, xz.data(), u.view(), xz.data());
    xr = rk4_integrate(net, xr, u.view(), 2.0, 20);
    max_err = std::max({max_err, std::abs(xz[0] - xr[0]), std::abs(xz[1] - xr[1])});
  }
  EXPECT_LT(max_err, 1e-6);
}

TEST(ZohStepper, StepWithPointerInputsEqualsStepWithInputs) {
  const ThermalNetwork net = paper_cabin();
  const ZohStepper zoh(net, 2.0, {{50.0}});
  const PaperInputs u(30.0, 50.0, 10.0, 0.2);
  const std::array<double, 2> x{40.0, 35.0};
  std::array<double, 2> a{}, b{};
  zoh.step(0, x.data(), u.view(), a.data());
  const double tb = 30.0, tv = 10.0;
  zoh.step(0, x.data(), &tb, &tv, b.data());
  EXPECT_EQ(a, b);
  // Ad, Gd reproduce the step: x' = Ad x + Gd b.
  const Matrix Ad = zoh.Ad(0), Gd = zoh.Gd(0);
  const std::vector<double> bv = net.b(u.view());
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(a[i], Ad(i, 0) * x[0] + Ad(i, 1) * x[1] + Gd(i, 0) * bv[0] + Gd(i, 1) * bv[1], 1e-12);
}

TEST(ZohStepper, EnergyBalancePerStep) {
  const ThermalNetwork net = paper_cabin();
  const ZohStepper zoh(net, 2.0, {{0.0}, {1.0}, {100.0}});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> vent(7.0, 60.0), amb(0.0, 40.0), t(0.0, 50.0);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t k = static_cast<std::size_t>(trial % 3);
    const double v = zoh.flows(k)[0];
    const double t_amb = amb(rng), t_i = vent(rng);
    const PaperInputs u(t_amb, v, t_i, 0.4);
    const std::array<double, 2> x{t(rng), t(rng)};
    std::array<double, 2> xn{}, xm{}, heat{};
    zoh.step(k, x.data(), u.view(), xn.data());
    zoh.mean_state(k, x.data(), u.view(), xm.data());
    zoh.node_heat_over_step(k, x.data(), u.view(), heat.data());
    const double dt = zoh.dt();
    // Integrated heat flows written out by hand from the paper's balances, using the
    // exact mean temperatures (flows are affine in the state).
    const double I = fan(v);
    const double in_c = dt * (I * (t_i - xm[0]) + kQ + kGm * (xm[1] - xm[0]) - kGc * (xm[0] - t_amb));
    const double in_m = dt * (kGm * (xm[0] - xm[1]));
    const double stored_c = kCc * (xn[0] - x[0]);
    const double stored_m = kCm * (xn[1] - x[1]);
    const double scale = dt * (I * 60.0 + kQ + (kGm + kGc) * 60.0);
    EXPECT_NEAR(stored_c, in_c, 1e-11 * scale);
    EXPECT_NEAR(stored_m, in_m, 1e-11 * scale);
    EXPECT_NEAR(heat[0], stored_c, 1e-11 * scale);
    EXPECT_NEAR(heat[1], stored_m, 1e-11 * scale);
    // Total: stored = vent heat + sources - loss to ambient.
    EXPECT_NEAR(stored_c + stored_m, dt * (I * (t_i - xm[0]) + kQ - kGc * (xm[0] - t_amb)), 1e-11 * scale);
  }
}

TEST(ThermalNetwork, HeatPumpPowerAtHandPoints) {
  const ThermalNetwork net = paper_cabin();
  const double I = fan(100.0);
  {
    // Cool-down: v=100, Ti=7, Ar=0, Tc=45, Tamb=20.
    const PaperInputs u(20.0, 100.0, 7.0, 0.0);
    const std::array<double, 2> x{45.0, 45.0};
    const double q = net.heat_pump_power(0, x, u.view());
    EXPECT_NEAR(q, I * (7.0 - 45.0) - I * (20.0 - 45.0), 1e-9);
    EXPECT_NEAR(q, -1567.8, 1e-9);
    EXPECT_LT(q, 0.0);  // cooling
  }
  {
    // Full recirculation: only the cabin air is conditioned.
    const PaperInputs u(20.0, 100.0, 7.0, 1.0);
    const std::array<double, 2> x{45.0, 30.0};
    EXPECT_NEAR(net.heat_pump_power(0, x, u.view()), I * (7.0 - 45.0), 1e-9);
  }
  {
    // Warm-up with 30% recirculation: Q = I(50-5) - 0.7 I (0-5) > 0.
    const PaperInputs u(0.0, 100.0, 50.0, 0.3);
    const std::array<double, 2> x{5.0, 2.0};
    const double q = net.heat_pump_power(0, x, u.view());
    EXPECT_NEAR(q, I * 45.0 + 0.7 * I * 5.0, 1e-9);
    EXPECT_GT(q, 0.0);
  }
  {
    // No flow: no power.
    const PaperInputs u(20.0, 0.0, 7.0, 0.0);
    const std::array<double, 2> x{45.0, 45.0};
    EXPECT_EQ(net.heat_pump_power(0, x, u.view()), 0.0);
  }
}

TEST(ZohStepper, HeatPumpEnergyOverStepIsExactIntegral) {
  const ThermalNetwork net = paper_cabin();
  const ZohStepper zoh(net, 2.0, {{100.0}});
  const PaperInputs u(20.0, 100.0, 7.0, 0.25);
  const std::array<double, 2> x{45.0, 45.0};
  // Reference: integrate Q_h(x(t)) with many fine ZOH sub-steps (Simpson).
  const int m = 200;
  const ZohStepper fine(net, 2.0 / m, {{100.0}});
  std::array<double, 2> xs = x;
  double integral = 0.0;
  double prev = net.heat_pump_power(0, xs, u.view());
  const ZohStepper half(net, 1.0 / m, {{100.0}});  // for the Simpson mid points
  for (int s = 0; s < m; ++s) {
    std::array<double, 2> mid{}, next{};
    half.step(0, xs.data(), u.view(), mid.data());
    fine.step(0, xs.data(), u.view(), next.data());
    const double qm = net.heat_pump_power(0, mid, u.view());
    const double qn = net.heat_pump_power(0, next, u.view());
    integral += (2.0 / m) / 6.0 * (prev + 4.0 * qm + qn);
    prev = qn;
    xs = next;
  }
  EXPECT_NEAR(zoh.heat_pump_energy_over_step(0, 0, x.data(), u.view()), integral, 1e-7);
}

// Two-zone cabin: front air, rear air, shared interior mass, ambient, two ports.
TEST(ThermalNetwork, TwoZoneSteadyStateMatchesHandSolvedSystem) {
  const double Cf = 12000, Cr = 10000, Cm = 60000;
  const double Gfa = 12, Gra = 10, Gfr = 30, Gfm = 40, Grm = 35;
  const double Qf = 200, Qr = 80;
  ThermalNetworkSpec s;
  s.add_dynamic_node("front", Cf)
      .add_dynamic_node("rear", Cr)
      .add_dynamic_node("mass", Cm)
      .add_boundary_node("ambient")
      .add_conductance("front", "ambient", Gfa)
      .add_conductance("rear", "ambient", Gra)
      .add_conductance("front", "rear", Gfr)
      .add_conductance("front", "mass", Gfm)
      .add_conductance("rear", "mass", Grm)
      .add_heat_source("front", Qf)
      .add_heat_source("rear", Qr)
      .add_port("front_vent", "front", "ambient")
      .add_port("rear_vent", "rear", "ambient", "front");
  const ThermalNetwork net(std::move(s));
  ASSERT_EQ(net.dynamic_node_count(), 3u);
  ASSERT_EQ(net.port_count(), 2u);
  const double vf = 60, vr = 20, Tvf = 12, Tvr = 18, Ta = 33;
  const double If = fan(vf), Ir = fan(vr);
  const std::array<double, 1> amb{Ta};
  const std::array<PortInput, 2> ports{{{vf, Tvf, 0.5}, {vr, Tvr, 1.0}}};
  const Inputs u{amb, ports};
  // Balances (unknowns Tf, Tr, Tm):
  //  front: -(Gfa+Gfr+Gfm+If) Tf + Gfr Tr + Gfm Tm = -(Gfa Ta + If Tvf + Qf)
  //  rear :  Gfr Tf - (Gra+Gfr+Grm+Ir) Tr + Grm Tm = -(Gra Ta + Ir Tvr + Qr)
  //  mass :  Gfm Tf + Grm Tr - (Gfm+Grm) Tm = 0
  const double M[3][3] = {
      {-(Gfa + Gfr + Gfm + If), Gfr, Gfm}, {Gfr, -(Gra + Gfr + Grm + Ir), Grm}, {Gfm, Grm, -(Gfm + Grm)}};
  const double r[3] = {-(Gfa * Ta + If * Tvf + Qf), -(Gra * Ta + Ir * Tvr + Qr), 0.0};
  auto det3 = [](const double a[3][3]) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  };
  const double D = det3(M);
  const std::vector<double> xs = net.steady_state(u);
  for (int c = 0; c < 3; ++c) {  // Cramer's rule
    double Mc[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Mc[i][j] = (j == c) ? r[i] : M[i][j];
    EXPECT_NEAR(xs[static_cast<std::size_t>(c)], det3(Mc) / D, 1e-9) << "component " << c;
  }
  // The ZOH map (generic n=3 path) has it as fixed point and converges to it.
  const ZohStepper zoh(net, 5.0, {{vf, vr}});
  std::array<double, 3> x{40, 40, 40};
  for (int i = 0; i < 20000; ++i) zoh.step(0, x.data(), u, x.data());
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(x[i], xs[i], 1e-8);
  // Q_h of the rear port uses the front node as return; full recirculation.
  const std::array<double, 3> xq{25, 27, 30};
  EXPECT_NEAR(net.heat_pump_power(1, xq, u), Ir * (Tvr - 25.0), 1e-9);
  EXPECT_NEAR(net.heat_pump_power(0, xq, u), If * (Tvf - 25.0) - 0.5 * If * (Ta - 25.0), 1e-9);
}

TEST(ZohStepper, ChainNetworksOfAllSizesMatchRk4) {
  // Chains of 1..6 dynamic nodes exercise every kernel (n = 1..4 unrolled, n > 4 generic)
  // and aliasing x == x_next.
  auto name = [](int i) { return std::string{'n', static_cast<char>('0' + i)}; };
  for (int n = 1; n <= 6; ++n) {
    ThermalNetworkSpec s;
    s.add_boundary_node("amb");
    for (int i = 0; i < n; ++i) s.add_dynamic_node(name(i), 5000.0 + 1000.0 * i);
    s.add_conductance("amb", name(0), 20.0);
    for (int i = 0; i + 1 < n; ++i) s.add_conductance(name(i), name(i + 1), 15.0 + i);
    s.add_heat_source(name(n - 1), 100.0);
    s.add_port("p", name(std::min(3, n - 1)), "amb");
    const ThermalNetwork net(std::move(s));
    const ZohStepper zoh(net, 3.0, {{40.0}});
    const std::array<double, 1> amb{5.0};
    const std::array<PortInput, 1> port{{{40.0, 30.0, 0.0}}};
    const Inputs u{amb, port};
    const auto nn = static_cast<std::size_t>(n);
    std::vector<double> xz(nn, 20.0), xr(nn, 20.0);
    for (int i = 0; i < 200; ++i) {
      zoh.step(0, xz.data(), u, xz.data());
      xr = rk4_integrate(net, xr, u, 3.0, 30);
    }
    for (std::size_t i = 0; i < nn; ++i) EXPECT_NEAR(xz[i], xr[i], 1e-6) << "n=" << n << " i=" << i;
    const std::vector<double> xs = net.steady_state(u);
    for (int i = 0; i < 20000; ++i) zoh.step(0, xz.data(), u, xz.data());
    for (std::size_t i = 0; i < nn; ++i) EXPECT_NEAR(xz[i], xs[i], 1e-8) << "n=" << n << " i=" << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Validation

ThermalNetworkSpec valid_spec() {
  ThermalNetworkSpec s;
  s.add_dynamic_node("cabin", kCc)
      .add_dynamic_node("mass", kCm)
      .add_boundary_node("ambient")
      .add_conductance("cabin", "ambient", kGc)
      .add_conductance("cabin", "mass", kGm)
      .add_port("vent", "cabin", "ambient");
  return s;
}

void expect_invalid(ThermalNetworkSpec s, const std::string& needle) {
  try {
    const ThermalNetwork net(std::move(s));
    ADD_FAILURE() << "expected mdp::Error mentioning '" << needle << "'";
  } catch (const mdp::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ThermalNetworkValidation, BadNetworksThrow) {
  EXPECT_NO_THROW(ThermalNetwork{valid_spec()});
  {
    auto s = valid_spec();
    s.add_dynamic_node("cabin", 1.0);
    expect_invalid(s, "duplicate node name 'cabin'");
  }
  {
    auto s = valid_spec();
    s.add_conductance("cabin", "attic", 1.0);
    expect_invalid(s, "unknown node 'attic'");
  }
  {
    auto s = valid_spec();
    s.add_port("p2", "trunk", "ambient");
    expect_invalid(s, "unknown node 'trunk'");
  }
  {
    auto s = valid_spec();
    s.nodes[1].capacity = 0.0;
    expect_invalid(s, "node 'mass'");
  }
  {
    auto s = valid_spec();
    s.nodes[0].capacity = -5.0;
    expect_invalid(s, "heat capacity");
  }
  {
    auto s = valid_spec();
    s.conductances[1].conductance = -1.0;
    expect_invalid(s, "'cabin' -- 'mass'");
  }
  {
    auto s = valid_spec();
    s.add_dynamic_node("island", 100.0);
    expect_invalid(s, "dynamic node 'island' has no path");
  }
  {
    // Zero conductance does not count as a path.
    auto s = valid_spec();
    s.add_dynamic_node("island", 100.0).add_conductance("island", "ambient", 0.0);
    expect_invalid(s, "'island'");
  }
  {
    ThermalNetworkSpec s;
    s.add_dynamic_node("a", 1.0);
    expect_invalid(s, "no boundary node");
  }
  {
    auto s = valid_spec();
    s.add_conductance("mass", "mass", 1.0);
    expect_invalid(s, "self loop");
  }
  {
    auto s = valid_spec();
    s.add_heat_source("ambient", 10.0);
    expect_invalid(s, "boundary");
  }
  {
    auto s = valid_spec();
    s.add_port("p2", "ambient", "ambient");
    expect_invalid(s, "port 'p2'");
  }
  {
    auto s = valid_spec();
    s.add_port("vent", "mass", "ambient");
    expect_invalid(s, "duplicate port name 'vent'");
  }
  {
    auto s = valid_spec();
    s.add_boundary_node("ambient2");
    s.ports[0].fresh_node.clear();
    s.add_conductance("mass", "ambient2", 1.0);
    expect_invalid(s, "fresh_node");
  }
}

TEST(ThermalNetworkValidation, BadInputsThrow) {
  const ThermalNetwork net = paper_cabin();
  const std::array<double, 2> x{20.0, 20.0};
  const std::array<double, 1> bad_flow{-1.0};
  EXPECT_THROW((void)net.A(bad_flow), mdp::Error);
  const std::array<double, 2> two_flows{1.0, 2.0};
  EXPECT_THROW((void)net.A(two_flows), mdp::Error);
  const PaperInputs bad_ar(20.0, 1.0, 10.0, 1.5);
  EXPECT_THROW((void)net.heat_pump_power(0, x, bad_ar.view()), mdp::Error);
  const PaperInputs ok(20.0, 1.0, 10.0, 0.5);
  EXPECT_THROW((void)net.heat_pump_power(3, x, ok.view()), mdp::Error);
  const std::array<double, 1> x_short{20.0};
  EXPECT_THROW((void)net.derivative(x_short, ok.view()), mdp::Error);
  EXPECT_THROW(ZohStepper(net, 0.0, {{1.0}}), mdp::Error);
  EXPECT_THROW(ZohStepper(net, 1.0, {}), mdp::Error);
  const ZohStepper zoh(net, 1.0, {{1.0}});
  const std::array<double, 1> missing{2.0};
  EXPECT_FALSE(zoh.find_flow_index(missing).has_value());
  EXPECT_THROW((void)zoh.flow_index(missing), mdp::Error);
}

}  // namespace
