// ParameterSet and declare_param, the one way controllers (and solvers) declare parameters: a YAML
// key with a default and bounds, values set by position brought inside the bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mdp/param_config.hpp"

namespace mdp {
namespace {

TEST(ParameterSet, DeclareReadsTheKeyOrTheDefault) {
  const auto node = ConfigNode::load_string("gain: 2.5\nsteps: 7\n", "p.yaml");
  ParameterSet s;
  const auto gain = declare_param(s, node, {"gain", 1.0, 0.0, 5.0, false, "a gain"});
  const auto steps = declare_param(s, node, {"steps", 3, 1, 10, true, "a count"});
  const auto offset = declare_param(s, node, {"offset", 0.5, -1, 1, false, ""});  // absent: the default
  EXPECT_EQ(s.value(gain), 2.5);
  EXPECT_EQ(s.value(steps), 7);
  EXPECT_EQ(s.value(offset), 0.5);
  EXPECT_EQ(s.names(), (std::vector<std::string>{"gain", "steps", "offset"}));
  EXPECT_EQ(s[steps].describe_range(), "whole numbers 1 to 10");
}

TEST(ParameterSet, RangesReadAsAPersonWouldSayThem) {
  const double inf = std::numeric_limits<double>::infinity(), tiny = std::numeric_limits<double>::min();
  EXPECT_EQ((Parameter{"a", 1, tiny, inf, false, ""}.describe_range()), "any positive number");
  EXPECT_EQ((Parameter{"a", 1, tiny, 1, false, ""}.describe_range()), "above 0 to 1");
  EXPECT_EQ((Parameter{"a", 1, 0, inf, false, ""}.describe_range()), "at least 0");
  EXPECT_EQ((Parameter{"a", 1, -inf, inf, true, ""}.describe_range()), "any whole number");
}

TEST(ParameterSet, DeclareRefusesAValueOutsideTheBoundsAtItsPosition) {
  auto error_of = [](const std::string& yaml, Parameter p) {
    ParameterSet s;
    try {
      declare_param(s, ConfigNode::load_string(yaml, "p.yaml"), std::move(p));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("gain: 7\n", {"gain", 1.0, 0.0, 5.0, false, ""}).find("p.yaml:1:7: gain:"), std::string::npos);
  EXPECT_NE(error_of("steps: 2.5\n", {"steps", 3, 1, 10, true, ""}).find("p.yaml:1:8: steps:"), std::string::npos);
}

TEST(ParameterSet, AssignBringsValuesInsideTheBoundsAndChecksTheCount) {
  ParameterSet s;
  s.add({"gain", 1.0, 0.0, 5.0, false, ""});
  s.add({"steps", 3, 1, 10, true, ""});
  s.add_admitted({"offset", 4.0, -1, 1, false, ""});  // a default from elsewhere, brought inside
  EXPECT_EQ(s.value(2), 1.0);
  s.assign(std::vector<double>{9.0, 4.6, -3.0});
  EXPECT_EQ(s.values(), (std::vector<double>{5.0, 5.0, -1.0}));
  EXPECT_THROW(s.assign(std::vector<double>{1.0}), Error);
  EXPECT_THROW(s.assign(std::vector<double>{std::nan(""), 1.0, 0.0}), NumericError);
  EXPECT_EQ(s.values(), (std::vector<double>{5.0, 5.0, -1.0}));  // a refused assignment changes nothing
}

}  // namespace
}  // namespace mdp
