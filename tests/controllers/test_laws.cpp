// Decisions of the bang-bang, proportional and commercial laws at hand-made cabin states, checked
// against the laws as docs/controllers.md states them (computed here independently).
#include <cmath>

#include "cabin_fixture.hpp"
#include "mdp/controller_spec.hpp"

namespace mdp::test {
namespace {

/// The flap value minimising |(T_i - T_c) - (1 - A_r)(T_amb - T_c)| (ties: less recirculation).
double min_power_flap(double t_i, double t_c, double t_amb) {
  double best = 0, best_q = 1e300;
  for (double a : {0.0, 0.5, 1.0}) {
    const double q = std::fabs((t_i - t_c) - (1 - a) * (t_amb - t_c));
    if (q < best_q) best = a, best_q = q;
  }
  return best;
}

TEST_F(CabinTest, TwelveNamedControllers) {
  const auto names = problem->controller_names();
  for (const char* law : {"bang-bang", "proportional", "commercial", "fuzzy"})
    for (const char* s : {"air", "avg", "et"})
      EXPECT_NE(std::find(names.begin(), names.end(), std::string(law) + "-" + s), names.end()) << law << "-" << s;
}

TEST_F(CabinTest, BangBangAir) {
  // Cold cabin: full fan, hottest vent; recirculating warm cabin air costs less than heating 5 degC air.
  auto d = decide("bang-bang-air", 10, 10, 5);
  EXPECT_EQ(d.v_i, 100);
  EXPECT_EQ(d.T_i, 60);
  EXPECT_EQ(d.A_r, 1.0);
  // Hot cabin, cooler outside: fresh air helps the heat pump.
  d = decide("bang-bang-air", 35, 35, 30);
  EXPECT_EQ(d.v_i, 100);
  EXPECT_EQ(d.T_i, 7);
  EXPECT_EQ(d.A_r, min_power_flap(7, 35, 30));
  EXPECT_EQ(d.A_r, 0.0);
  // Within the band (edges included): minimum fan and the vent value nearest the target.
  for (double t : {23.0, 24.0, 24.5, 25.0}) {
    d = decide("bang-bang-air", t, 20, 10);
    EXPECT_EQ(d.v_i, 1) << t;
    EXPECT_EQ(d.T_i, 20.25) << t;
    EXPECT_EQ(d.A_r, min_power_flap(20.25, t, 10)) << t;
  }
  d = decide("bang-bang-air", 25.01, 20, 10);
  EXPECT_EQ(d.v_i, 100);
  EXPECT_EQ(d.T_i, 7);
}

TEST_F(CabinTest, BangBangSensorsDiffer) {
  // avg = (T_c + T_m) / 2 = 23.5: in the band although the air alone (20) is cold.
  EXPECT_EQ(decide("bang-bang-avg", 20, 27, 10).v_i, 1);
  EXPECT_EQ(decide("bang-bang-air", 20, 27, 10).v_i, 100);
  // et at 24/24 degC: still air (last flow 1 l/s) gives ET = 24, in the band; after 100 l/s the
  // draught term makes ET about 8.3 degC, so the controller heats.
  EXPECT_EQ(decide("bang-bang-et", 24, 24, 10, 1).v_i, 1);
  const auto d = decide("bang-bang-et", 24, 24, 10, 100);
  EXPECT_EQ(d.v_i, 100);
  EXPECT_EQ(d.T_i, 60);
}

TEST_F(CabinTest, ProportionalFanCurve) {
  for (double t : {0.0, 10.0, 14.0, 20.0, 22.0, 23.5, 24.0, 26.0, 30.0, 38.0, 45.0, 50.0}) {
    const auto d = decide("proportional-air", t, t, 20);
    const double e = 24 - t;
    EXPECT_EQ(d.v_i, nearest(100 - 99 * std::exp(-std::fabs(e) / 10), fans)) << t;
    EXPECT_EQ(d.T_i, e > 1 ? 60 : e < -1 ? 7 : 20.25) << t;
    EXPECT_EQ(d.A_r, min_power_flap(d.T_i, t, 20)) << t;
  }
  EXPECT_EQ(decide("proportional-air", 14, 14, 20).v_i, 67);   // 100 - 99/e = 63.6
  EXPECT_EQ(decide("proportional-air", 22, 22, 20).v_i, 34);   // 18.9
  EXPECT_EQ(decide("proportional-air", 45, 45, 20).v_i, 100);  // 87.9
}

TEST_F(CabinTest, CommercialLaw) {
  for (double t : {5.0, 14.0, 20.0, 23.0, 24.5, 27.0, 30.0, 40.0})
    for (double amb : {0.0, 10.0, 35.0}) {
      const auto d = decide("commercial-air", t, t, amb);
      const double e = 24 - t;
      const double fan = 1 + 99 * (1 - std::exp(-std::max(0.0, std::fabs(e) - 1) / 20));
      const double vent = std::clamp(24 + 4 * e + 0.3 * (24 - amb), 7.0, 60.0);
      EXPECT_EQ(d.v_i, nearest(fan, fans)) << t << " " << amb;
      EXPECT_EQ(d.T_i, nearest(vent, vents)) << t << " " << amb;
      EXPECT_EQ(d.A_r, min_power_flap(d.T_i, t, amb));
    }
  EXPECT_EQ(decide("commercial-air", 14, 14, 10).v_i, 34);  // the proportional law blows 67 here
}

TEST_F(CabinTest, CommercialNeverBlowsMoreThanProportional) {
  auto com = problem->make_named_controller("commercial-air");
  auto pro = problem->make_named_controller("proportional-air");
  for (double t = 0; t <= 50; t += 0.25) EXPECT_LE(decide(*com, t, t, 20).v_i, decide(*pro, t, t, 20).v_i) << t;
}

TEST_F(CabinTest, RecirculationRules) {
  load({"controllers.bang-bang-air.recirculation=fresh", "controllers.proportional-air.recirculation=half",
        "controllers.commercial-air.recirculation=full"});
  for (double t : {5.0, 24.0, 40.0}) {
    EXPECT_EQ(decide("bang-bang-air", t, t, 20).A_r, 0.0);
    EXPECT_EQ(decide("proportional-air", t, t, 20).A_r, 0.5);
    EXPECT_EQ(decide("commercial-air", t, t, 20).A_r, 1.0);
  }
}

TEST_F(CabinTest, ParametersDefaultsBoundsAndClamping) {
  auto c = problem->make_named_controller("bang-bang-air");
  auto ps = c->parameters();
  auto get = [&](const ParameterSet& s, const char* n) { return s[*s.find(n)]; };
  EXPECT_EQ(get(ps, "target").value, 24);
  EXPECT_EQ(get(ps, "band").value, 1);
  EXPECT_EQ(get(ps, "fan_high").value, 100);
  EXPECT_EQ(get(ps, "fan_low").value, 1);
  EXPECT_EQ(get(ps, "vent_heat").value, 60);
  EXPECT_EQ(get(ps, "vent_cool").value, 7);
  EXPECT_EQ(get(ps, "fan_high").min, 1);
  EXPECT_EQ(get(ps, "fan_high").max, 100);
  auto v = ps.values();
  v[*ps.find("band")] = 100;
  v[*ps.find("target")] = -5;
  c->set_parameters(v);
  ps = c->parameters();
  EXPECT_EQ(get(ps, "band").value, get(ps, "band").max);
  EXPECT_EQ(get(ps, "target").value, 20);
  EXPECT_THROW(c->set_parameters(std::vector<double>{1, 2}), Error);
  auto p = problem->make_named_controller("proportional-air")->parameters();
  EXPECT_EQ(get(p, "fan_scale").value, 10);
  auto k = problem->make_named_controller("commercial-air")->parameters();
  EXPECT_EQ(get(k, "fan_scale").value, 20);
  EXPECT_EQ(get(k, "dead_band").value, 1);
}

TEST_F(CabinTest, TunedParametersChangeDecisions) {
  auto c = problem->make_named_controller("bang-bang-air");
  auto ps = c->parameters();
  auto v = ps.values();
  v[*ps.find("band")] = 3;
  v[*ps.find("hold_offset")] = 10;  // hold at 34 degC -> 33.5
  c->set_parameters(v);
  const auto d = decide(*c, 22, 22, 10);
  EXPECT_EQ(d.v_i, 1);
  EXPECT_EQ(d.T_i, 33.5);
  // clone() copies the parameters and is independent afterwards.
  auto copy = c->clone();
  c->set_parameters(ps.values());
  EXPECT_EQ(decide(*copy, 22, 22, 10).T_i, 33.5);
  EXPECT_EQ(decide(*c, 22, 22, 10).v_i, 100);
}

TEST_F(CabinTest, ConfigErrorsNameTheKey) {
  try {
    load({"controllers.bang-bang-air.sensor=nose"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("controllers.bang-bang-air.sensor"), std::string::npos) << m;
    EXPECT_NE(m.find("air, avg, et"), std::string::npos) << m;
  }
  try {
    load({"controllers.fuzzy-air.recirculation=sometimes"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controllers.fuzzy-air.recirculation"), std::string::npos) << e.what();
  }
  try {
    load({"controllers.bang-bang-air.band=9"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controllers.bang-bang-air.band"), std::string::npos) << e.what();
  }
  try {
    load({"controllers.bang-bang-air.actions.flow=v_x"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not an action dimension"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mdp::test
