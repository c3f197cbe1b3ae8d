// MPC on a problem with exogenous signals (the EV cabin's drive-cycle speed): `forecast: perfect`
// plans on the scenario's own future signals, `forecast: hold` on the signals now held; each
// against an independent enumeration of every held action on a copy of the real episode.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mpc_fixture.hpp"

namespace mdp::mpc {
namespace {

std::shared_ptr<const Problem> ev(Registry& reg, const std::string& controllers) {
  return Problem::load(testing::example("cabin/ev.yaml"), reg, {parse_override("controllers=" + controllers)});
}

// The best action held for `steps` steps from `real` (a copy of it: the true future, or held signals),
// by enumeration; ties to the lowest index, as the search breaks them.
std::pair<std::size_t, double> enumerate(const Problem& p, const Episode& real, int steps, bool hold) {
  std::size_t best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < p.actions().size(); ++a) {
    Episode e = real;
    e.hold_signals = hold;
    double v = 0.0;
    for (int k = 0; k < steps && !e.terminated; ++k) v += p.step(e, a).reward;
    if (v > best_value) {
      best_value = v;
      best = a;
    }
  }
  return {best, best_value};
}

TEST(MpcSignals, PerfectForecastAndHeldSignalsAgainstEnumeration) {
  Registry reg;
  register_all_plugins(reg);
  const auto p = ev(reg,
                    "{perfect: {type: mpc, horizon: 6, block: 6, forecast: perfect}, "
                    "held: {type: mpc, horizon: 6, block: 6, forecast: hold}}");
  auto perfect = testing::controller(*p, "perfect");
  auto held = testing::controller(*p, "held");
  Episode ep = p->make_episode(1);
  int compared = 0, forecasts_differ = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    p->reset(ep, p->test_scenarios()[i]);
    for (int t = 0; t < 60 && !ep.terminated; ++t) {
      const auto obs = p->observe(ep);
      if (t % 6 == 0) {
        const auto [a_p, v_p] = enumerate(*p, ep, 6, false);
        const auto [a_h, v_h] = enumerate(*p, ep, 6, true);
        EXPECT_EQ(perfect->act(obs), a_p) << "scenario " << i << " step " << t;
        EXPECT_NEAR(perfect->last_value(), v_p, 1e-9 * (1 + std::fabs(v_p)));
        EXPECT_EQ(held->act(obs), a_h) << "scenario " << i << " step " << t;
        EXPECT_NEAR(held->last_value(), v_h, 1e-9 * (1 + std::fabs(v_h)));
        forecasts_differ += std::fabs(v_p - v_h) > 1e-9;
        ++compared;
      }
      p->step(ep, (static_cast<std::size_t>(t) * 37 + i) % p->actions().size());  // some varied driving
    }
  }
  EXPECT_EQ(compared, 40);
  EXPECT_GT(forecasts_differ, 10);  // the speed does change over half a minute of a drive cycle
}

TEST(MpcSignals, ResetAtSamplesTheSignalsAtThatStep) {
  Registry reg;
  register_all_plugins(reg);
  const auto p = ev(reg, "{m: {type: mpc, horizon: 2, block: 2}}");
  Episode real = p->make_episode(1), root = p->make_episode(1);
  p->reset(real, p->test_scenarios()[3]);
  for (int t = 0; t < 25; ++t) p->step(real, 0);
  p->reset_at(root, std::vector<double>(p->test_scenarios()[3]), 25);
  EXPECT_EQ(root.t, 25);
  EXPECT_EQ(root.signals, real.signals);
  EXPECT_THROW(p->reset_at(root, p->test_scenarios()[3], p->horizon() + 1), Error);
  // Held signals stay at their values over any number of steps.
  root.hold_signals = true;
  const auto now = root.signals;
  for (int t = 0; t < 30; ++t) p->step(root, 5);
  EXPECT_EQ(root.signals, now);
}

TEST(MpcSignals, BadSettingsNameTheKey) {
  Registry reg;
  register_all_plugins(reg);
  auto error = [&](const std::string& c) {
    try {
      ev(reg, "{m: {type: mpc, " + c + "}}");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("forecast: oracle").find("controllers.m.forecast"), std::string::npos);
  EXPECT_NE(error("method: relaxation").find("controllers.m.method"), std::string::npos);
  // An observation without the scenario's draws cannot be forecast perfectly.
  const auto p = ev(reg, "{m: {type: mpc, horizon: 2, block: 2}}");
  auto m = testing::controller(*p, "m");
  Episode ep = p->make_episode(1);
  p->reset(ep, p->test_scenarios()[0]);
  auto obs = p->observe(ep);
  obs.draws = {};
  EXPECT_THROW(m->act(obs), Error);
}

}  // namespace
}  // namespace mdp::mpc
