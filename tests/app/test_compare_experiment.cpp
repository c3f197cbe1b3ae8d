// The declared experiment (issue 24, docs/experiment.md): `mdp compare` runs what the problem's
// `experiment:` section declares, checked in the plan stage (FILE:LINE:COL errors, nothing trained),
// and a problem without the section, or without a solver, gets the default experiment.
#include <algorithm>
#include <fstream>
#include <map>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

std::filesystem::path mountain_car() { return source_dir() / "examples/mountaincar/mountaincar.yaml"; }

/// `text` with `from` (which must occur once) replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from << " occurs twice";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The 1-based line of the first occurrence of `what` in `text`.
int line_of(const std::string& text, const std::string& what) {
  const auto at = text.find(what);
  return static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')) + 1;
}

/// Writes `text` to DIR/NAME beside a copy of the paper cabin's rule file; returns the file.
std::filesystem::path write_problem(const TempDir& dir, const std::string& name, const std::string& text) {
  std::filesystem::copy_file(cabin_file().parent_path() / "fuzzy.fll", dir / "fuzzy.fll",
                             std::filesystem::copy_options::skip_existing);
  const auto f = dir / name;
  std::ofstream(f) << text;
  return f;
}

/// A quick compare of `file` that must fail in the plan stage; returns its output.
std::string refused(const std::filesystem::path& file, const std::filesystem::path& out) {
  const auto r = run_mdp(fmt::format("compare {} --out {} --quick --threads 2", quote(file), quote(out)));
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out / "rl")) << "a training started:\n" << r.output;
  EXPECT_FALSE(std::filesystem::exists(out / "tuned")) << "a tuning started:\n" << r.output;
  return r.output;
}

TEST(CompareExperiment, AGridPastItsDeclaredLimitIsRefusedBeforeAnyTraining) {
  TempDir tmp("exp-grid");
  const auto text = replaced(slurp(cabin_file()), "quick_grid: {T_c: 26, T_m: 26}", "quick_grid: {T_c: 900, T_m: 900}");
  const auto f = write_problem(tmp, "grid.yaml", text);
  const auto out = refused(f, tmp / "out");
  // 900 x 900 points x 60 actions = 4.86e7 point-actions, past the declared quick limit 2e5.
  const auto where = fmt::format("{}:{}:", f.string(), line_of(text, "quick_grid: {T_c: 900"));
  EXPECT_NE(out.find(where), std::string::npos) << "expected " << where << " in:\n" << out;
  EXPECT_NE(out.find("past its limit"), std::string::npos) << out;
  EXPECT_NE(out.find("4.86e+07"), std::string::npos) << out;
}

// The quick grid's tables (26 x 26 points, 60 actions: about 1.7 MB) against a declared memory
// limit of 0.0001 GiB (107 kB): the solver refuses them when it is built, in the plan stage.
TEST(CompareExperiment, AGridPastItsDeclaredMemoryIsRefusedBeforeAnyTraining) {
  TempDir tmp("exp-memory");
  const auto text = replaced(slurp(cabin_file()), "limit: {point_actions: 2.0e6, quick_point_actions: 2.0e5}",
                             "limit: {point_actions: 2.0e6, quick_point_actions: 2.0e5, memory_gib: 0.0001}");
  const auto f = write_problem(tmp, "memory.yaml", text);
  const auto out = refused(f, tmp / "out");
  EXPECT_NE(out.find("past max_memory_gib (0.0001)"), std::string::npos) << out;
  // The same file with room for the tables plans: the check is the memory, not the key.
  const auto roomy = write_problem(tmp, "roomy.yaml", replaced(text, "memory_gib: 0.0001}", "memory_gib: 0.01}"));
  const auto r = run_mdp(fmt::format("validate {}", quote(roomy)));
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST(CompareExperiment, AStateVariableNeitherGriddedNorConstantIsRefused) {
  TempDir tmp("exp-constant");
  const auto f = write_problem(tmp, "constant.yaml", replaced(slurp(cabin_file()), "constant: [T_amb]", ""));
  const auto out = refused(f, tmp / "out");
  EXPECT_NE(out.find("'T_amb' is neither gridded nor declared constant"), std::string::npos) << out;
}

TEST(CompareExperiment, AStudyKeyTheProblemDoesNotReadIsRefusedAtTheKey) {
  TempDir tmp("exp-study");
  const auto text = replaced(slurp(cabin_file()), "key: solver.alpha", "key: solver.no_such_rate");
  const auto f = write_problem(tmp, "study.yaml", text);
  const auto out = refused(f, tmp / "out");
  const auto where = fmt::format("{}:{}:", f.string(), line_of(text, "key: solver.no_such_rate"));
  EXPECT_NE(out.find(where), std::string::npos) << "expected " << where << " in:\n" << out;
  EXPECT_NE(out.find("study 'alpha'"), std::string::npos) << out;
  EXPECT_NE(out.find("no_such_rate"), std::string::npos) << out;
}

TEST(CompareExperiment, AnUnknownRowOrTunedControllerIsRefused) {
  TempDir tmp("exp-rows");
  const auto base = slurp(cabin_file());
  const auto rows = write_problem(
      tmp, "rows.yaml", replaced(base, "    tune: all ", "    rows: [bang-bang-air, no-such-law]\n    tune: all "));
  const auto a = refused(rows, tmp / "a");
  EXPECT_NE(a.find("'no-such-law' is not a named controller"), std::string::npos) << a;
  EXPECT_NE(a.find(rows.string() + ":"), std::string::npos) << a;
  const auto twice = write_problem(
      tmp, "twice.yaml", replaced(base, "    tune: all ", "    rows: [bang-bang-air, bang-bang-air]\n    tune: all "));
  const auto b = refused(twice, tmp / "b");
  EXPECT_NE(b.find("'bang-bang-air' is listed twice"), std::string::npos) << b;
  const auto tuned = write_problem(tmp, "tuned.yaml", replaced(base, "    tune: all ", "    tune: [fuzzy-ett] "));
  const auto c = refused(tuned, tmp / "c");
  EXPECT_NE(c.find("'fuzzy-ett' is not a row with parameters to tune"), std::string::npos) << c;
}

TEST(CompareExperiment, AnUnknownKeyInTheSectionIsAnErrorWithItsPosition) {
  TempDir tmp("exp-key");
  const auto text = replaced(slurp(cabin_file()), "  parity: {rows: 3, budget: steps}", "  parity: {rowz: 3}");
  const auto f = write_problem(tmp, "key.yaml", text);
  const auto out = refused(f, tmp / "out");
  EXPECT_NE(out.find(fmt::format("{}:{}:", f.string(), line_of(text, "parity: {rowz"))), std::string::npos) << out;
  EXPECT_NE(out.find("unknown key 'rowz'"), std::string::npos) << out;
  // mdp validate reads the section too.
  const auto v = run_mdp("validate " + quote(f));
  EXPECT_NE(v.status, 0) << v.output;
  EXPECT_NE(v.output.find("rowz"), std::string::npos) << v.output;
}

/// Mountain Car without its experiment: section and without a solver (a problem that only has
/// controllers), so the default experiment applies.
std::string controllers_only() {
  auto text = slurp(mountain_car());
  const auto cut = [&](const std::string& from, const std::string& to) {
    const auto a = text.find(from), b = to.empty() ? text.size() : text.find(to, a);
    EXPECT_TRUE(a != std::string::npos && b != std::string::npos) << from;
    text.erase(a, b - a);
  };
  cut("\nexperiment:", "");  // (the file's last section)
  cut("\nsolver:", "\n# Every step costs");
  return text;
}

TEST(CompareExperiment, AProblemWithoutExperimentOrSolverComparesItsControllers) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end compare: Release only";
  TempDir tmp("exp-default");
  const auto f = tmp / "controllers.yaml";
  std::ofstream(f) << controllers_only();
  const auto out = tmp / "out";
  const auto r =
      run_mdp(fmt::format("compare {} --out {} --quick --threads 2 --set scenarios.test.count=5 "
                          "--set scenarios.train.count=10",
                          quote(f), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = json::parse(slurp(out / "results.json"));
  std::map<std::string, std::string> kinds;
  for (const auto& c : j["controllers"]) kinds[c["name"].get<std::string>()] = c["kind"].get<std::string>();
  // Every named controller, untuned and (where it has parameters) tuned; the default reference
  // (position and velocity move: 26 x 26 points x 3 actions fits); no learner, no study.
  const std::map<std::string, std::string> expected{{"coast", "controller"},
                                                    {"full-throttle", "controller"},
                                                    {"pump", "controller"},
                                                    {"pump@tuned", "tuned"},
                                                    {"optimal", "oracle"}};
  EXPECT_EQ(kinds, expected) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out / "alpha.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
}

TEST(CompareExperiment, DeclaredRowsAndAReferenceControllerAreTheRows) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end compare: Release only";
  TempDir tmp("exp-reference");
  auto text = replaced(slurp(mountain_car()), "controllers: {tune: [pump],",
                       "controllers: {rows: [coast, pump], tune: [pump],");
  text = replaced(text, "  references:\n", "  references:\n    - {controller: full-throttle}\n");
  const auto f = tmp / "reference.yaml";
  std::ofstream(f) << text;
  const auto out = tmp / "out";
  const auto r =
      run_mdp(fmt::format("compare {} --out {} --quick --seeds 1 --threads 2 --no-alpha "
                          "--set solver.episodes=50 --set scenarios.test.count=5",
                          quote(f), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  std::map<std::string, std::string> kinds;
  const auto j = json::parse(slurp(out / "results.json"));  // (named: iterating a temporary's member dangles)
  for (const auto& c : j["controllers"]) kinds[c["name"].get<std::string>()] = c["kind"].get<std::string>();
  const std::map<std::string, std::string> expected{
      {"rl", "learned_mean"},  {"rl-seed1", "learned"}, {"optimal", "oracle"},  {"full-throttle", "reference"},
      {"coast", "controller"}, {"pump", "controller"},  {"pump@tuned", "tuned"}};
  EXPECT_EQ(kinds, expected) << r.output;
  // A reference is not also a row.
  const auto both = tmp / "both.yaml";
  std::ofstream(both) << replaced(text, "rows: [coast, pump]", "rows: [coast, pump, full-throttle]");
  const auto b = run_mdp(fmt::format("compare {} --out {} --quick", quote(both), quote(tmp / "both")));
  EXPECT_NE(b.status, 0) << b.output;
  EXPECT_NE(b.output.find("'full-throttle' is a row already"), std::string::npos) << b.output;
}

TEST(CompareExperiment, MountainCarRunsItsDeclaredStudyAtItsOwnScale) {
  if (sanitized()) GTEST_SKIP() << "an end-to-end compare: Release only";
  TempDir tmp("exp-mc");
  const auto out = tmp / "out";
  const auto r =
      run_mdp(fmt::format("compare {} --out {} --quick --seeds 1 --threads 2 --no-optimal "
                          "--set solver.episodes=100 --set scenarios.test.count=5",
                          quote(mountain_car()), quote(out)));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto a = json::parse(slurp(out / "alpha.json"));
  ASSERT_TRUE(a.is_array());
  std::vector<double> alphas;
  for (const auto& p : a) alphas.push_back(p["alpha"].get<double>());
  EXPECT_EQ(alphas, (std::vector<double>{0.1, 0.2, 0.3, 0.5, 0.7, 1.0}));
  // At S&B's scale the learner climbs out within the study's episodes for some rate: a return
  // above the 5000-step cap's -5000 (the same figure, the objective's, that its curve records).
  double best = -1e300;
  for (const auto& p : a)
    if (p.contains("return")) best = std::max(best, p["return"].get<double>());
  EXPECT_GT(best, -5000.0) << a.dump();
}

}  // namespace
}  // namespace mdp::apptest
