// Psychrometrics against published values, within the Magnus form's accuracy (issue 26).
#include <gtest/gtest.h>

#include <cmath>

#include "mdp/models/psychrometrics.hpp"

namespace {

using mdp::models::Psychrometrics;

TEST(Psychrometrics, SaturationPressureAgainstSteamTables) {
  const Psychrometrics p;
  // Steam tables: e_s(20 degC) = 2339 Pa; the WMO Magnus constants give 2333 Pa (0.3 % low).
  EXPECT_NEAR(p.saturation_pressure(20.0), 2333.0, 1.0);
  EXPECT_NEAR(p.saturation_pressure(20.0), 2339.0, 0.005 * 2339.0);
  EXPECT_DOUBLE_EQ(p.saturation_pressure(0.0), 611.2);  // the form's anchor
  // Steam tables at 40 degC: 7384 Pa (Magnus within 1 %).
  EXPECT_NEAR(p.saturation_pressure(40.0), 7384.0, 0.01 * 7384.0);
}

TEST(Psychrometrics, SaturationHumidityRatioAt20C) {
  const Psychrometrics p;
  // ASHRAE Fundamentals (ch. 1, table 2): W_s(20 degC, 101.325 kPa) = 14.75 g/kg.
  EXPECT_NEAR(1000.0 * p.saturation_ratio(20.0), 14.7, 0.1);
}

TEST(Psychrometrics, DewPointOf20CAt50Percent) {
  const Psychrometrics p;
  // Published: 9.3 degC.
  EXPECT_NEAR(p.dew_point(p.humidity_ratio(20.0, 0.5)), 9.3, 0.1);
}

TEST(Psychrometrics, RoundTrips) {
  const Psychrometrics p;
  for (double t = -20.0; t <= 60.0; t += 7.5)
    for (double rh : {0.05, 0.3, 0.7, 1.0, 1.3}) {
      const double w = p.humidity_ratio(t, rh);
      EXPECT_NEAR(p.relative_humidity(t, w), rh, 1e-12 * rh) << t << " " << rh;
      // Saturated air's dew point is its temperature; the dew point is where rh reaches 1.
      const double tdp = p.dew_point(w);
      EXPECT_NEAR(p.relative_humidity(tdp, w), 1.0, 1e-12) << t << " " << rh;
      if (rh == 1.0) {
        EXPECT_NEAR(tdp, t, 1e-10);
      }
      if (rh != 1.0) {
        EXPECT_EQ(tdp < t, rh < 1.0);
      }
    }
}

}  // namespace
