// The learners' features can name components of the problem's declared observation
// (`features: {NAME: {observation: COMPONENT}}`): each becomes the sensor or expression feature it
// is, and tiles like any other feature.
#include <gtest/gtest.h>

#include "common.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/features.hpp"
#include "mdp/rl/td_solver.hpp"

namespace mdp::rl {
namespace {

const std::string paper = std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml";
const std::string observed = R"(
observation:
  sensors: {et: {min: -10, max: 70}}
  features: {dT: {expr: "T_c - T_m", min: -50, max: 50}}
  last_action: true
  time_left: true
)";

std::shared_ptr<const Problem> load(const std::string& extra, const std::string& features) {
  std::vector<Override> ov = {parse_override("solver.features=" + features)};
  return Problem::load_string(read_file(paper) + extra, "paper.yaml", test::registry(), ov,
                              std::filesystem::path(paper).parent_path());
}

std::string error_loading(const std::string& extra, const std::string& features) {
  try {
    load(extra, features)->make_solver();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ObservationFeatures, ComponentsBecomeTheirSensorOrExpression) {
  const auto p = load(observed,
                      "{seen_et: {observation: et}, seen_dT: {observation: dT}, seen_vi: {observation: "
                      "last_v_i}, seen_tc: {observation: T_c}}");
  const auto s = p->make_solver();
  const auto& f = dynamic_cast<const TdSolver&>(*s).config().features;
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], (FeatureSpec{"seen_et", true, "et"}));
  EXPECT_EQ(f[1], (FeatureSpec{"seen_dT", false, "T_c - T_m"}));
  EXPECT_EQ(f[2], (FeatureSpec{"seen_vi", false, "v_i"}));
  EXPECT_EQ(f[3], (FeatureSpec{"seen_tc", false, "T_c"}));
}

TEST(ObservationFeatures, UnknownComponentsTimeAndMissingSectionsAreErrors) {
  auto e = error_loading(observed, "{x: {observation: ett}}");
  EXPECT_NE(e.find("solver.features.x.observation"), std::string::npos) << e;
  EXPECT_NE(e.find("'ett' is not in the problem's observation"), std::string::npos) << e;
  e = error_loading(observed, "{x: {observation: time_left}}");
  EXPECT_NE(e.find("time_left cannot be tiled"), std::string::npos) << e;
  e = error_loading("", "{x: {observation: et}}");
  EXPECT_NE(e.find("declares no observation"), std::string::npos) << e;
}

}  // namespace
}  // namespace mdp::rl
