// The FLL engine: loads and is ready; outputs at recorded points match an independent Mamdani
// evaluation (min conjunction and implication, max aggregation, centroid) of the documented sets
// and rule table; the fuzzy controllers' decisions; tuned shapes; clones are independent.
#include <array>
#include <cmath>
#include <functional>
#include <thread>

#include "../common/temp_dir.hpp"
#include "cabin_fixture.hpp"
#include "mdp/controllers/fuzzy_engine.hpp"
#include "mdp/io.hpp"

namespace mdp::test {
namespace {

using controllers::FuzzyEngine;
using controllers::FuzzyNames;
using controllers::FuzzyShape;

const std::string fll = std::string(MDP_SOURCE_DIR) + "/examples/cabin/fuzzy.fll";

double ramp(double x, double start, double end) {
  if (start < end) return x <= start ? 0 : x >= end ? 1 : (x - start) / (end - start);
  return x >= start ? 0 : x <= end ? 1 : (start - x) / (start - end);
}
double trap(double x, double a, double b, double c, double d) {
  if (x < a || x > d) return 0;
  if (x >= b && x <= c) return 1;
  return x < b ? (x - a) / (b - a) : (d - x) / (d - c);
}
double tri(double x, double a, double b, double c) { return trap(x, a, b, b, c); }

/// Memberships cold/neutral/hot of an input with centre c, half-width h, ramp r.
std::array<double, 3> input_sets(double x, double c, double h, double r) {
  return {ramp(x, c - h, c - h - r), trap(x, c - h - r, c - h, c + h, c + h + r), ramp(x, c + h, c + h + r)};
}

/// Centroid of max_k min(w_k, set_k(y)) over [mn, mx] by the midpoint rule (fine grid).
double centroid(const std::array<double, 3>& w, double mn, double mx, double lo, double mid, double hi) {
  const int n = 20000;
  double num = 0, den = 0;
  for (int i = 0; i < n; ++i) {
    const double y = mn + (mx - mn) * (i + 0.5) / n;
    const double mu = std::max({std::min(w[0], trap(y, mn, mn, lo, mid)), std::min(w[1], tri(y, lo, mid, hi)),
                                std::min(w[2], trap(y, mid, hi, mx, mx))});
    num += mu * y;
    den += mu;
  }
  return num / den;
}

/// The rule table of docs/controllers.md: [T_s][T_m] -> {vent, fan}, 0 low 1 medium 2 high.
constexpr int table[3][3][2] = {{{2, 2}, {2, 2}, {2, 1}}, {{2, 0}, {1, 0}, {0, 0}}, {{0, 1}, {0, 2}, {0, 2}}};

std::array<double, 2> reference(double ts, double tm, const FuzzyShape& s = FuzzyEngine(fll, {}).shape()) {
  const auto a = input_sets(ts, s.sensor.centre, s.sensor.halfwidth, s.sensor.ramp);
  const auto b = input_sets(tm, s.mass.centre, s.mass.halfwidth, s.mass.ramp);
  std::array<double, 3> wv{}, wf{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double w = std::min(a[i], b[j]);
      wv[table[i][j][0]] = std::max(wv[table[i][j][0]], w);
      wf[table[i][j][1]] = std::max(wf[table[i][j][1]], w);
    }
  return {centroid(wv, 7, 60, s.vent.low, s.vent.medium, s.vent.high),
          centroid(wf, 1, 100, s.fan.low, s.fan.medium, s.fan.high)};
}

TEST(FuzzyEngine, LoadsAndIsReady) {
  FuzzyEngine e(fll, {});
  std::string status;
  EXPECT_TRUE(e.ready(&status)) << status;
  const auto s = e.shape();
  EXPECT_DOUBLE_EQ(s.sensor.centre, 24);
  EXPECT_DOUBLE_EQ(s.sensor.halfwidth, 1);
  EXPECT_DOUBLE_EQ(s.sensor.ramp, 1);
  EXPECT_DOUBLE_EQ(s.vent.low, 10);
  EXPECT_DOUBLE_EQ(s.vent.medium, 20);
  EXPECT_DOUBLE_EQ(s.vent.high, 30);
  EXPECT_DOUBLE_EQ(s.fan.low, 30);
  EXPECT_DOUBLE_EQ(s.fan.medium, 50);
  EXPECT_DOUBLE_EQ(s.fan.high, 70);
}

TEST(FuzzyEngine, RecordedPoints) {
  FuzzyEngine e(fll, {});
  // Centroid resolution 100 in the FLL: agree with the fine-grid reference to a fraction of a step.
  struct P {
    double ts, tm, vent, fan;  // vent and fan recorded from the closed forms of the pure cases
  };
  for (const P& p : {P{24, 24, 20.0, 20.93}, P{35, 10, 11.52, 50.0}, P{10, 10, 42.38, 79.58}, P{40, 40, 11.52, 79.58},
                     P{10, 40, 42.38, 50.0}}) {
    double v = 0, f = 0;
    e.process(p.ts, p.tm, v, f);
    EXPECT_NEAR(v, p.vent, 0.3) << p.ts << "," << p.tm;
    EXPECT_NEAR(f, p.fan, 0.3) << p.ts << "," << p.tm;
  }
  for (double ts : {0.0, 21.7, 22.5, 23.2, 24.0, 25.4, 25.9, 30.0, 50.0})
    for (double tm : {5.0, 22.3, 23.0, 24.6, 25.5, 45.0}) {
      double v = 0, f = 0;
      e.process(ts, tm, v, f);
      const auto r = reference(ts, tm);
      EXPECT_NEAR(v, r[0], 0.35) << ts << "," << tm;
      EXPECT_NEAR(f, r[1], 0.35) << ts << "," << tm;
    }
}

TEST(FuzzyEngine, SetShapeOrdersBreakpoints) {
  FuzzyEngine e(fll, {});
  auto s = e.shape();
  s.fan = {60, 40, 20};  // out of order: medium and high are raised to low
  s.sensor = {22, 2, 3};
  e.set_shape(s);
  EXPECT_DOUBLE_EQ(e.shape().fan.low, 60);
  EXPECT_DOUBLE_EQ(e.shape().fan.medium, 60);
  EXPECT_DOUBLE_EQ(e.shape().fan.high, 60);
  auto t = e.shape();
  t.fan = {20, 40, 60};
  e.set_shape(t);
  for (double ts : {15.0, 18.5, 21.0, 24.0, 27.5})
    for (double tm : {20.0, 24.0, 28.0}) {
      double v = 0, f = 0;
      e.process(ts, tm, v, f);
      const auto r = reference(ts, tm, e.shape());
      EXPECT_NEAR(v, r[0], 0.35) << ts << "," << tm;
      EXPECT_NEAR(f, r[1], 0.35) << ts << "," << tm;
    }
}

TEST(FuzzyEngine, BadFilesAreRefused) {
  const mdp::test::TempDir dir("fuzzy");
  auto text = read_file(fll);
  auto write = [&](const std::string& name, const std::string& t) {
    write_atomic(dir / name, t);
    return dir / name;
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    auto t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_THROW(
      FuzzyEngine(write("a.fll", replaced("term: hot Ramp 25.000 26.000", "term: hot Ramp 25.000 27.000")), {}), Error);
  EXPECT_THROW(
      FuzzyEngine(write("b.fll", replaced("term: medium Triangle 10.000", "term: medium Triangle 11.000")), {}), Error);
  EXPECT_THROW(FuzzyEngine(write("c.fll", replaced("InputVariable: T_m", "InputVariable: T_x")), {}), Error);
  EXPECT_THROW(FuzzyEngine(write("d.fll", "Engine: x\nInputVariable T_s\n"), {}), Error);
  FuzzyNames n;
  n.fan = "flow";
  EXPECT_THROW(FuzzyEngine(fll, n), Error);
}

TEST(FuzzyEngine, CopiesAreIndependentAcrossThreads) {
  FuzzyEngine proto(fll, {});
  std::vector<std::array<double, 2>> expect;
  for (int i = 0; i < 200; ++i) expect.push_back(reference(10 + 0.1 * i, 30 - 0.05 * i));
  auto run = [&](FuzzyEngine e, int* bad) {
    for (int rep = 0; rep < 5; ++rep)
      for (int i = 0; i < 200; ++i) {
        double v = 0, f = 0;
        e.process(10 + 0.1 * i, 30 - 0.05 * i, v, f);
        if (std::fabs(v - expect[i][0]) > 0.35 || std::fabs(f - expect[i][1]) > 0.35) ++*bad;
      }
  };
  int bad1 = 0, bad2 = 0;
  std::thread t1(run, proto, &bad1), t2(run, proto, &bad2);
  t1.join();
  t2.join();
  EXPECT_EQ(bad1, 0);
  EXPECT_EQ(bad2, 0);
}

TEST_F(CabinTest, FuzzyDecisions) {
  // Neutral cabin and mass: vent medium (20 -> 20.25) and fan low (centroid 20.9 -> 34 l/s).
  auto d = decide("fuzzy-air", 24, 24, 10);
  EXPECT_EQ(d.T_i, 20.25);
  EXPECT_EQ(d.v_i, 34);
  // The paper's stated rule: T_s hot, T_m cold -> vent low, fan medium (11.5 -> 7, 50 -> 34).
  d = decide("fuzzy-air", 35, 10, 20);
  EXPECT_EQ(d.T_i, 7);
  EXPECT_EQ(d.v_i, 34);
  // Cold and cold: high/high (42.4 -> 46.75, 79.6 -> 67).
  d = decide("fuzzy-air", 5, 5, 0);
  EXPECT_EQ(d.T_i, 46.75);
  EXPECT_EQ(d.v_i, 67);
  EXPECT_EQ(d.A_r, 1.0);  // recirculating 5 degC cabin air beats heating 0 degC outside air
  // The avg sensor reads (T_c + T_m) / 2: cold cabin with a hot mass averages to neutral.
  const auto r = reference(24, 40);
  d = decide("fuzzy-avg", 8, 40, 10);
  EXPECT_EQ(d.T_i, nearest(r[0], vents));
  EXPECT_EQ(d.v_i, nearest(r[1], fans));
}

TEST_F(CabinTest, FuzzyParametersRoundTrip) {
  auto c = problem->make_named_controller("fuzzy-et");
  auto ps = c->parameters();
  ASSERT_EQ(ps.size(), 12u);
  EXPECT_EQ(ps[*ps.find("sensor_centre")].value, 24);
  EXPECT_EQ(ps[*ps.find("fan_medium")].value, 50);
  EXPECT_EQ(ps[*ps.find("fan_low")].min, 1);
  EXPECT_EQ(ps[*ps.find("fan_low")].max, 100);
  auto v = ps.values();
  v[*ps.find("fan_low")] = 10;
  v[*ps.find("fan_medium")] = 5;  // below low: raised to 10
  c->set_parameters(v);
  const auto after = c->parameters();
  EXPECT_EQ(after[*after.find("fan_low")].value, 10);
  EXPECT_EQ(after[*after.find("fan_medium")].value, 10);
  // Setting the effective values again changes nothing.
  c->set_parameters(after.values());
  EXPECT_EQ(c->parameters().values(), after.values());
  // The clone carries the tuned shape.
  auto copy = c->clone();
  EXPECT_EQ(copy->parameters().values(), after.values());
}

}  // namespace
}  // namespace mdp::test
