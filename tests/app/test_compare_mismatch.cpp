// mdp compare --mismatch and --mpc (issue 18), end to end on a small run of the paper's cabin: a
// zero width reproduces every nominal row bit for bit, a real width changes the plants and is
// reported per level and over levels, the oracle is re-solved on each plant, the MPC rows carry
// their compute per decision, rl@randomised trains on perturbed plants, bad options are refused.
#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

json parse_json(const std::filesystem::path& f) { return json::parse(slurp(f)); }

/// scenarios.csv's lines per row name.
std::map<std::string, std::vector<std::string>> lines_by_row(const std::filesystem::path& csv) {
  std::map<std::string, std::vector<std::string>> out;
  const auto lines = lines_of(slurp(csv));
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (!lines[i].empty()) out[lines[i].substr(0, lines[i].find(','))].push_back(lines[i]);
  return out;
}

std::string small_run(const std::filesystem::path& out) {
  const int scenarios = sanitized() ? 4 : 20;
  return fmt::format(
      "compare {} --out {} --quick --seeds 1 --threads 2 --no-alpha --tune-evals 3 --parity 0 "
      "--set solver.episodes={} --set scenarios.test.count={} --set scenarios.train.count=10 "
      "--set controllers.mpc.horizon=2 --set controllers.mpc.block=1 --set controllers.mpc.terminal.hold=5 "
      "--mpc-grid 2:1,2:2",
      quote(cabin_file()), quote(out), sanitized() ? 60 : 300, scenarios);
}

TEST(CompareMismatch, ZeroWidthIsNominalAndEachLevelIsReported) {
  TempDir tmp("compare-mismatch");
  const auto out = tmp / "out";
  const auto r = run_mdp(small_run(out) + " --mismatch 0,0.3");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("under plant mismatch"), std::string::npos) << r.output;

  // Width 0: the same plants as the model, so every row is the nominal one, scenario by scenario.
  const auto nominal = lines_by_row(out / "scenarios.csv");
  const auto zero = lines_by_row(out / "mismatch" / "0" / "scenarios.csv");
  const auto wide = lines_by_row(out / "mismatch" / "0.3" / "scenarios.csv");
  for (const auto* row : {"rl", "rl@tuned", "rl@randomised", "optimal", "mpc", "mpc@tuned", "bang-bang-et",
                          "bang-bang-et@tuned", "fuzzy-avg@tuned"}) {
    SCOPED_TRACE(row);
    ASSERT_TRUE(nominal.count(row)) << "no nominal row";
    EXPECT_EQ(zero.at(row), nominal.at(row));
    EXPECT_NE(wide.at(row), nominal.at(row)) << "±30 % plants must change the episodes";
  }
  std::set<std::string> names_nominal, names_wide;
  for (const auto& [k, v] : nominal) names_nominal.insert(k);
  for (const auto& [k, v] : wide) names_wide.insert(k);
  EXPECT_EQ(names_wide, names_nominal);

  // The level's results record its plants; the oracle re-solved per plant beats the worst step.
  const auto j = parse_json(out / "mismatch" / "0.3" / "results.json");
  EXPECT_EQ(j["plant"]["mismatch"], 0.3);
  EXPECT_EQ(j["plant"]["variation"].size(), 6u);
  EXPECT_FALSE(j.contains("optimal_grid_estimate")) << "the nominal grid's estimate is not this level's";
  EXPECT_NE(slurp(out / "mismatch" / "0.3" / "table.md").find("re-solved on each scenario's plant"), std::string::npos);

  // The summary over levels: one column per level, the followed rows, the plot's data.
  const auto m = parse_json(out / "mismatch.json");
  ASSERT_EQ(m["levels"].size(), 3u);
  EXPECT_EQ(m["levels"][0]["mismatch"], 0);
  EXPECT_EQ(m["levels"][2]["mismatch"], 0.3);
  for (const auto* row : {"rl", "rl@tuned", "rl@randomised", "mpc", "mpc@tuned"})
    EXPECT_TRUE(m["levels"][2]["rows"].contains(row)) << row;
  EXPECT_EQ(m["levels"][0]["rows"]["rl"], m["levels"][1]["rows"]["rl"]);
  const auto md = slurp(out / "mismatch.md");
  EXPECT_NE(md.find("| row | nominal | ±0 % | ±30 % |"), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::exists(out / "plots" / "mismatch.dat"));
  EXPECT_TRUE(std::filesystem::exists(out / "plots" / "mismatch.gp"));

  // MPC: its compute per decision and the time ratio over the 2 s step, in timing_seconds only.
  const auto n = parse_json(out / "results.json");
  const auto& d = n["timing_seconds"]["decision"];
  for (const auto* row : {"mpc", "mpc@tuned"}) {
    ASSERT_TRUE(d.contains(row)) << row;
    EXPECT_GT(d[row]["per_decision"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(d[row]["time_ratio"].get<double>(), d[row]["per_decision"].get<double>() / 2);
  }
  // mpc@tuned: the grid, on 20 training scenarios (10 here: all there are), and its file says so.
  EXPECT_NE(slurp(out / "tuned" / "mpc.yaml").find("a grid of 2 points, 3 evaluations"), std::string::npos)
      << slurp(out / "tuned" / "mpc.yaml");
  // rl@randomised trained on the largest level's plants.
  EXPECT_NE(slurp(out / "rl-randomised-0.3" / "seed1" / "resolved.yaml").find("level: 0.3"), std::string::npos);
}

TEST(CompareMismatch, WithoutFlagsNoMpcRowsAndBadOptionsAreRefused) {
  TempDir tmp("compare-mismatch-bad");
  auto refused = [&](const std::string& extra, const std::string& message) {
    const auto r = run_mdp(small_run(tmp / "out") + " " + extra);
    EXPECT_NE(r.status, 0) << extra;
    EXPECT_NE(r.output.find(message), std::string::npos) << extra << ":\n" << r.output;
  };
  refused("--mismatch 0.99", "between 0 and 0.95");
  refused("--mismatch 0.1,0.1", "--mismatch 0.1: the level is listed twice");
  refused("--mismatch 0.1 --mpc-grid 5:10", "--mpc-grid 5:10: expected HORIZON:BLOCK");
  refused("--mismatch 0.1 --mpc-grid 5", "--mpc-grid 5: expected HORIZON:BLOCK");
  const auto mc = source_dir() / "examples/mountaincar/mountaincar.yaml";
  const auto r = run_mdp(fmt::format("compare {} --out {} --quick --mismatch 0.1", quote(mc), quote(tmp / "mc")));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("needs a `plant_variation:` section"), std::string::npos) << r.output;

  // No --mpc, no --mismatch: the problem's mpc controller is not a row.
  const auto plain = run_mdp(small_run(tmp / "plain").substr(0, small_run(tmp / "plain").find(" --mpc-grid")) +
                             " --no-tune --no-optimal");
  ASSERT_EQ(plain.status, 0) << plain.output;
  const auto rows = lines_by_row(tmp / "plain" / "scenarios.csv");
  EXPECT_FALSE(rows.count("mpc"));
  EXPECT_TRUE(rows.count("bang-bang-et"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "plain" / "mismatch.md"));
}

}  // namespace
}  // namespace mdp::apptest
