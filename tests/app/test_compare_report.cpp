// `mdp compare` on a problem that is not the cabin (issue 16): Mountain Car's report comes from its
// own `report:` section (rows ranked by return, its KPI columns, its trajectory plot, no cabin
// plot); rows of one run included in another (--include); a bad report section fails at load.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

std::filesystem::path mountain_car() { return source_dir() / "examples/mountaincar/mountaincar.yaml"; }

/// Every stage mountaincar.yaml's experiment declares (its learning-rate study included; only the
/// sanitizer builds leave the study out).
std::string mc_args(const std::filesystem::path& out) {
  return fmt::format(
      "compare {} --out {} --quick --seeds 1 --threads 2{} --set solver.episodes={} "
      "--set scenarios.test.count=5",
      quote(mountain_car()), quote(out), sanitized() ? " --no-alpha" : "", sanitized() ? 20 : 100);
}

std::map<std::string, json> rows_of(const json& j) {
  std::map<std::string, json> out;
  for (const auto& c : j["controllers"]) out[c["name"].get<std::string>()] = c;
  return out;
}

/// The table rows of table.md: the first cell of each line after the header that starts with `head`.
std::vector<std::string> table_rows(const std::string& md, const std::string& head) {
  const auto lines = lines_of(md);
  auto h = std::find_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.rfind(head, 0) == 0; });
  std::vector<std::string> out;
  if (h == lines.end() || h + 1 == lines.end()) return out;
  for (auto it = h + 2; it != lines.end() && it->rfind("| ", 0) == 0; ++it) out.push_back(trim(split(*it, '|')[1]));
  return out;
}

TEST(CompareReport, MountainCarReportsItsOwnFigures) {
  TempDir tmp("mc");
  const auto out = tmp / "out";
  const auto r = run_mdp(mc_args(out));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["rank_by"], "return");
  EXPECT_EQ(j["problem"], "mountain-car");
  auto rows = rows_of(j);
  for (const char* n : {"rl", "rl-seed1", "coast", "full-throttle"}) EXPECT_TRUE(rows.count(n)) << n;
  EXPECT_EQ(rows["coast"]["kind"], "controller");
  // Its declared study runs at its own scale (alpha per tiling, 0.1 ... 1.0).
  if (!sanitized()) {
    const auto alpha = json::parse(slurp(out / "alpha.json"));
    ASSERT_EQ(alpha.size(), 6u);
    EXPECT_EQ(alpha.front()["alpha"], 0.1);
    EXPECT_EQ(alpha.back()["alpha"], 1.0);
  }
  // Its objective is the return (a mean reward of -1 a step could never move a tuning): the
  // energy-pumping law's tuned gain shortens the climb on the test starts too.
  EXPECT_EQ(j["objective"]["figure"], "return");
  EXPECT_EQ(j["objective"]["direction"], "max");
  ASSERT_TRUE(rows.count("pump") && rows.count("pump@tuned"));
  EXPECT_EQ(rows["pump@tuned"]["kind"], "tuned");
  EXPECT_GT(rows["pump@tuned"]["return"].get<double>(), rows["pump"]["return"].get<double>());
  const auto tuned = slurp(out / "tuned" / "pump.yaml");
  EXPECT_NE(tuned.find("return on"), std::string::npos) << tuned;
  EXPECT_EQ(rows["rl"]["kind"], "learned_mean");
  // Every step costs -1: the per-step mean is -1 for every row, so the score of the mean reward is
  // undefined and left out; the return is minus the steps.
  for (const auto& [name, c] : rows) {
    EXPECT_DOUBLE_EQ(c["mean_reward"].get<double>(), -1.0) << name;
    EXPECT_FALSE(c.contains("normalised_score")) << name;
    EXPECT_NEAR(c["return"].get<double>(), -c["steps"].get<double>(), 1e-9) << name;
  }
  const auto md = slurp(out / "table.md");
  const std::string head = "| agent | return | steps to the goal (or the cap) | final position |";
  const auto order = table_rows(md, head);
  ASSERT_FALSE(order.empty()) << md;
  for (std::size_t i = 1; i < order.size(); ++i)
    EXPECT_LE(rows[order[i - 1]]["return"].get<double>(), rows[order[i]]["return"].get<double>()) << order[i];
  EXPECT_EQ(md.find("comfort"), std::string::npos) << md;
  EXPECT_NE(md.find("(R: return)"), std::string::npos) << md;
  // Its plots: the learning curve of its panels and its own trajectory; none of the cabin's.
  const auto plots = out / "plots";
  for (const char* p : {"learning_curve", "from-the-valley"}) {
    EXPECT_TRUE(std::filesystem::exists(plots / (std::string(p) + ".gp"))) << p;
    EXPECT_TRUE(std::filesystem::exists(plots / (std::string(p) + ".dat"))) << p;
  }
  for (const char* p : {"cooldown", "warmup"}) EXPECT_FALSE(std::filesystem::exists(plots / (std::string(p) + ".gp")));
  const auto gp = slurp(plots / "learning_curve.gp");
  EXPECT_NE(gp.find("sarsa-lambda learning curve"), std::string::npos) << gp;
  EXPECT_NE(gp.find("'return per episode'"), std::string::npos) << gp;
  const auto tr = slurp(plots / "from-the-valley.gp");
  EXPECT_NE(tr.find("From the valley floor: position -0.5, velocity 0"), std::string::npos) << tr;
  EXPECT_NE(tr.find("set xlabel 'step'"), std::string::npos) << tr;
  EXPECT_EQ(tr.find("set object 1 rect"), std::string::npos) << "no band declared";
  EXPECT_EQ(lines_of(slurp(plots / "from-the-valley.dat")).size(), 1u + 400u) << "steps: 400, a header line";

  // --front needs the problem to say what to sweep: an error before anything runs.
  const auto f = run_mdp(mc_args(tmp / "front") + " --front");
  EXPECT_NE(f.status, 0) << f.output;
  EXPECT_NE(f.output.find("report.front"), std::string::npos) << f.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "front" / "rl"));
}

// Rows of one run in another: run 2 has no oracle and includes run 1's; the row comes back with
// the same figures (rebuilt from scenarios.csv), marked imported. A clash or other scenarios fail.
TEST(CompareReport, IncludesRowsOfAnotherRun) {
  TempDir tmp("include");
  const auto one = tmp / "one", two = tmp / "two";
  const auto r1 = run_mdp(mc_args(one));
  ASSERT_EQ(r1.status, 0) << r1.output;
  const auto j1 = json::parse(slurp(one / "results.json"));
  auto rows1 = rows_of(j1);
  ASSERT_TRUE(rows1.count("optimal")) << "run 1 has the oracle";
  const auto r2 = run_mdp(mc_args(two) + " --no-optimal --include " + quote(one / "results.json") + ":optimal");
  ASSERT_EQ(r2.status, 0) << r2.output;
  auto rows2 = rows_of(json::parse(slurp(two / "results.json")));
  ASSERT_TRUE(rows2.count("optimal"));
  EXPECT_EQ(rows2["optimal"]["kind"], "imported");
  EXPECT_EQ(rows2["optimal"]["source"], (one / "results.json").string());
  for (const char* f : {"mean_reward", "return", "steps", "final_position"}) {
    EXPECT_DOUBLE_EQ(rows2["optimal"][f].get<double>(), rows1["optimal"][f].get<double>()) << f;
    EXPECT_DOUBLE_EQ(rows2["optimal"][std::string(f) + "_ci95"].get<double>(),
                     rows1["optimal"][std::string(f) + "_ci95"].get<double>())
        << f;
  }
  EXPECT_NE(slurp(two / "table.md").find("| optimal |"), std::string::npos);
  // A row this run has too.
  const auto clash = run_mdp(mc_args(tmp / "three") + " --include " + quote(one / "results.json") + ":coast");
  EXPECT_NE(clash.status, 0) << clash.output;
  EXPECT_NE(clash.output.find("'coast' is already a row"), std::string::npos) << clash.output;
  // Other test scenarios (another count) are refused.
  const auto other =
      run_mdp(mc_args(tmp / "four") + " --set scenarios.test.count=4 --include " + quote(one / "results.json"));
  EXPECT_NE(other.status, 0) << other.output;
  EXPECT_NE(other.output.find("scenarios"), std::string::npos) << other.output;
  // A row the file does not have.
  const auto missing = run_mdp(mc_args(tmp / "five") + " --include " + quote(one / "results.json") + ":no-such-row");
  EXPECT_NE(missing.status, 0) << missing.output;
  EXPECT_NE(missing.output.find("no-such-row"), std::string::npos) << missing.output;
}

// A report section is read strictly when the problem loads: an unknown figure, signal, state
// variable or key is an error at its FILE:LINE:COL.
TEST(CompareReport, BadReportSectionFailsAtLoad) {
  TempDir tmp("report");
  const auto base = slurp(mountain_car());
  struct Case {
    std::string from, to, message;
  };
  const std::vector<Case> cases{
      {"  table:\n", "  rank_by: retrun\n  table:\n", "unknown figure 'retrun' (did you mean 'return'?)"},
      {"signal: position\n", "signal: speed\n", "unknown signal 'speed'"},
      {"start: {position: -0.5, velocity: 0}", "start: {position: -0.5, velocity: 0, pos: 1}", "not a state variable"},
      {"start: {position: -0.5, velocity: 0}", "start: {position: -3, velocity: 0}", "position"},
      {"  table:\n", "  colour: red\n  table:\n", "colour"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.to);
    auto text = base;
    const auto at = text.find(c.from, text.find("\nreport:"));
    ASSERT_NE(at, std::string::npos);
    text.replace(at, c.from.size(), c.to);
    const auto file = tmp / "mc.yaml";
    {
      std::ofstream f(file);
      f << text;
    }
    const auto r = run_mdp("validate " + quote(file));
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(file.string() + ":"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace mdp::apptest
