// The calibration example end to end, as a user runs it: `mdp fit` on every CSV of
// examples/calibration/ recovers the constants generate.py used (truth.json, from an independent
// RK4 simulation) within their 95 % intervals, and the fitted problem loads from another folder.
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
  // On its own in another folder it still loads (the fuzzy rules' file name is absolute).
  const auto moved = tmp.path() / "elsewhere.yaml";
  fs::copy_file(fitted, moved);
  const auto v = run_mdp("validate " + quote(moved));
  EXPECT_EQ(v.status, 0) << v.output;
}

}  // namespace
}  // namespace mdp::apptest
