// Logs of a problem with exogenous signals (the EV cabin's vehicle speed, examples/cabin/ev.yaml):
// the signal's column drives the replay, held between samples like the inputs, so the replay of an
// episode's log is the episode itself; a fit of the speed-dependent glass film recovers the
// constants the log was made with; bad signal cells are FILE:LINE errors.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "../common/error_of.hpp"
#include "mdp/optim/fit.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/run_log.hpp"

namespace mdp::test {
namespace {

const std::string kFit =
    "fit={parameters: {transition.glass_film_b: [2, 40], transition.cabin_glass_conductance: {range: [1, 50], scale: "
    "log}}, outputs: {T_c: {sigma: 0.1}, T_g: {sigma: 0.1}}}";

class FitSignals : public ::testing::Test {
 protected:
  void SetUp() override { register_all_plugins(registry); }
  std::shared_ptr<const Problem> load(std::vector<std::string> sets = {}) {
    std::vector<Override> ov{parse_override(kFit), parse_override("scenarios.test.count=1")};
    for (const auto& s : sets) ov.push_back(parse_override(s));
    return Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/ev.yaml", registry, std::move(ov));
  }
  Registry registry;
};

/// One test scenario of `p` through `steps` steps of a varying action sequence, as a log: every
/// input and the speed at each step's start, the start state in the first row, then T_c and T_g.
struct EpisodeLog {
  std::string csv;
  std::vector<std::vector<double>> states;  ///< at each row
};

EpisodeLog episode_log(const Problem& p, int steps) {
  auto ep = p.make_episode(1);
  p.reset(ep, p.test_scenarios()[0]);
  EpisodeLog out;
  out.csv = "time";
  for (const auto& n : p.actions().names()) out.csv += "," + n;
  out.csv += ",v_car";
  for (const auto& n : p.state_space().names()) out.csv += "," + n;
  out.csv += "\n";
  const std::size_t tc = p.state_space().index("T_c"), tg = p.state_space().index("T_g");
  std::size_t a = 0;
  for (int k = 0; k <= steps; ++k) {
    if (k < steps) a = (static_cast<std::size_t>(k) / 12 * 37 + 5) % p.actions().size();  // a new action every minute
    out.states.push_back(ep.x);
    out.csv += fmt::format("{}", k * p.dt());
    for (double v : p.actions().values(a)) out.csv += fmt::format(",{}", v);
    out.csv += fmt::format(",{}", ep.signals[0]);  // what the next step holds
    for (std::size_t i = 0; i < ep.x.size(); ++i)
      out.csv += k == 0 || i == tc || i == tg ? fmt::format(",{}", ep.x[i]) : std::string(",");
    out.csv += "\n";
    if (k < steps) p.step(ep, a);
  }
  return out;
}

std::vector<double> replayed(const Problem& p, const RunLog& log, const std::vector<double>& x0) {
  const auto& outs = p.fit()->outputs;
  std::vector<double> pred(log.rows() * outs.size()), work;
  auto replay = p.make_replay();
  EXPECT_TRUE(replay_log(p, *replay, log, x0, outs, pred, work));
  return pred;
}

TEST_F(FitSignals, TheReplayOfAnEpisodesLogIsTheEpisode) {
  const auto p = load();
  ASSERT_EQ(p->signals().names(), std::vector<std::string>{"v_car"});
  const auto e = episode_log(*p, 120);
  const auto log = parse_run_log(e.csv, "ev.csv", *p);
  ASSERT_EQ(log.signal_dims, 1u);
  const auto pred = replayed(*p, log, e.states[0]);
  const std::size_t tc = p->state_space().index("T_c"), tg = p->state_space().index("T_g");
  double spread = 0;
  for (std::size_t r = 0; r < log.rows(); ++r) {
    EXPECT_NEAR(pred[2 * r], e.states[r][tc], 1e-9) << "row " << r;
    EXPECT_NEAR(pred[2 * r + 1], e.states[r][tg], 1e-9) << "row " << r;
    spread = std::max(spread, std::fabs(log.signals_at(r)[0] - log.signals_at(0)[0]));
  }
  EXPECT_GT(spread, 5.0) << "the drive cycle's speed changes over the log";
  // The column is what drives it: a standing car cools the glass otherwise.
  auto standing = log;
  std::fill(standing.signals.begin(), standing.signals.end(), 0.0);
  const auto still = replayed(*p, standing, e.states[0]);
  double moved = 0;
  for (std::size_t r = 0; r < log.rows(); ++r) moved = std::max(moved, std::fabs(still[2 * r + 1] - pred[2 * r + 1]));
  EXPECT_GT(moved, 0.05);
}

TEST_F(FitSignals, AFitThroughTheSignalRecoversTheGlassFilm) {
  // The glass film h = 1.163 (4 + b sqrt(v_car)): b is determined only through the logged speed.
  const auto truth = load({"transition.glass_film_b=14", "transition.cabin_glass_conductance=11"});
  const auto p = load();
  const auto e = episode_log(*truth, 180);
  const auto log = parse_run_log(e.csv, "ev.csv", *p);
  optim::FitOptions o;
  o.starts = 2;
  o.max_evals = 600;
  const auto r = optim::fit_logs(*p, {log}, o);
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_NEAR(r.parameters[0].estimate, 14, 1e-3);
  EXPECT_NEAR(r.parameters[1].estimate, 11, 1e-3);
  EXPECT_TRUE(r.parameters[0].determined);
  EXPECT_LT(r.errors[0].rmse, 1e-5);
}

/// A CSV as rows of cells, and back.
using Table = std::vector<std::vector<std::string>>;
Table cells_of(const std::string& csv) {
  Table t;
  std::size_t a = 0;
  for (std::size_t b; (b = csv.find('\n', a)) != std::string::npos; a = b + 1) {
    t.emplace_back();
    const auto line = csv.substr(a, b - a);
    for (std::size_t c = 0, d;; c = d + 1) {
      d = line.find(',', c);
      t.back().push_back(line.substr(c, d == std::string::npos ? std::string::npos : d - c));
      if (d == std::string::npos) break;
    }
  }
  return t;
}
std::string csv_of(const Table& t) {
  std::string s;
  for (const auto& row : t) s += fmt::format("{}\n", fmt::join(row, ","));
  return s;
}

TEST_F(FitSignals, BadSignalCellsNameFileAndLine) {
  const auto p = load();
  const auto good = cells_of(episode_log(*p, 3).csv);
  const std::size_t speed = 6;  // time, five inputs, then v_car
  ASSERT_EQ(good[0][speed], "v_car");
  const auto error_with = [&](std::size_t row, const std::string& value) {
    auto t = good;
    t[row][speed] = value;
    return error_of([&] { parse_run_log(csv_of(t), "ev.csv", *p); });
  };
  auto e = error_with(3, "50");
  EXPECT_NE(e.find("ev.csv:4: column 'v_car': 50 is outside the signal's declared bounds [0, 40]"), std::string::npos)
      << e;
  e = error_with(3, "fast");
  EXPECT_NE(e.find("ev.csv:4: column 'v_car': 'fast' is not a finite number"), std::string::npos) << e;
  e = error_with(1, "");
  EXPECT_NE(e.find("ev.csv:2: column 'v_car': the first row needs a value"), std::string::npos) << e;
  e = error_with(0, "speed");
  EXPECT_NE(e.find("ev.csv:1: column 'speed' names nothing in the problem"), std::string::npos) << e;
  auto without = good;
  for (auto& row : without) row.erase(row.begin() + static_cast<std::ptrdiff_t>(speed));
  e = error_of([&] { parse_run_log(csv_of(without), "ev.csv", *p); });
  EXPECT_NE(e.find("ev.csv:1: no column for the exogenous signal 'v_car'"), std::string::npos) << e;
  // An empty speed later on is the previous row's, as an empty input is.
  auto held = good;
  held[3][speed] = "";
  const auto log = parse_run_log(csv_of(held), "ev.csv", *p);
  EXPECT_EQ(log.signals_at(2)[0], log.signals_at(1)[0]);
}

}  // namespace
}  // namespace mdp::test
