// Model calibration: logs are read strictly (FILE:LINE for every bad case), the replay agrees
// with the transition's own step and with the closed-form response of one RC node, and the fit
// recovers known constants, flags what the data cannot determine or separate, survives failing
// simulations, and its 95 % intervals cover the truth at their nominal rate over noise seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "../common/error_of.hpp"
#include "fit_problem.hpp"
#include "mdp/optim/fit.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/run_log.hpp"

namespace mdp::test {
namespace {

const std::string kFit3 = R"(  parameters:
    transition.nodes.0.capacity_factor: {range: [2, 40], scale: log}
    transition.conductances.0.conductance: {range: [5, 150], scale: log}
    transition.heat_sources.0.power: [0, 600]
  outputs:
    T_c: {sigma: 0.2}
  initial:
    T_m: {from: T_c}
)";

class FitTest : public ::testing::Test {
 protected:
  void SetUp() override { register_all_plugins(registry); }
  std::shared_ptr<const Problem> load(const std::string& fit, std::vector<Override> ov = {}) {
    return Problem::load_string(fit_problem(fit), "fit.yaml", registry, std::move(ov));
  }
  /// The small case's "true" plant: capacity factor 11.3, shell conductance 31.5 W/K, solar gain 222 W.
  std::shared_ptr<const Problem> load_truth() {
    return load(kFit3, {parse_override("transition.nodes.0.capacity_factor=11.3"),
                        parse_override("transition.conductances.0.conductance=31.5"),
                        parse_override("transition.heat_sources.0.power=222")});
  }
  Registry registry;
};

/// A log of a proportional-like drive: flows and vent temperatures off the action set.
std::string drive_csv(std::size_t rows, double interval, const std::vector<double>& t_c, double t_amb = 5) {
  std::string s = "time,v_i,T_i,A_r,T_amb,T_c\n";
  for (std::size_t r = 0; r < rows; ++r) {
    const double flow = 100 - 99 * std::exp(-static_cast<double>(r) / 40.0);
    const double vent = r < rows / 2 ? 55.5 : 12.25;
    s += fmt::format("{},{},{},1,{},{}\n", interval * static_cast<double>(r), std::max(1.0, 5 * std::round(flow / 5)),
                     vent, t_amb, r < t_c.size() ? fmt::format("{}", t_c[r]) : std::string("5"));
  }
  return s;
}

/// Simulated T_c of `csv` on `p` (T_m starting at T_c's first value), plus Gaussian noise.
std::vector<double> simulate_tc(const Problem& p, const std::string& csv, double sigma, std::uint64_t seed) {
  const auto log = parse_run_log(csv, "sim.csv", p);
  FitOutput out{"T_c", FitOutput::Source::state, 0, 1.0, ""};
  std::vector<double> pred(log.rows()), work;
  const double t0 = log.column("T_c")->values[0];
  const std::vector<double> x0{t0, t0, log.column("T_amb")->values[0]};
  auto replay = p.make_replay();
  EXPECT_TRUE(replay_log(p, *replay, log, x0, std::span<const FitOutput>(&out, 1), pred, work));
  Rng rng(seed);
  for (std::size_t r = 1; r < pred.size(); ++r) {  // Box-Muller (std:: distributions are not portable)
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    pred[r] += sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  return pred;
}

TEST_F(FitTest, BadLogsNameFileAndLine) {
  const auto p = load(kFit3);
  auto err = [&](const std::string& csv) { return error_of([&] { parse_run_log(csv, "run.csv", *p); }); };
  const std::string head = "time,v_i,T_i,A_r,T_amb,T_c\n";
  EXPECT_NE(err(head + "0,1,20,1,5,5\n2,1,20,1,5,5\n1,1,20,1,5,5\n").find("run.csv:4: time 1 s is not after"),
            std::string::npos);
  EXPECT_NE(err(head + "0,1,20,1,5,5\n0,1,20,1,5,5\n").find("run.csv:3: time 0 s is not after"), std::string::npos);
  EXPECT_NE(err("time,v_i,T_i,A_r,T_amb,T_cabin\n0,1,20,1,5,5\n").find("run.csv:1: column 'T_cabin' names nothing"),
            std::string::npos);
  EXPECT_NE(err(head + "0,1,20,1,5,5\n1,1,abc,1,5,5\n").find("run.csv:3: column 'T_i': 'abc' is not a finite number"),
            std::string::npos);
  EXPECT_NE(err(head + "0,1,20,1,5,nan\n1,1,20,1,5,5\n").find("run.csv:2: column 'T_c': 'nan'"), std::string::npos);
  EXPECT_NE(err(head + "0,1,20,1,5,5\n1,120,20,1,5,5\n")
                .find("run.csv:3: column 'v_i': 120 is outside the problem's "
                      "declared bounds [1, 100]"),
            std::string::npos);
  EXPECT_NE(err(head + "0,1,20,1,5\n").find("run.csv:2: 5 cells, the header has 6"), std::string::npos);
  EXPECT_NE(err("time,v_i,T_i,T_amb,T_c\n0,1,20,5,5\n").find("run.csv:1: no column for the input 'A_r'"),
            std::string::npos);
  EXPECT_NE(err(head + "0,,20,1,5,5\n1,1,20,1,5,5\n").find("run.csv:2: column 'v_i': the first row needs a value"),
            std::string::npos);
  // An output every value of which is missing: the fit refuses the log, naming it.
  const auto log = parse_run_log("# a comment\n" + head + "0,1,20,1,5,5\n1,1,20,1,5,\n2,1,20,1,5,\n", "run.csv", *p);
  EXPECT_NE(
      error_of([&] { optim::fit_logs(*p, {log}, {}); }).find("run.csv:2: every value of the output 'T_c' is missing"),
      std::string::npos);
  // Empty input cells hold the previous value, as a logger holds its last sample.
  EXPECT_EQ(log.inputs_at(2)[0], 1.0);
}

TEST_F(FitTest, ReplayMatchesTheStepAndTheClosedForm) {
  const auto p = load(kFit3);
  // Action-set values over dt: the replay is the transition's own exact step.
  auto ep = p->make_episode();
  const std::vector<double> x0{30, 20, 5};
  p->reset(ep, x0);
  const std::size_t a = 37 % p->actions().size();
  p->step(ep, a);
  std::vector<double> next(3);
  auto replay = p->make_replay();
  replay->advance(x0, p->actions().values(a), p->dt(), next);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(next[i], ep.x[i], 1e-12);
  // One node, one boundary, a flow off the action set: T(t) = T_inf + (T0 - T_inf) exp(-t / tau).
  const std::string one = R"(name: one
state: [{name: T, min: -50, max: 100}]
actions: [{name: v, values: [0, 50]}, {name: Ti, values: [10, 40]}]
dt: 1
horizon: 1
start: {type: uniform, ranges: {T: [0, 1]}}
transition:
  type: thermal-network
  nodes: [{name: air, capacity: 5000, state: T}, {name: out, boundary: true, temperature: 0}]
  conductances: [{between: [air, out], conductance: 10}]
  ports: [{name: vent, node: air, fresh: out, flow: v, vent_temperature: Ti}]
reward: {type: step-cost}
)";
  const auto q = Problem::load_string(one, "one.yaml", registry);
  auto r1 = q->make_replay();
  const double flow = 13.7, vent = 31.3, I = 1.2 * 1005 * flow / 1000, G = 10 + I;
  const double t_inf = I * vent / G, tau = 5000 / G;
  std::vector<double> y{70}, y2(1);
  for (double t : {0.37, 2.0, 45.0}) {
    r1->advance(y, std::vector<double>{flow, vent}, t, y2);
    EXPECT_NEAR(y2[0], t_inf + (70 - t_inf) * std::exp(-t / tau), 1e-9) << "after " << t << " s";
  }
}

TEST_F(FitTest, RecoversExactConstantsFromNoiseFreeLogs) {
  const auto truth = load_truth();
  const auto p = load(kFit3);
  const std::string warm = drive_csv(150, 2.0, {}, 5);
  const auto tc = simulate_tc(*truth, warm, 0.0, 1);
  const auto log = parse_run_log(drive_csv(150, 2.0, tc, 5), "warm.csv", *p);
  const auto hot = simulate_tc(*truth, drive_csv(150, 2.0, {}, 35), 0.0, 1);
  const auto log2 = parse_run_log(drive_csv(150, 2.0, hot, 35), "hot.csv", *p);
  optim::FitOptions o;
  o.starts = 3;
  const auto r = optim::fit_logs(*p, {log, log2}, o);
  ASSERT_EQ(r.parameters.size(), 3u);
  EXPECT_NEAR(r.parameters[0].estimate, 11.3, 1e-4);
  EXPECT_NEAR(r.parameters[1].estimate, 31.5, 1e-3);
  EXPECT_NEAR(r.parameters[2].estimate, 222, 1e-2);
  EXPECT_LT(r.errors[0].rmse, 1e-5);
}

TEST_F(FitTest, FlagsWhatTheRunsCannotDetermineOrSeparate) {
  // The reward's weight does not touch T_c: undetermined. Solar and occupants heat the same node:
  // only their sum is determined, and the pair is named.
  const std::string fit = R"(  parameters:
    transition.conductances.0.conductance: {range: [5, 150], scale: log}
    transition.heat_sources.0.power: [0, 600]
    transition.heat_sources.1.power: [0, 600]
    reward.energy_weight: [1000, 100000]
  outputs:
    T_c: {sigma: 0.2}
  initial:
    T_m: {from: T_c}
)";
  const auto p = load(fit);
  const auto tc = simulate_tc(*p, drive_csv(150, 2.0, {}, 5), 0.2, 3);
  const auto log = parse_run_log(drive_csv(150, 2.0, tc, 5), "warm.csv", *p);
  optim::FitOptions o;
  o.starts = 2;
  o.max_evals = 600;
  const auto r = optim::fit_logs(*p, {log}, o);
  EXPECT_TRUE(r.parameters[0].determined);
  EXPECT_FALSE(r.parameters[1].determined);
  EXPECT_FALSE(r.parameters[2].determined);
  EXPECT_FALSE(r.parameters[3].determined);
  EXPECT_TRUE(std::isnan(r.parameters[3].ci_lo));
  bool named = false;
  for (const auto& w : r.warnings)
    named =
        named || (w.find("transition.heat_sources.0.power and transition.heat_sources.1.power") != std::string::npos &&
                  w.find("not separable") != std::string::npos);
  EXPECT_TRUE(named);
}

TEST_F(FitTest, FailingSimulationsScoreWorstAndTheSearchGoesOn) {
  // Conductances below 0 make the network invalid: those evaluations fail, the fit does not.
  const std::string fit = R"(  parameters:
    transition.conductances.0.conductance: [-40, 60]
  outputs:
    T_c: {sigma: 0.2}
  initial:
    T_m: {from: T_c}
)";
  const auto p = load(fit, {parse_override("transition.conductances.0.conductance=30")});
  const auto tc = simulate_tc(*p, drive_csv(150, 2.0, {}, 5), 0.0, 1);
  const auto q = load(fit);
  const auto log = parse_run_log(drive_csv(150, 2.0, tc, 5), "warm.csv", *q);
  optim::FitOptions o;
  o.starts = 4;
  o.seed = 2;
  const auto r = optim::fit_logs(*q, {log}, o);
  EXPECT_GT(r.failed_evals, 0);
  EXPECT_NEAR(r.parameters[0].estimate, 30, 1e-3);
}

TEST_F(FitTest, IntervalsCoverTheTruthAtTheirRate) {
  // 50 noise seeds of a 300 s log: each parameter's 95 % interval covers the truth in 44-50 fits
  // (binomial(50, 0.95) falls below 44 with probability 1.2 %). 50 fits: too slow under
  // the sanitizers, which the other tests here cover.
  if (const char* v = std::getenv("MDP_SANITIZED"); v && std::string(v) == "1") GTEST_SKIP() << "sanitized tree";
  const auto truth = load_truth();
  const double true_values[3] = {11.3, 31.5, 222};
  const auto p = load(kFit3);
  const std::string drive = drive_csv(150, 2.0, {}, 5);
  int covered[3] = {0, 0, 0};
  const int seeds = 50;
  for (int s = 0; s < seeds; ++s) {
    auto tc = simulate_tc(*truth, drive, 0.2, 100 + s);
    tc[0] = simulate_tc(*truth, drive, 0.0, 0)[0];  // (the start is known: T_c starts from its first value)
    const auto log = parse_run_log(drive_csv(150, 2.0, tc, 5), "warm.csv", *p);
    optim::FitOptions o;
    o.starts = 1;
    o.max_evals = 400;
    const auto r = optim::fit_logs(*p, {log}, o);
    for (int j = 0; j < 3; ++j) {
      const auto& q = r.parameters[j];
      ASSERT_TRUE(q.determined) << "seed " << 100 + s;
      covered[j] += q.ci_lo <= true_values[j] && true_values[j] <= q.ci_hi;
    }
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_GE(covered[j], 44) << "parameter " << j;
    EXPECT_LE(covered[j], 50) << "parameter " << j;
  }
}

/// `sigma`-noise of an AR(1) process with coefficient `phi` added to a noise-free T_c (row 0 kept).
std::vector<double> with_ar1_noise(std::vector<double> tc, double sigma, double phi, std::uint64_t seed) {
  Rng rng(seed);
  double e = 0;
  for (std::size_t r = 1; r < tc.size(); ++r) {  // stationary: innovations of sd sigma sqrt(1 - phi^2)
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    e = r == 1 ? sigma * z : phi * e + sigma * std::sqrt(1 - phi * phi) * z;
    tc[r] += e;
  }
  return tc;
}

TEST_F(FitTest, BootstrapIntervalsAgreeOnWhiteNoiseAndWidenOnCorrelatedNoise) {
  // Residual blocks (one 300 s log: 149 compared rows, blocks of 5): with independent noise the
  // bootstrap and the Gauss-Newton intervals estimate the same spread; with AR(1) noise (phi 0.9)
  // the Gauss-Newton interval, which assumes independent residuals, is too narrow and the blocks,
  // which keep the neighbours' correlation, give a wider one.
  const auto truth = load_truth();
  const auto p = load(kFit3);
  const std::string drive = drive_csv(150, 2.0, {}, 5);
  const auto clean = simulate_tc(*truth, drive, 0.0, 0);
  optim::FitOptions o;
  o.starts = 1;
  o.max_evals = 400;
  o.bootstrap = 30;
  o.threads = 2;
  const auto fit = [&](const std::vector<double>& tc, int threads) {
    auto q = o;
    q.threads = threads;
    return optim::fit_logs(*p, {parse_run_log(drive_csv(150, 2.0, tc, 5), "warm.csv", *p)}, q);
  };
  const auto white = fit(with_ar1_noise(clean, 0.2, 0.0, 5), 2);
  EXPECT_EQ(white.bootstrap.method, "residual blocks");
  EXPECT_EQ(white.bootstrap.block_length, 5);
  EXPECT_EQ(white.bootstrap.replicates + white.bootstrap.failed, 30);
  EXPECT_GE(white.bootstrap.replicates, 28);
  const auto correlated = fit(with_ar1_noise(clean, 0.2, 0.9, 5), 2);
  for (std::size_t j = 0; j < 3; ++j) {
    const auto& w = white.parameters[j];
    const double ratio = (w.boot_hi - w.boot_lo) / (w.ci_hi - w.ci_lo);
    std::printf("%s: bootstrap/GN width %.3f white, %.3f AR(1)\n", w.key.c_str(), ratio,
                (correlated.parameters[j].boot_hi - correlated.parameters[j].boot_lo) /
                    (correlated.parameters[j].ci_hi - correlated.parameters[j].ci_lo));
    EXPECT_GT(ratio, 0.5) << w.key;
    EXPECT_LT(ratio, 1.6) << w.key;
    EXPECT_LT(w.boot_lo, w.estimate);
    EXPECT_GT(w.boot_hi, w.estimate);
    const auto& c = correlated.parameters[j];
    EXPECT_GT((c.boot_hi - c.boot_lo) / (c.ci_hi - c.ci_lo), 1.25) << c.key;
  }
}

TEST_F(FitTest, BootstrapResamplesLogsWhenThereAreEnoughAndSaysWhyNot) {
  const auto truth = load_truth();
  const auto p = load(kFit3);
  std::vector<RunLog> logs;
  for (int k = 0; k < 10; ++k) {  // ten 80 s runs at ambients 5-32 degC: 39 compared rows each, blocks of 3
    const double amb = 5 + 3 * k;
    const auto tc = simulate_tc(*truth, drive_csv(40, 2.0, {}, amb), 0.2, 40 + k);
    logs.push_back(parse_run_log(drive_csv(40, 2.0, tc, amb), fmt::format("run{}.csv", k), *p));
  }
  optim::FitOptions o;
  o.starts = 1;
  o.max_evals = 300;
  o.bootstrap = 12;
  o.threads = 2;
  const auto r = optim::fit_logs(*p, logs, o);
  EXPECT_EQ(r.bootstrap.method, "logs");
  EXPECT_EQ(r.bootstrap.blocks, 10);
  EXPECT_GE(r.bootstrap.replicates, 11);
  for (const auto& q : r.parameters) {
    EXPECT_TRUE(std::isfinite(q.boot_lo)) << q.key;
    EXPECT_LE(q.boot_lo, q.boot_hi) << q.key;
  }
  // Replicates run side by side, each from its own seed: one thread gives the same intervals.
  o.threads = 1;
  const auto serial = optim::fit_logs(*p, logs, o);
  for (std::size_t j = 0; j < r.parameters.size(); ++j) {
    EXPECT_EQ(serial.parameters[j].boot_lo, r.parameters[j].boot_lo);
    EXPECT_EQ(serial.parameters[j].boot_hi, r.parameters[j].boot_hi);
  }
  const auto few = optim::fit_logs(*p, {logs[0], logs[1]}, o);  // 2 logs of 13 blocks: neither
  EXPECT_TRUE(few.bootstrap.method.empty());
  EXPECT_NE(few.bootstrap.reason.find("too little data: 2 logs"), std::string::npos) << few.bootstrap.reason;
  EXPECT_TRUE(std::isnan(few.parameters[0].boot_lo));
}

}  // namespace
}  // namespace mdp::test
