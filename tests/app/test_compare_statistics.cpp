// `mdp compare`'s statistics (issue 17) on a small Mountain Car run: every row's IQM, median and
// mean with bootstrap intervals and its probability of improvement over every other row, checked
// against values this test computes from scenarios.csv on its own; two runs with the same seeds
// (on 2 threads and on 1) write the same results.json apart from `timing_seconds`, where every time
// figure lives.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

std::string mc_args(const std::filesystem::path& out, int threads = 2) {
  return fmt::format(
      "compare {} --out {} --quick --seeds 2 --threads {} --no-alpha --set solver.episodes={} "
      "--set scenarios.test.count=8 --bootstrap 500",
      quote(source_dir() / "examples/mountaincar/mountaincar.yaml"), quote(out), threads, sanitized() ? 20 : 100);
}

/// The interquartile mean as scipy.stats.trim_mean(x, 0.25) defines it, written out here.
double trimmed_mean(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t cut = x.size() / 4;
  double s = 0;
  for (std::size_t i = cut; i < x.size() - cut; ++i) s += x[i];
  return s / static_cast<double>(x.size() - 2 * cut);
}

/// Any `*_seconds` key outside `timing_seconds`, as a JSON pointer ("" when none).
std::string stray_time(const json& j, const std::string& at = "") {
  if (j.is_object())
    for (const auto& [k, v] : j.items()) {
      if (at.empty() && k == "timing_seconds") continue;
      if (k.size() > 8 && k.substr(k.size() - 8) == "_seconds") return at + "/" + k;
      if (auto s = stray_time(v, at + "/" + k); !s.empty()) return s;
    }
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto s = stray_time(j[i], at + "/" + std::to_string(i)); !s.empty()) return s;
  return "";
}

TEST(CompareStatistics, IntervalsImprovementAndSameBytesForTheSameSeeds) {
  TempDir tmp("stats");
  const auto one = tmp / "one", two = tmp / "two";
  const auto r1 = run_mdp(mc_args(one));
  ASSERT_EQ(r1.status, 0) << r1.output;
  const auto r2 = run_mdp(mc_args(two, 1));  // (and another thread count)
  ASSERT_EQ(r2.status, 0) << r2.output;
  auto j1 = json::parse(slurp(one / "results.json")), j2 = json::parse(slurp(two / "results.json"));

  EXPECT_EQ(stray_time(j1), "") << "a time figure outside timing_seconds";
  ASSERT_TRUE(j1.contains("timing_seconds"));
  j1.erase("timing_seconds");
  j2.erase("timing_seconds");
  EXPECT_EQ(j1, j2) << "same seeds, 2 and 1 threads: different results.json beyond timing_seconds";

  // Mountain Car's step reward is always -1: no normalised score, so the statistics are of the
  // report's rank_by figure (the return), with no optimality gap.
  EXPECT_EQ(j1["bootstrap"]["resamples"], 500);
  EXPECT_EQ(j1["bootstrap"]["seed"], 1);
  EXPECT_EQ(j1["bootstrap"]["of"], "return");
  const auto values = per_scenario(one / "scenarios.csv", "return");
  std::map<std::string, json> rows;
  for (const auto& c : j1["controllers"]) rows[c["name"].get<std::string>()] = c;
  for (const auto& [name, c] : rows) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(c.contains("optimality_gap"));
    for (const char* key : {"iqm", "median", "mean_interval"}) {
      const double est = c[key]["estimate"], lo = c[key]["ci95"][0], hi = c[key]["ci95"][1];
      EXPECT_LE(lo, est + 1e-9) << key;
      EXPECT_LE(est, hi + 1e-9) << key;
    }
    ASSERT_EQ(c["probability_of_improvement"].size(), rows.size() - 1);
  }
  // A deterministic row: one seed, its IQM the trimmed mean of its returns; the learner's mean row
  // pools its two seed rows, so its IQM is that of the 16 seed values, not of the 8 means.
  EXPECT_EQ(rows["coast"]["statistics_seeds"], 1);
  EXPECT_NEAR(rows["coast"]["iqm"]["estimate"].get<double>(), trimmed_mean(values.at("coast")), 1e-9);
  EXPECT_EQ(rows["rl"]["statistics_seeds"], 2);
  auto pooled = values.at("rl-seed1");
  pooled.insert(pooled.end(), values.at("rl-seed2").begin(), values.at("rl-seed2").end());
  EXPECT_NEAR(rows["rl"]["iqm"]["estimate"].get<double>(), trimmed_mean(pooled), 1e-9);
  EXPECT_NEAR(rows["rl"]["mean_interval"]["estimate"].get<double>(), rows["rl"]["return"].get<double>(), 1e-9);

  // P(a > b) paired per scenario, counted here: for single-seed rows, the share of scenarios a wins
  // (ties ½); and P(a > b) + P(b > a) = 1.
  const auto& a = values.at("coast");
  const auto& b = values.at("full-throttle");
  double wins = 0;
  for (std::size_t i = 0; i < a.size(); ++i) wins += a[i] > b[i] ? 1.0 : a[i] == b[i] ? 0.5 : 0.0;
  const double p_ab = rows["coast"]["probability_of_improvement"]["full-throttle"]["estimate"];
  const double p_ba = rows["full-throttle"]["probability_of_improvement"]["coast"]["estimate"];
  EXPECT_NEAR(p_ab, wins / static_cast<double>(a.size()), 1e-12);
  EXPECT_NEAR(p_ab + p_ba, 1.0, 1e-12);

  const auto md = slurp(one / "table.md");
  EXPECT_NE(md.find("Statistics of the return over seeds × test scenarios"), std::string::npos) << md;
  EXPECT_NE(md.find("| coast | 1 |"), std::string::npos) << md;
  // Without the normalised score there is no performance profile.
  EXPECT_FALSE(std::filesystem::exists(one / "plots" / "profiles.gp"));
}

TEST(CompareStatistics, BootstrapOptionsAreChecked) {
  TempDir tmp("stats-bad");
  const auto r = run_mdp(mc_args(tmp / "out") + " --bootstrap 3");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("--bootstrap"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / "results.json"));
}

}  // namespace
}  // namespace mdp::apptest
