// What the learners can be told (issue 14, section 2): epsilon and alpha schedules, per-group step
// sizes (tiles[k].alpha_scale) and tile coding over derived features and sensor outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>

#include <fmt/format.h>

#include "common.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/schedule.hpp"
#include "mdp/rl/td_learner.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::rl {
namespace {

const std::string source = MDP_SOURCE_DIR;

// The text without the solver's `tune:` block (a search space over the file's own keys, which the
// edits below change).
std::string without_tune(std::string text) {
  const auto at = text.find("\n  tune:\n");
  if (at == std::string::npos) return text;
  auto end = at + 9;
  while (text.compare(end, 4, "    ") == 0) end = text.find('\n', end) + 1;
  return text.erase(at + 1, end - at - 1);
}

// A problem file's text with `from` replaced by `to` (exactly once), loaded as NAME.yaml.
std::shared_ptr<const Problem> edited(const std::string& file, const std::string& from, const std::string& to,
                                      std::vector<std::string> sets = {}) {
  std::string text = without_tune(read_file(source + "/" + file));
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw std::runtime_error("edited(): '" + from + "' is not in " + file + " exactly once");
  text.replace(at, from.size(), to);
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  const auto dir = std::filesystem::path(source + "/" + file).parent_path();
  return Problem::load_string(text, std::filesystem::path(file).stem().string() + ".yaml", test::registry(), ov, dir);
}

// Mountain Car with its `epsilon: 0` line replaced by `line` (e.g. an epsilon schedule map).
std::shared_ptr<const Problem> mc_epsilon(const std::string& line, std::vector<std::string> sets = {}) {
  return edited("examples/mountaincar/mountaincar.yaml", "  epsilon: 0\n", line + "\n", std::move(sets));
}

const LearningConfig& config_of(const Solver& s) { return dynamic_cast<const TdSolver&>(s).config(); }

// The message of the ConfigError loading throws (empty when it loads).
template <class F>
std::string load_error(F&& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// FILE:LINE:COL then the field.
void expect_positioned(const std::string& message, const std::string& file, const std::string& field,
                       const std::string& words) {
  EXPECT_TRUE(std::regex_search(message, std::regex(file + ":[0-9]+:[0-9]+: " + field)))
      << "want " << file << ":LINE:COL: " << field << ", got: " << message;
  EXPECT_NE(message.find(words), std::string::npos) << "want '" << words << "' in: " << message;
}

// --- schedules ------------------------------------------------------------------------------------

TEST(Schedules, LinearHandComputed) {
  // start 1, end 0 over 0.5 of 10 episodes: n = 5, e / 5 of the way at episode e, then 0.
  auto p = mc_epsilon("  epsilon: {schedule: linear, start: 1, end: 0, over: 0.5}", {"solver.episodes=10"});
  const auto s = p->make_solver();
  const auto& c = config_of(*s);
  const double want[] = {1.0, 0.8, 0.6, 0.4, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (long e = 0; e < 10; ++e) EXPECT_NEAR(c.epsilon_at(e), want[e], 1e-15) << e;
  EXPECT_EQ(c.epsilon_at(5), 0.0);  // exactly the end from episode n on
  ASSERT_EQ(s->schedule().size(), 1u);
  EXPECT_EQ(s->schedule()[0].episode, 5);
  EXPECT_EQ(s->schedule()[0].label, "ε linear decay 1 → 0 ends");
}

TEST(Schedules, LinearWhereTheFractionRounds) {
  // over 0.25 of 10 episodes is 2.5 episodes: rounded (half away from zero) to n = 3.
  const auto s = mc_epsilon("  epsilon: {schedule: linear, start: 0.3, end: 0, over: 0.25}", {"solver.episodes=10"})
                     ->make_solver();
  const auto& c = config_of(*s);
  EXPECT_NEAR(c.epsilon_at(0), 0.3, 1e-15);
  EXPECT_NEAR(c.epsilon_at(1), 0.2, 1e-15);
  EXPECT_NEAR(c.epsilon_at(2), 0.1, 1e-15);
  EXPECT_EQ(c.epsilon_at(3), 0.0);
  EXPECT_EQ(s->schedule()[0].episode, 3);
}

TEST(Schedules, ExponentialHandComputed) {
  // start 1, end 0.01 over 0.5 of 10 episodes: 0.01^(e/5) = 10^(-0.4 e) for e < 5, then 0.01.
  const auto s =
      mc_epsilon("  epsilon: {schedule: exponential, start: 1, end: 0.01, over: 0.5}", {"solver.episodes=10"})
          ->make_solver();
  const auto& c = config_of(*s);
  const double want[] = {1.0, 0.3981071705534972, 0.15848931924611134, 0.0630957344480193, 0.025118864315095794};
  for (long e = 0; e < 5; ++e) EXPECT_NEAR(c.epsilon_at(e), want[e], 1e-15) << e;
  for (long e = 5; e < 10; ++e) EXPECT_EQ(c.epsilon_at(e), 0.01) << e;
}

TEST(Schedules, StepAtExactEpisodeBoundaries) {
  // at 0.25 and 0.5 of 10 episodes: switches at round(2.5) = 3 and 5.
  const auto s =
      mc_epsilon("  epsilon: {schedule: step, values: [0.3, 0.2, 0.1], at: [0.25, 0.5]}", {"solver.episodes=10"})
          ->make_solver();
  const auto& c = config_of(*s);
  const double want[] = {0.3, 0.3, 0.3, 0.2, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1};
  for (long e = 0; e < 10; ++e) EXPECT_EQ(c.epsilon_at(e), want[e]) << e;
  const auto ev = s->schedule();
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].episode, 3);
  EXPECT_EQ(ev[0].label, "ε 0.3 → 0.2");
  EXPECT_EQ(ev[1].episode, 5);
  EXPECT_EQ(ev[1].label, "ε 0.2 → 0.1");
}

TEST(Schedules, AlphaScheduleIsPerEpisodeAndPerTiling) {
  // alpha linear 0.5 -> 0.1 over all 4 episodes, divided by Mountain Car's 8 tilings.
  auto p = test::mountain_car(
      {"solver.alpha={schedule: linear, start: 0.5, end: 0.1, over: 1}", "solver.episodes=4", "solver.eval_every=2"});
  const auto s = p->make_solver();
  const auto& c = config_of(*s);
  EXPECT_NEAR(c.alpha_at(0), 0.5 / 8, 1e-16);
  EXPECT_NEAR(c.alpha_at(1), 0.4 / 8, 1e-16);
  EXPECT_NEAR(c.alpha_at(3), 0.2 / 8, 1e-16);
  EXPECT_EQ(c.settings.alpha, c.alpha_at(0));
  EXPECT_TRUE(s->schedule().empty());  // the decay ends with the run: nothing to mark inside it
  // The training uses alpha_at(e) for episode e: the same as a learner stepped by hand.
  const auto dir = test::temp_dir("alpha-sched");
  train_to_dir(*p, dir, test::train_options(1));
  TdLearner l(*p, c.coder(*p), c.settings, TdAlgorithm::sarsa);
  const std::uint64_t base = derive_seed(p->solver_seed(), 1);
  Rng starts(derive_seed(base, 1)), explore(derive_seed(base, 2));
  Episode ep = p->make_episode(derive_seed(base, 3));
  std::vector<double> x0(2);
  for (long e = 0; e < 4; ++e) {
    l.set_alpha(c.alpha_at(e));
    p->sample_start(starts, x0);
    l.run_episode(ep, x0, c.epsilon_at(e), explore);
  }
  EXPECT_EQ(load_policy_file(*p, dir / "policy.bin")->weights, l.weights());
}

TEST(Schedules, OldKeysAreAStepScheduleByteForByte) {
  // The paper's exploration keys against the same schedule written in the new step form: the same
  // policy.bin (description included) and learning curve, on the paper's cabin and on Mountain Car.
  const std::string old_keys = "  epsilon: 0.16\n  epsilon_until: 0.95\n  epsilon_after: 0\n";
  const std::string step = "  epsilon: {schedule: step, values: [0.16, 0], at: [0.95]}\n";
  const std::vector<std::string> sets = {"solver.episodes=40", "solver.eval_every=20"};
  auto a = edited("examples/cabin/paper.yaml", old_keys, old_keys, sets);
  auto b = edited("examples/cabin/paper.yaml", old_keys, step, sets);
  EXPECT_EQ(a->make_solver()->schedule()[0].episode, 38);  // round(0.95 * 40)
  EXPECT_EQ(a->make_solver()->schedule()[0].label, b->make_solver()->schedule()[0].label);
  const auto da = test::temp_dir("old-keys-a"), db = test::temp_dir("old-keys-b");
  auto t = test::train_options(2);
  t.eval_every = 20;
  train_to_dir(*a, da, t);
  train_to_dir(*b, db, t);
  EXPECT_EQ(read_file(da / "policy.bin"), read_file(db / "policy.bin"));
  EXPECT_EQ(read_file(da / "learning_curve.csv"), read_file(db / "learning_curve.csv"));
  // epsilon_until_episode is the step schedule at that episode.
  auto m1 = test::mountain_car(
      {"solver.epsilon=0.2", "solver.epsilon_until_episode=7", "solver.epsilon_after=0.05", "solver.episodes=12"});
  auto m2 = mc_epsilon("  epsilon: {schedule: step, values: [0.2, 0.05], at: [0.5833]}", {"solver.episodes=12"});
  const auto d1 = test::temp_dir("old-keys-m1"), d2 = test::temp_dir("old-keys-m2");
  train_to_dir(*m1, d1, test::train_options(3));
  train_to_dir(*m2, d2, test::train_options(3));
  EXPECT_EQ(read_file(d1 / "policy.bin"), read_file(d2 / "policy.bin"));
  EXPECT_EQ(read_file(d1 / "learning_curve.csv"), read_file(d2 / "learning_curve.csv"));
}

TEST(Schedules, ParametersAreTheScheduleFields) {
  auto p = mc_epsilon("  epsilon: {schedule: linear, start: 0.3, end: 0.01, over: 0.5}",
                      {"solver.alpha={schedule: exponential, start: 0.5, end: 0.05, over: 0.8}"});
  const auto params = p->make_solver()->parameters();
  for (const char* name : {"epsilon.start", "epsilon.end", "epsilon.over", "alpha.start", "alpha.end", "alpha.over",
                           "lambda", "gamma", "episodes"})
    EXPECT_TRUE(params.find(name)) << name;
  EXPECT_FALSE(params.find("epsilon_until"));  // the old keys belong to a plain epsilon
  EXPECT_EQ(params[*params.find("epsilon.start")].value, 0.3);
  EXPECT_EQ(params[*params.find("alpha.over")].value, 0.8);
  EXPECT_GT(params[*params.find("alpha.end")].min, 0.0);  // exponential: end > 0
  // Each is the key `--set solver.NAME=` sets, and its range is what the key accepts.
  for (const auto& q : params) {
    if (q.name.find('.') == std::string::npos) continue;
    auto with = [&](double v) {
      return mc_epsilon("  epsilon: {schedule: linear, start: 0.3, end: 0.01, over: 0.5}",
                        {"solver.alpha={schedule: exponential, start: 0.5, end: 0.05, over: 0.8}",
                         fmt::format("solver.{}={}", q.name, v)});
    };
    EXPECT_NO_THROW(with(q.value)) << q.name;
    if (std::isfinite(q.max)) {
      EXPECT_EQ(config_of(*with(q.max)->make_solver()).parameters()[*params.find(q.name)].value, q.max) << q.name;
      EXPECT_THROW(with(q.max + 1), ConfigError) << q.name;
    }
    EXPECT_THROW(with(q.min > 0 && q.min < 1e-300 ? 0.0 : q.min - 1), ConfigError) << q.name;
  }
}

TEST(Schedules, BadDeclarationsFailWithPositions) {
  const std::string f = "mountaincar.yaml";
  auto bad = [&](const std::string& line, const std::string& field, const std::string& words) {
    expect_positioned(load_error([&] { mc_epsilon(line); }), f, field, words);
  };
  bad("  epsilon: {schedule: cosine, start: 0.3, end: 0}", "solver.epsilon.schedule", "linear");
  bad("  epsilon: {schedule: linear, start: 0.3, end: 0, over: 0}", "solver.epsilon.over", "");
  bad("  epsilon: {schedule: linear, start: 0.3, end: 0, over: 1.5}", "solver.epsilon.over", "");
  bad("  epsilon: {schedule: linear, start: -0.1, end: 0}", "solver.epsilon.start", "");
  bad("  epsilon: {schedule: exponential, start: 0.3, end: 0}", "solver.epsilon.end", "end > 0");
  bad("  epsilon: {schedule: step, values: [0.3, 0.2, 0.1], at: [0.5, 0.5]}", "solver.epsilon.at", "strictly");
  bad("  epsilon: {schedule: step, values: [0.3, 0.2], at: [0.2, 0.5]}", "solver.epsilon.at", "one switch point");
  bad("  epsilon: {schedule: step, values: [0.3, 0.2], at: [0]}", "solver.epsilon.at", "");
  bad("  epsilon: {schedule: linear, start: 0.3, end: 0, ovr: 0.5}", "solver.epsilon.ovr", "");
  bad("  epsilon: {schedule: linear, start: 0.3, end: 0}\n  epsilon_after: 0", "solver.epsilon_after", "schedule");
  bad("  epsilon: 0\n  alpha_scale: 1", "solver.alpha_scale", "");
  const std::string a = "  alpha: 0.5\n";
  auto bad_alpha = [&](const std::string& text, const std::string& field, const std::string& words) {
    expect_positioned(load_error([&] { edited("examples/mountaincar/mountaincar.yaml", a, text + "\n"); }), f, field,
                      words);
  };
  bad_alpha("  alpha: {schedule: linear, start: 0.5, end: 0}", "solver.alpha.end", "");
  bad_alpha("  alpha: {schedule: step, values: [0.5, -1], at: [0.5]}", "solver.alpha.values", "");
  bad_alpha("  alpha: 0", "solver.alpha", "");
}

// --- per-group alpha ----------------------------------------------------------------------------------

TEST(AlphaScale, OneUpdateMovesEachGroupByAlphaScaleDeltaTrace) {
  // Two groups of one 1 x 1 tiling each over (position, velocity) (throttle not tiled: every action
  // shares the cell), group b with alpha_scale 0.25; alpha 0.5 per weight, gamma 0.9, lambda 0.5, w = 0.
  // Step 1 (reward -1): delta = -1 + 0.9 Q(S', A') - Q(S, A) = -1, e = 1 on each group's active cell, so
  //   w_a = 0.5 * 1 * (-1) * 1 = -0.5,  w_b = 0.5 * 0.25 * (-1) * 1 = -0.125   (every algorithm: all Q = 0)
  // Step 2 (Sarsa, replacing; the horizon bootstraps): Q = w_a + w_b = -0.625 at S1 and S2, so
  //   delta = -1 + 0.9 (-0.625) + 0.625 = -0.9375, e = 1 again (replaced), and
  //   w_a = -0.5 + 0.5 (-0.9375) = -0.96875,  w_b = -0.125 + 0.125 (-0.9375) = -0.2421875.
  const std::string tiles =
      "solver.tiles=[{name: a, tilings: 1, variables: {position: {intervals: 1}, velocity: {intervals: 1}}}, "
      "{name: b, tilings: 1, alpha_scale: 0.25, variables: {position: {intervals: 1}, velocity: {intervals: 1}}}]";
  auto run = [&](int horizon, TdAlgorithm a) {
    auto p = test::mountain_car({"horizon=" + std::to_string(horizon), tiles, "solver.alpha=0.5",
                                 "solver.alpha_per_tiling=false", "solver.gamma=0.9", "solver.lambda=0.5"});
    const auto s = p->make_solver();
    const auto& c = config_of(*s);
    TdLearner l(*p, c.coder(*p), c.settings, a);
    Rng starts(1), rng(2);
    Episode ep = p->make_episode(3);
    std::vector<double> x0(2);
    p->sample_start(starts, x0);
    l.run_episode(ep, x0, 0.0, rng);
    EXPECT_EQ(l.weights().size(), 8u);  // 4 cells per group
    std::vector<double> active;
    for (double w : l.weights())
      if (w != 0.0) active.push_back(w);
    return active;
  };
  for (auto a :
       {TdAlgorithm::sarsa, TdAlgorithm::q_lambda, TdAlgorithm::expected_sarsa, TdAlgorithm::true_online_sarsa}) {
    const auto w = run(1, a);
    ASSERT_EQ(w.size(), 2u) << algorithm_name(a);
    EXPECT_EQ(w[0], -0.5) << algorithm_name(a);
    EXPECT_EQ(w[1], -0.125) << algorithm_name(a);
  }
  const auto w = run(2, TdAlgorithm::sarsa);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0], -0.96875, 1e-15);
  EXPECT_NEAR(w[1], -0.2421875, 1e-15);
}

TEST(AlphaScale, ScaleOneIsTheDefaultAndScalesAreNotInThePolicy) {
  auto p1 = test::mountain_car({"solver.episodes=5"});
  auto p2 = test::mountain_car({"solver.episodes=5",
                                "solver.tiles=[{name: pos-vel-throttle, tilings: 8, alpha_scale: 1, variables: "
                                "{position: {min: -1.2, max: 0.5, intervals: 8}, velocity: {min: -0.07, max: 0.07, "
                                "intervals: 8}, throttle: {min: -1, max: 1, intervals: 2}}}]"});
  const auto d1 = test::temp_dir("scale1-a"), d2 = test::temp_dir("scale1-b");
  train_to_dir(*p1, d1, test::train_options(1));
  train_to_dir(*p2, d2, test::train_options(1));
  EXPECT_EQ(read_file(d1 / "policy.bin"), read_file(d2 / "policy.bin"));
  // A scale other than 1 is described (so its policy differs) and changes learning.
  auto p3 = test::mountain_car({"solver.episodes=5",
                                "solver.tiles=[{tilings: 8, alpha_scale: 0.5, variables: {position: {intervals: 8}, "
                                "velocity: {intervals: 8}, throttle: {intervals: 2}}}]"});
  EXPECT_NE(config_of(*p3->make_solver()).describe("x").find("alpha_scale group0 x0.5"), std::string::npos);
}

// --- derived features -----------------------------------------------------------------------------

std::shared_ptr<const Problem> cabin() {
  return Problem::load(source + "/examples/cabin/paper.yaml", test::registry());
}

TEST(DerivedFeatures, TilingADifferenceEqualsTilingAPrecomputedColumn) {
  auto p = cabin();
  const std::vector<FeatureSpec> specs = {{"dT", false, "T_c - T_m"}};
  FeatureEvaluator fe(specs, FeatureScope::of(*p));
  TilingGroup g{"g", 4, Offsets::asymmetric, 0, {}, 1.0};
  g.variables = {{"dT", false, -20, 20, 8, true}, {"T_amb", false, 0, 40, 7}, {"v_i", true, 1, 100, 3}};
  const TileCoder with_feature({g}, p->state_space(), p->actions(), {"dT"});
  // The same group over a state space that has the difference as a fourth column.
  auto dims = p->state_space().dims();
  dims.push_back({"dT", -50, 50, "K"});
  TilingGroup h = g;
  h.variables[0].feature = false;
  const TileCoder column({h}, StateSpace(dims), p->actions());
  ASSERT_EQ(with_feature.size(), column.size());
  Rng rng(7);
  std::vector<double> x(3), xa(4), col(4), sensors(p->sensor_names().size(), 0.0);
  std::vector<std::uint64_t> s1(4), s2(4);
  for (int k = 0; k < 2000; ++k) {
    for (std::size_t i = 0; i < 3; ++i) x[i] = p->state_space()[i].min + 50 * rng.uniform();
    x[2] = std::min(x[2], 40.0);
    fe.compute(x, sensors, p->initial_action(), xa);
    col = {x[0], x[1], x[2], x[0] - x[1]};
    EXPECT_EQ(xa, col);
    with_feature.state_part(xa, s1.data());
    column.state_part(col, s2.data());
    EXPECT_EQ(s1, s2);
  }
}

TEST(DerivedFeatures, SensorFeatureIsTheSensorsOutput) {
  auto p = cabin();
  const std::vector<FeatureSpec> specs = {
      {"et_out", true, "et"}, {"et_expr", false, "et"}, {"mix", false, "et - T_amb + 0.5 * v_i"}};
  FeatureEvaluator fe(specs, FeatureScope::of(*p));
  EXPECT_TRUE(fe.needs_sensors());
  const std::size_t et = *p->find_sensor("et"), vi = *p->actions().find_dim("v_i");
  Episode ep = p->make_episode(5);
  p->reset(ep, p->test_scenarios()[0]);
  Rng rng(9);
  std::vector<double> xa(6);
  for (int t = 0; t < 300; ++t) {
    p->observe(ep);  // the et sensor reads the state and the last action (the initial action at t = 0)
    fe.compute(ep.x, ep.sensors, ep.action, xa);
    EXPECT_EQ(xa[3], ep.sensors[et]);
    EXPECT_EQ(xa[4], ep.sensors[et]);
    EXPECT_EQ(xa[5], ep.sensors[et] - ep.x[2] + 0.5 * ep.action[vi]);
    if (p->step(ep, rng.below(p->actions().size())).terminated) break;
  }
}

// (paper.yaml declares the et feature for its search space: the edits replace that declaration)
const std::string paper_tiles = "  features:\n    et: {sensor: et}\n  tiles:\n";
const std::string paper_features =
    "  features:\n"
    "    dT: {expr: \"T_c - T_m\"}\n"
    "    et: {sensor: et}\n"
    "  tiles:\n"
    "    - name: difference\n"
    "      tilings: 4\n"
    "      alpha_scale: 0.5\n"
    "      variables:\n"
    "        dT: {min: -20, max: 20, intervals: 8}\n"
    "        et: {min: 0, max: 50, intervals: 10}\n"
    "        T_i: {min: 0, max: 60, intervals: 3}\n";

TEST(DerivedFeatures, TrainsAndItsPolicyFileReadsThemBack) {
  for (const char* type : {"sarsa-lambda", "true-online-sarsa"}) {
    std::vector<std::string> sets = {"solver.episodes=4", "solver.eval_every=2", std::string("solver.type=") + type};
    if (std::string(type) == "true-online-sarsa") sets.push_back("solver.traces=dutch");
    auto p = edited("examples/cabin/paper.yaml", paper_tiles, paper_features, sets);
    const auto s = p->make_solver();
    EXPECT_EQ(config_of(*s).coder(*p).inputs(), 5u);
    const auto dir = test::temp_dir(std::string("features-") + type);
    auto t = test::train_options(1);
    t.eval_every = 2;
    const auto r = train_to_dir(*p, dir, t);
    const std::string bytes = read_file(dir / "policy.bin");
    EXPECT_EQ(bytes[8], 2);  // header version 2: the features follow the coder
    const auto q = load_policy_file(*p, dir / "policy.bin");
    ASSERT_EQ(q->features.size(), 2u);
    EXPECT_EQ(q->features[0], (FeatureSpec{"dT", false, "T_c - T_m"}));
    EXPECT_EQ(q->features[1], (FeatureSpec{"et", true, "et"}));
    // The loaded policy acts as the trained one along a trajectory.
    GreedyPolicy loaded(q);
    Episode ep = p->make_episode(4);
    p->reset(ep, p->test_scenarios()[3]);
    for (int k = 0; k < 100; ++k) {
      const auto obs = p->observe(ep);
      const auto a = r.policy->act(obs);
      EXPECT_EQ(loaded.act(obs), a);
      EXPECT_EQ(loaded.clone()->act(obs), a);
      p->step(ep, a);
    }
    EXPECT_THROW(loaded.act_state(ep.x), Error);  // features need the observation
  }
}

TEST(DerivedFeatures, MountainCarWithAFeatureStillLearns) {
  // Nothing cabin-specific: Mountain Car's position and velocity plus a derived energy-like feature.
  auto p = edited("examples/mountaincar/mountaincar.yaml", "  tiles:\n",
                  "  features:\n    e: {expr: \"velocity * velocity * 1000 + sin(3 * position) / 400\"}\n  tiles:\n"
                  "    - {tilings: 4, variables: {e: {min: -0.003, max: 0.006, intervals: 6}, "
                  "throttle: {intervals: 2}}}\n",
                  {"solver.episodes=3"});
  const auto dir = test::temp_dir("mc-feature");
  const auto r = train_to_dir(*p, dir, test::train_options(1));
  EXPECT_EQ(r.episodes, 3);
  EXPECT_EQ(config_of(*p->make_solver()).tiles.size(), 2u);
}

TEST(DerivedFeatures, BadDeclarationsFailWithPositions) {
  const std::string f = "paper.yaml";
  auto bad = [&](const std::string& features, const std::string& field, const std::string& words) {
    const std::string text = "  features:\n" + features + "  tiles:\n";
    expect_positioned(load_error([&] { edited("examples/cabin/paper.yaml", paper_tiles, text); }), f, field, words);
  };
  bad("    dT: {expr: \"T_c - T_x\"}\n", "solver.features.dT.expr", "unknown name 'T_x'");
  bad("    dT: {expr: \"T_c - \"}\n", "solver.features.dT.expr", "T_c - ");
  bad("    dT: {expr: \"T_c = 3\"}\n", "solver.features.dT.expr", "assignment");
  bad("    dT: {expr: \"T_c, T_m\"}\n", "solver.features.dT.expr", "");
  bad("    T_m: {expr: \"T_c - T_m\"}\n", "solver.features.T_m", "shadow the state variable");
  bad("    v_i: {expr: \"T_c\"}\n", "solver.features.v_i", "shadow the action dimension");
  bad("    e: {sensor: etx}\n", "solver.features.e.sensor", "unknown sensor 'etx'");
  bad("    e: {sensor: et, expr: \"T_c\"}\n", "solver.features.e", "either");
  bad("    e: {sensor: et, scale: 2}\n", "solver.features.e.scale", "");
  // A feature in a tiling group needs its bounds.
  const std::string no_bounds =
      "  features:\n    d: {expr: \"T_c - T_m\"}\n  tiles:\n"
      "    - {tilings: 2, variables: {d: {intervals: 4}}}\n";
  expect_positioned(load_error([&] { edited("examples/cabin/paper.yaml", paper_tiles, no_bounds); }), f,
                    "solver.tiles.*variables.d", "min and max");
}

TEST(DerivedFeatures, NonFiniteFeaturesStopAndNothingRandomIsAvailable) {
  auto p = cabin();
  FeatureEvaluator fe({{"bad", false, "1 / (T_c - T_c)"}}, FeatureScope::of(*p));
  std::vector<double> xa(4), s(p->sensor_names().size(), 0.0);
  const std::vector<double> x = {20, 20, 5};
  EXPECT_THROW(fe.compute(x, s, p->initial_action(), xa), NumericError);
  // muparser's functions are pure (sin, exp, abs, min, sum, ...): no random-number function to call.
  EXPECT_THROW(FeatureEvaluator({{"r", false, "rnd()"}}, FeatureScope::of(*p)), Error);
  EXPECT_NO_THROW(
      FeatureEvaluator({{"f", false, "abs(T_c - 22) + min(T_m, T_amb) + (T_c > 30 ? 1 : 0)"}}, FeatureScope::of(*p)));
}

TEST(DerivedFeatures, EvaluatorsAreOwnedNotShared) {
  // Each learner and policy compiles its own parsers over its own buffer: two evaluators of the same
  // features give the same values however their calls interleave (nothing mutable is shared).
  auto p = cabin();
  const std::vector<FeatureSpec> specs = {{"dT", false, "T_c - T_m"}};
  FeatureEvaluator a(specs, FeatureScope::of(*p)), b(specs, FeatureScope::of(*p));
  std::vector<double> xa(4), xb(4), s(p->sensor_names().size(), 0.0);
  const std::vector<double> x1 = {30, 10, 5}, x2 = {12, 20, 5};
  a.compute(x1, s, p->initial_action(), xa);
  b.compute(x2, s, p->initial_action(), xb);
  EXPECT_EQ(xa[3], 20.0);
  EXPECT_EQ(xb[3], -8.0);
  FeatureEvaluator moved(std::move(a));  // a move keeps the parsers' variables valid
  moved.compute(x2, s, p->initial_action(), xa);
  EXPECT_EQ(xa[3], -8.0);
}

}  // namespace
}  // namespace mdp::rl
