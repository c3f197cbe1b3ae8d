// The calibration example end to end, as a user runs it: `mdp fit` on every CSV of
// examples/calibration/ recovers the constants generate.py used (truth.json, from an independent
// RK4 simulation) within their 95 % intervals, the fitted problem loads from another folder, and
// `mdp compare --mismatch` on it evaluates every row on plants drawn from the fit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../common/temp_dir.hpp"
#include "app_util.hpp"

namespace mdp::apptest {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

TEST(Calibration, TheExampleFitCoversTheTruthAndTheFittedFileTravels) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end fit (the fit's own tests run in tests/optim)";
  const auto dir = source_dir() / "examples/calibration";
  std::vector<std::string> logs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") logs.push_back(e.path().string());
  std::sort(logs.begin(), logs.end());
  ASSERT_EQ(logs.size(), 2u);
  TempDir tmp{"calibration"};
  const auto fitted = tmp.path() / "fitted" / "cabin.yaml";
  const auto r = run_mdp(fmt::format("fit {} --logs {} --out {} --no-plots --quiet", quote(dir / "cabin.yaml"),
                                     quote(fmt::format("{}", fmt::join(logs, ","))), quote(fitted)));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto fit = read_json(fitted.parent_path() / "fit.json");
  const auto truth = read_json(dir / "truth.json");
  ASSERT_EQ(fit["parameters"].size(), truth.size());
  for (const auto& p : fit["parameters"]) {
    const std::string key = p["key"];
    ASSERT_TRUE(truth.contains(key)) << key;
    ASSERT_TRUE(p["determined"].get<bool>()) << key;
    const double v = truth[key], lo = p["ci95"][0], hi = p["ci95"][1];
    EXPECT_LE(lo, v) << key;
    EXPECT_GE(hi, v) << key;
  }
  // On its own in another folder it still loads (the fuzzy rules' and fit.json's names are absolute).
  const auto moved = tmp.path() / "elsewhere.yaml";
  fs::copy_file(fitted, moved);
  const auto v = run_mdp("validate " + quote(moved));
  EXPECT_EQ(v.status, 0) << v.output;

  // Into the benchmark: the fitted file's plants are drawn from fit.json; at level 0 every row is
  // its nominal row scenario by scenario, at 1 (standard deviation) the plants differ.
  const auto out = tmp.path() / "compare";
  const auto c = run_mdp(
      fmt::format("compare {} --out {} --quick --mismatch 0,1 --threads 2 --no-optimal --no-alpha --tune-evals 2 "
                  "--set solver.episodes=60 --set scenarios.test.count=6 --set scenarios.train.count=3",
                  quote(fitted), quote(out)));
  ASSERT_EQ(c.status, 0) << c.output;
  const auto nominal = read_json(out / "results.json"), at0 = read_json(out / "mismatch/0/results.json"),
             at1 = read_json(out / "mismatch/1/results.json");
  ASSERT_EQ(at1["plant"]["variation"].size(), fit["parameters"].size());
  for (std::size_t k = 0; k < fit["parameters"].size(); ++k) {
    const auto& var = at1["plant"]["variation"][k];
    EXPECT_EQ(var["family"], "fitted");
    EXPECT_EQ(var["key"], fit["parameters"][k]["key"]);
    EXPECT_EQ(var["nominal"].get<double>(), fit["parameters"][k]["estimate"].get<double>());
    EXPECT_NEAR(var["sd"].get<double>(), fit["parameters"][k]["sd"].get<double>(),
                1e-9 * fit["parameters"][k]["sd"].get<double>());
  }
  EXPECT_EQ(at1["plant"]["level"], "1 σ of the fit");
  ASSERT_EQ(at0["controllers"].size(), nominal["controllers"].size());
  ASSERT_EQ(at1["controllers"].size(), nominal["controllers"].size());
  const auto scenarios = [&](const fs::path& f) { return slurp(f); };
  EXPECT_EQ(scenarios(out / "mismatch/0/scenarios.csv"), scenarios(out / "scenarios.csv"));
  EXPECT_NE(scenarios(out / "mismatch/1/scenarios.csv"), scenarios(out / "scenarios.csv"));
  EXPECT_NE(slurp(out / "mismatch.md").find("| row | nominal | 0 σ of the fit | 1 σ of the fit |"), std::string::npos)
      << slurp(out / "mismatch.md");
}

}  // namespace
}  // namespace mdp::apptest
