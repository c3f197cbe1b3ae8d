// `mdp compare` with a report spec's `groups:` (issue 27): every row's figures per bin of a scenario
// value. Checked against the run's own per-scenario files: the bins partition the test scenarios by
// their start values (test_scenarios.csv), and a bin's mean and spread are those of its scenarios'
// figures in scenarios.csv. A bad groups section fails at load.
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

/// Mountain Car with `groups` first in its report section.
std::filesystem::path grouped_mountain_car(const std::filesystem::path& dir, const std::string& groups) {
  auto text = slurp(source_dir() / "examples/mountaincar/mountaincar.yaml");
  const auto at = text.find("\nreport:\n");
  if (at == std::string::npos) throw std::runtime_error("mountaincar.yaml has no report section");
  text.insert(at + 9, "  groups: " + groups + "\n");
  const auto file = dir / "mc.yaml";
  std::ofstream(file) << text;
  return file;
}

/// test_scenarios.csv's column `name`, in scenario order.
std::vector<double> start_column(const std::filesystem::path& csv, const std::string& name) {
  const auto lines = lines_of(slurp(csv));
  const auto head = split(lines.at(0), ',');
  const auto col = static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  std::vector<double> out;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (!lines[i].empty()) out.push_back(std::stod(split(lines[i], ',').at(col)));
  return out;
}

double mean_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

double sd_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

TEST(CompareGroups, BinsPartitionTheScenariosAndAverageThem) {
  TempDir tmp("groups");
  // Starts are uniform on [-0.6, -0.4]: two bins and a strip outside both.
  const auto file =
      grouped_mountain_car(tmp.path(), "{by: position, bins: {low: [-0.6, -0.52], high: [-0.52, -0.44]}}");
  const auto out = tmp / "out";
  const auto r = run_mdp(
      fmt::format("compare {} --out {} --quick --seeds 1 --threads 2 --no-alpha --no-optimal --set solver.episodes=20 "
                  "--set scenarios.test.count=30",
                  quote(file), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = json::parse(slurp(out / "results.json"));
  ASSERT_TRUE(j.contains("groups")) << j.dump(1);
  const auto& g = j["groups"];
  EXPECT_EQ(g["by"], "position");
  const auto position = start_column(out / "test_scenarios.csv", "position");
  ASSERT_EQ(position.size(), 30u);
  // Each scenario is in the bin its start position lies in, or counted outside.
  const std::vector<std::pair<double, double>> ranges{{-0.6, -0.52}, {-0.52, -0.44}};
  ASSERT_EQ(g["groups"].size(), 2u);
  std::set<std::size_t> seen;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < position.size(); ++i) outside += position[i] >= -0.44 ? 1 : 0;
  EXPECT_GT(outside, 0u) << "a strip of [-0.6, -0.4] lies outside the bins";
  EXPECT_EQ(g["outside"].get<std::size_t>(), outside);
  std::size_t counted = 0;
  for (std::size_t b = 0; b < 2; ++b) {
    const auto& bin = g["groups"][b];
    const auto in = bin["scenarios"].get<std::vector<std::size_t>>();
    EXPECT_EQ(bin["count"].get<std::size_t>(), in.size());
    counted += in.size();
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < position.size(); ++i)
      if (position[i] >= ranges[b].first && position[i] < ranges[b].second) expected.push_back(i);
    EXPECT_EQ(in, expected) << bin["name"];
    for (auto i : in) EXPECT_TRUE(seen.insert(i).second) << "scenario " << i << " in two bins";
    // Every row's figures are the mean and spread over the bin's scenarios.
    for (const char* figure : {"return", "final_position"}) {
      const auto per = per_scenario(out / "scenarios.csv", figure);
      for (const auto& [row, values] : per) {
        std::vector<double> v;
        for (auto i : in) v.push_back(values.at(i));
        const auto& a = bin["rows"][row][figure];
        EXPECT_NEAR(a["mean"].get<double>(), mean_of(v), 1e-9 * (1 + std::fabs(mean_of(v)))) << row << " " << figure;
        EXPECT_NEAR(a["std"].get<double>(), sd_of(v), 1e-9 * (1 + sd_of(v))) << row << " " << figure;
      }
    }
  }
  EXPECT_EQ(counted + outside, position.size());
  // table.md: a section per bin with its count, and report.html the same tables.
  const auto md = slurp(out / "table.md");
  for (std::size_t b = 0; b < 2; ++b) {
    const auto& bin = g["groups"][b];
    EXPECT_NE(md.find(fmt::format("### {}: position in", bin["name"].get<std::string>())), std::string::npos) << md;
    EXPECT_NE(md.find(fmt::format("({} scenarios)", bin["count"].get<std::size_t>())), std::string::npos) << md;
  }
  EXPECT_NE(md.find(fmt::format("{} scenarios lie outside every bin", outside)), std::string::npos) << md;
  EXPECT_NE(slurp(out / "report.html").find("id=\"groups\""), std::string::npos);
}

TEST(CompareGroups, BadGroupsFailAtLoad) {
  TempDir tmp("groups-bad");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"{by: speed, bins: {a: [0, 1]}}", "'speed' is neither a state variable nor a signal draw"},
      {"{by: position, bins: {a: [0, -1]}}", "low < high"},
      {"{by: position, bins: {a: [-1, 0], b: [-0.5, 0.5]}}", "overlaps bin 'a'"},
      {"{by: position, bins: {}}", "at least one bin"},
      {"{by: position, bins: {a: [-1, 0]}, colour: red}", "colour"},
  };
  for (const auto& [groups, message] : cases) {
    SCOPED_TRACE(groups);
    const auto file = grouped_mountain_car(tmp.path(), groups);
    const auto r = run_mdp("validate " + quote(file));
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(file.string() + ":"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace mdp::apptest
