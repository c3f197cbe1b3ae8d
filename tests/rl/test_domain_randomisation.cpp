// Domain randomisation (solver.plant_variation): each training episode on one of the problem's
// perturbed plants. At width 0 the plants are the model itself, so the training is the nominal one
// weight for weight; at a real width it differs, and the same seed gives the same learner.
#include <gtest/gtest.h>

#include "common.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/q_function.hpp"

namespace mdp::rl {
namespace {

std::shared_ptr<const Problem> cabin(std::vector<std::string> sets) {
  sets.push_back("solver.episodes=30");
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", test::registry(), ov);
}

std::vector<double> trained_weights(const Problem& p, const std::string& name) {
  const auto dir = test::temp_dir(name);
  auto t = test::train_options(1);
  t.eval_every = 15;
  train_to_dir(p, dir, t);
  return load_policy_file(p, dir / "policy.bin")->weights;
}

TEST(DomainRandomisation, WidthZeroIsTheNominalTrainingAndAWidthChangesIt) {
  auto nominal = cabin({});
  auto zero = cabin({"solver.plant_variation={level: 0, plants: 8}"});
  auto wide = cabin({"solver.plant_variation={level: 0.3, plants: 8}"});
  const auto w_nominal = trained_weights(*nominal, "dr-nominal");
  EXPECT_EQ(trained_weights(*zero, "dr-zero"), w_nominal);
  const auto w_wide = trained_weights(*wide, "dr-wide");
  EXPECT_NE(w_wide, w_nominal);
  EXPECT_EQ(trained_weights(*wide, "dr-wide-again"), w_wide);
  EXPECT_NE(wide->make_solver()->schedule().size(), 0u);
}

TEST(DomainRandomisation, NeedsTheProblemsVariationAndAValidWidth) {
  auto bad = [](std::vector<std::string> sets) {
    try {
      cabin(std::move(sets));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto e = bad({"solver.plant_variation={level: 1.5}"});
  EXPECT_NE(e.find("solver.plant_variation.level"), std::string::npos) << e;
  e = bad({"solver.plant_variation={level: 0.1, plant: 3}"});
  EXPECT_NE(e.find("plant"), std::string::npos) << e;
  auto mc = [&] {
    try {
      test::mountain_car({"solver.plant_variation={level: 0.1}"});
    } catch (const Error& x) {
      return std::string(x.what());
    }
    return std::string("no error");
  }();
  EXPECT_NE(mc.find("needs the problem's top-level `plant_variation:` section"), std::string::npos) << mc;
}

}  // namespace
}  // namespace mdp::rl
