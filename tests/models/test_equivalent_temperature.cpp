#include "mdp/models/equivalent_temperature.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include "mdp/error.hpp"

namespace {

using mdp::models::EquivalentTemperatureModel;

TEST(EquivalentTemperature, StillAirBranchIsMeanOfAirAndRadiant) {
  const EquivalentTemperatureModel et;
  EXPECT_DOUBLE_EQ(et(30.0, 20.0, 0.0), 25.0);
  EXPECT_DOUBLE_EQ(et(45.0, 45.0, 0.5), 45.0);
  EXPECT_DOUBLE_EQ(et(10.0, 40.0, 0.99), 25.0);
}

TEST(EquivalentTemperature, BoundaryAtOneLitrePerSecondTakesFirstBranch) {
  const EquivalentTemperatureModel et;
  EXPECT_DOUBLE_EQ(et.air_speed(1.0), 0.1);
  EXPECT_DOUBLE_EQ(et(30.0, 20.0, 1.0), 25.0);
  // Just above: second branch, Te = 0.55*30 + 0.45*20 + (0.24 - 0.75 sqrt(v))/1.7 * 6.5.
  const double v = 1.0000001 * 0.1;
  EXPECT_NEAR(et(30.0, 20.0, 1.0000001), 16.5 + 9.0 + (0.24 - 0.75 * std::sqrt(v)) / 1.7 * 6.5, 1e-12);
}

TEST(EquivalentTemperature, ForcedAirBranchAtHandPoints) {
  const EquivalentTemperatureModel et;
  // v_i = 100 l/s -> 10 m/s: (0.24 - 0.75*sqrt(10)) / 1.7 * (36.5 - 24)
  //   sqrt(10) = 3.16227766016838 -> 0.24 - 2.37170824512628 = -2.13170824512628
  //   / 1.7 = -1.25394602654487; * 12.5 = -15.6743253318109
  //   0.55*24 + 0.45*26 = 13.2 + 11.7 = 24.9  ->  Te = 9.2256746681891
  EXPECT_NEAR(et(24.0, 26.0, 100.0), 9.2256746681891, 1e-10);
  // v_i = 40 l/s -> 4 m/s: (0.24 - 1.5)/1.7 * (36.5 - 20) = -1.26/1.7*16.5 = -12.2294117647059
  //   0.55*20 + 0.45*30 = 11 + 13.5 = 24.5 -> Te = 12.2705882352941
  EXPECT_NEAR(et(20.0, 30.0, 40.0), 12.2705882352941, 1e-10);
  // Air at skin temperature: the velocity term vanishes.
  EXPECT_NEAR(et(36.5, 30.0, 50.0), 0.55 * 36.5 + 0.45 * 30.0, 1e-12);
}

TEST(EquivalentTemperature, ParametersAreHonoured) {
  EquivalentTemperatureModel et;
  et.clothing_clo = 1.0;
  et.flow_to_air_speed = 0.05;  // divisor 20
  // 40 l/s -> 2 m/s: (0.24 - 0.75 sqrt 2)/2 * (36.5 - 20)
  EXPECT_NEAR(et(20.0, 30.0, 40.0), 24.5 + (0.24 - 0.75 * std::sqrt(2.0)) / 2.0 * 16.5, 1e-12);
  EXPECT_DOUBLE_EQ(et(20.0, 30.0, 2.0), 25.0);  // 0.1 m/s -> first branch
  EXPECT_NO_THROW(et.validate());
  et.clothing_clo = -1.0;
  EXPECT_THROW(et.validate(), mdp::Error);
}

TEST(EquivalentTemperature, EvaluateOverSpans) {
  const EquivalentTemperatureModel et;
  const std::array<double, 3> ta{24.0, 30.0, 20.0}, tr{26.0, 20.0, 30.0}, v{100.0, 1.0, 40.0};
  std::array<double, 3> out{};
  et.evaluate(ta, tr, v, out);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(out[i], et(ta[i], tr[i], v[i]));
  std::array<double, 2> small{};
  EXPECT_THROW(et.evaluate(ta, tr, v, small), mdp::Error);
}

}  // namespace
