// mdp compare end to end (issue 6) and its solver benchmark (issue 9): one small --quick run of the
// cabin problem, then every output read back and checked against facts the test knows on its own
// (the problem file's controllers, the scenario count, the PNG signature, ...).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "app_util.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"

namespace mdp::apptest {
namespace {

using nlohmann::json;

/// The problem file's own controller names (read with yaml-cpp, not through libmdp), without its
/// model-predictive one: compare makes that a row only with --mpc or --mismatch.
std::vector<std::string> controller_names() {
  std::vector<std::string> n;
  for (const auto& kv : YAML::LoadFile(cabin_file().string())["controllers"])
    if (kv.second["type"].as<std::string>() != "mpc") n.push_back(kv.first.as<std::string>());
  return n;
}

/// The extra learning solvers of the benchmark that this build registers.
std::vector<std::string> extra_solvers() {
  Registry r;
  register_all_plugins(r);
  std::vector<std::string> out;
  for (const char* s : {"q-lambda", "expected-sarsa", "true-online-sarsa"})
    if (r.has_solver(s)) out.push_back(s);
  return out;
}

json parse_json(const std::filesystem::path& f) {
  auto j = json::parse(slurp(f), nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << f << " is not JSON";
  return j;
}

void expect_png(const std::filesystem::path& f) {
  const auto b = slurp(f);
  ASSERT_GE(b.size(), 8u) << f;
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << f << " lacks the PNG signature";
  EXPECT_GT(b.size(), 1000u) << f << " is suspiciously small";
}

void expect_svg(const std::filesystem::path& f) {
  const auto s = slurp(f);
  EXPECT_EQ(s.rfind("<?xml", 0), 0u) << f << " does not start with an XML declaration";
  EXPECT_NE(s.find("<svg"), std::string::npos) << f;
  EXPECT_NE(s.find("</svg>"), std::string::npos) << f << " is truncated";
}

bool have_gnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

void expect_plot(const std::filesystem::path& plots, const std::string& name) {
  SCOPED_TRACE(name);
  EXPECT_TRUE(std::filesystem::exists(plots / (name + ".gp"))) << "no gnuplot script";
  EXPECT_TRUE(std::filesystem::exists(plots / (name + ".dat"))) << "no plot data";
  if (!have_gnuplot()) return;  // the script is the output then; the images need gnuplot
  expect_png(plots / (name + ".png"));
  expect_svg(plots / (name + ".svg"));
}

// Budgets: small enough for ~1 min Release on 2 cores; the sanitizer build runs a smaller one.
struct Budget {
  int seeds, episodes, test_scenarios, train_scenarios, tune_evals;
  bool alpha, optimal;
};
Budget budget() {
  if (sanitized()) return {2, 150, 6, 5, 3, false, true};  // no alpha study: 5,600 more episodes
  return {2, 600, 20, 10, 6, true, true};
}

TEST(Compare, QuickRunWritesEveryOutputWellFormed) {
  const Budget B = budget();
  const auto names = controller_names();
  ASSERT_EQ(names.size(), 12u);
  const auto extra = extra_solvers();
  TempDir tmp("compare");
  const auto out = tmp / "out";
  std::string solvers = "sarsa-lambda,nlopt-tune";
  for (const auto& s : extra) solvers += "," + s;
  if (B.optimal) solvers += ",dynamic-programming";
  std::string args = fmt::format(
      "compare {} --out {} --quick --seeds {} --threads 2 --tune-evals {} --set solver.episodes={} "
      "--set scenarios.test.count={} --set scenarios.train.count={} --solvers {}",
      quote(cabin_file()), quote(out), B.seeds, B.tune_evals, B.episodes, B.test_scenarios, B.train_scenarios, solvers);
  // The paper's solver section uses replacing traces; true online Sarsa has only dutch ones.
  if (std::find(extra.begin(), extra.end(), "true-online-sarsa") != extra.end())
    args += " --solver-set true-online-sarsa:solver.traces=dutch";
  if (!B.alpha) args += " --no-alpha";
  if (!B.optimal) args += " --no-optimal";
  const auto r = run_mdp(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("wrote "), std::string::npos) << r.output;

  // --- results.json: every row, each with finite figures ---------------------------------------
  const auto j = parse_json(out / "results.json");
  ASSERT_TRUE(j.contains("controllers") && j["controllers"].is_array());
  EXPECT_EQ(j["scenarios"], B.test_scenarios);
  std::vector<std::string> expected{"rl"};
  for (int k = 1; k <= B.seeds; ++k) expected.push_back(fmt::format("rl-seed{}", k));
  for (const auto& s : std::vector<std::string>{"sarsa-lambda"}) {
    expected.push_back(s);
    for (int k = 1; k <= B.seeds; ++k) expected.push_back(fmt::format("{}-seed{}", s, k));
  }
  for (const auto& s : extra) {
    expected.push_back(s);
    for (int k = 1; k <= B.seeds; ++k) expected.push_back(fmt::format("{}-seed{}", s, k));
  }
  expected.push_back("rl@tuned");  // the problem's learner, tuned (paper.yaml declares solver.tune)
  for (int k = 1; k <= B.seeds; ++k) expected.push_back(fmt::format("rl@tuned-seed{}", k));
  if (B.optimal) expected.push_back("optimal");
  for (const auto& n : names) expected.push_back(n);
  for (const auto& n : names) expected.push_back(n + "@tuned");
  std::vector<std::string> got;
  std::map<std::string, json> by_name;
  for (const auto& c : j["controllers"]) {
    got.push_back(c["name"].get<std::string>());
    by_name[got.back()] = c;
  }
  // The three best tuned controllers re-tuned at the learner tuning's budget (which three the test
  // cannot know in advance: any three of the problem's controllers, each once).
  std::set<std::string> parity;
  for (const auto& n : got)
    if (n.size() > 7 && n.substr(n.size() - 7) == "@parity") {
      EXPECT_NE(std::find(names.begin(), names.end(), n.substr(0, n.size() - 7)), names.end()) << n;
      parity.insert(n);
      expected.push_back(n);
    }
  EXPECT_EQ(parity.size(), 3u);
  EXPECT_EQ(std::multiset<std::string>(got.begin(), got.end()),
            std::multiset<std::string>(expected.begin(), expected.end()));
  std::vector<std::string> figures;
  for (const auto& f : j["figures"]) figures.push_back(f["name"].get<std::string>());
  ASSERT_FALSE(figures.empty());
  for (const char* f : {"mean_reward", "comfort_fraction", "mean_hvac_power_kw"})
    EXPECT_NE(std::find(figures.begin(), figures.end(), f), figures.end()) << f;
  for (const auto& [name, c] : by_name)
    for (const auto& f : figures)
      for (const auto& key : {f, f + "_ci95", f + "_std"}) {
        ASSERT_TRUE(c.contains(key) && c[key].is_number()) << name << "." << key;
        EXPECT_TRUE(std::isfinite(c[key].get<double>())) << name << "." << key;
      }
  for (const auto& [name, c] : by_name) {
    const double mr = c["mean_reward"].get<double>();
    EXPECT_LE(mr, 0.0) << name;  // per-step reward R_C - E/w lies in [-1.248, 0] (see REPRODUCTION.md)
    EXPECT_GE(mr, j["worst_step_reward"].get<double>() - 1e-12) << name;
    const double cf = c["comfort_fraction"].get<double>();
    EXPECT_TRUE(cf >= 0 && cf <= 1) << name;
  }
  if (B.optimal) {
    EXPECT_DOUBLE_EQ(by_name["optimal"]["normalised_score"].get<double>(), 1.0);
    for (const auto& [name, c] : by_name)
      EXPECT_TRUE(c.contains("normalised_score") && std::isfinite(c["normalised_score"].get<double>())) << name;
  }
  // `rl` is the per-scenario mean over its seeds: its mean is the mean of theirs.
  double seed_mean = 0;
  for (int k = 1; k <= B.seeds; ++k)
    seed_mean += by_name[fmt::format("rl-seed{}", k)]["mean_reward"].get<double>() / B.seeds;
  EXPECT_NEAR(by_name["rl"]["mean_reward"].get<double>(), seed_mean, 1e-9);
  // The problem's own solver in the benchmark is the `rl` training: the same figures.
  for (const auto& f : figures) EXPECT_EQ(by_name["sarsa-lambda"][f], by_name["rl"][f]) << f;

  // --- scenarios.csv: one row per controller and scenario, a consistent column count -----------
  {
    const auto lines = lines_of(slurp(out / "scenarios.csv"));
    ASSERT_FALSE(lines.empty());
    const auto header = split(lines.front(), ',');
    EXPECT_EQ(header.at(0), "controller");
    EXPECT_EQ(header.at(1), "scenario");
    EXPECT_EQ(header.size(), figures.size() + 2);
    EXPECT_EQ(lines.size() - 1, expected.size() * static_cast<std::size_t>(B.test_scenarios));
    std::set<std::pair<std::string, int>> seen;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto cells = split(lines[i], ',');
      ASSERT_EQ(cells.size(), header.size()) << "line " << i + 1 << ": " << lines[i];
      const int sc = std::stoi(cells[1]);
      EXPECT_TRUE(sc >= 0 && sc < B.test_scenarios) << lines[i];
      EXPECT_TRUE(seen.insert({cells[0], sc}).second) << "duplicate row " << lines[i];
      EXPECT_TRUE(by_name.count(cells[0])) << cells[0];
      for (std::size_t c = 2; c < cells.size(); ++c) EXPECT_TRUE(std::isfinite(std::stod(cells[c]))) << lines[i];
    }
  }

  // --- table.md: the header and one line per row, sorted by reward (worst first) ----------------
  {
    const auto lines = lines_of(slurp(out / "table.md"));
    auto h = std::find_if(lines.begin(), lines.end(),
                          [](const std::string& l) { return l.rfind("| agent | average reward |", 0) == 0; });
    ASSERT_NE(h, lines.end()) << "no results table header";
    ASSERT_NE(h + 1, lines.end());
    EXPECT_EQ((h + 1)->rfind("|---|", 0), 0u);
    std::vector<std::string> order;
    for (auto it = h + 2; it != lines.end() && it->rfind("| ", 0) == 0; ++it) {
      const auto cells = split(*it, '|');
      ASSERT_GE(cells.size(), 5u) << *it;
      order.push_back(trim(cells[1]));
    }
    EXPECT_EQ(std::multiset<std::string>(order.begin(), order.end()),
              std::multiset<std::string>(expected.begin(), expected.end()));
    for (std::size_t i = 1; i < order.size(); ++i)
      EXPECT_LE(by_name[order[i - 1]]["mean_reward"].get<double>(), by_name[order[i]]["mean_reward"].get<double>())
          << order[i - 1] << " before " << order[i];
    EXPECT_NE(slurp(out / "table.md").find("Relative improvement of RL"), std::string::npos);
  }

  // --- KPIs: per scenario, energy = mean power × episode length, peak >= mean, and a scenario
  // never in comfort has comfort 0 and a time to comfort of the whole episode -------------------
  {
    const auto lines = lines_of(slurp(out / "scenarios.csv"));
    const auto header = split(lines.front(), ',');
    auto col = [&](const char* f) {
      const auto it = std::find(header.begin(), header.end(), f);
      EXPECT_NE(it, header.end()) << f;
      return static_cast<std::size_t>(it - header.begin());
    };
    const auto steps = col("steps"), power = col("mean_hvac_power_kw"), peak = col("peak_hvac_power_kw"),
               energy = col("hvac_energy_kwh"), never = col("never_comfortable"), comfort = col("comfort_fraction"),
               ttc = col("time_to_comfort_s");
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto c = split(lines[i], ',');
      auto v = [&](std::size_t k) { return std::stod(c.at(k)); };
      const double hours = v(steps) * 2.0 / 3600.0;  // dt = 2 s
      EXPECT_NEAR(v(energy), v(power) * hours, 1e-9 * std::max(1.0, v(energy))) << lines[i];
      EXPECT_GE(v(peak), v(power) - 1e-12) << lines[i];
      const bool seeds_mean = c[0] == "rl" || by_name[c[0]]["kind"] == "learned_mean";
      if (!seeds_mean) {
        EXPECT_TRUE(v(never) == 0.0 || v(never) == 1.0) << lines[i];
        if (v(never) == 1.0) {
          EXPECT_EQ(v(comfort), 0.0) << lines[i];
          EXPECT_EQ(v(ttc), v(steps) * 2.0) << lines[i];
        }
      }
    }
  }

  // --- statistics: the mean's estimate is the normalised score; every row has an IQM, a median
  // and an optimality gap with intervals; P(a > b) + P(b > a) = 1; profiles plotted -----------------
  if (B.optimal) {
    EXPECT_EQ(j["bootstrap"]["of"], "normalised_score");
    for (const auto& [name, c] : by_name) {
      SCOPED_TRACE(name);
      EXPECT_NEAR(c["mean_interval"]["estimate"].get<double>(), c["normalised_score"].get<double>(), 1e-9);
      for (const char* key : {"iqm", "median", "optimality_gap", "mean_interval"}) {
        ASSERT_TRUE(c.contains(key)) << key;
        EXPECT_LE(c[key]["ci95"][0].get<double>(), c[key]["estimate"].get<double>() + 1e-12) << key;
        EXPECT_LE(c[key]["estimate"].get<double>(), c[key]["ci95"][1].get<double>() + 1e-12) << key;
      }
      EXPECT_GE(c["optimality_gap"]["estimate"].get<double>(), 0.0);
      for (const auto& [other, p] : c["probability_of_improvement"].items())
        EXPECT_NEAR(
            p["estimate"].get<double>() + by_name[other]["probability_of_improvement"][name]["estimate"].get<double>(),
            1.0, 1e-12)
            << other;
    }
    EXPECT_EQ(by_name["rl"]["statistics_seeds"], B.seeds);
    expect_plot(out / "plots", "profiles");
    const auto md = slurp(out / "table.md");
    EXPECT_NE(md.find("Probability of improvement P(learner > row)"), std::string::npos) << md;
    EXPECT_NE(md.find("| optimality gap |"), std::string::npos) << md;
  }

  // --- resolved.yaml parses and holds what was set ----------------------------------------------
  {
    const auto y = YAML::LoadFile((out / "resolved.yaml").string());
    EXPECT_EQ(y["solver"]["episodes"].as<int>(), B.episodes);
    EXPECT_EQ(y["scenarios"]["test"]["count"].as<int>(), B.test_scenarios);
    EXPECT_EQ(y["controllers"].size(), names.size() + 1);  // (every declared controller, the mpc one too)
  }

  // --- tuned parameter files, training folders ------------------------------------------------
  for (const auto& n : names) {
    EXPECT_TRUE(std::filesystem::exists(out / "tuned" / (n + ".yaml"))) << n;
    const auto c = parse_json(out / "tuned" / (n + ".cost.json"));
    EXPECT_GT(c["evaluations"].get<long>(), 0) << n;
    EXPECT_LE(c["evaluations"].get<long>(), B.tune_evals) << n;
    EXPECT_GT(c["env_steps"].get<long>(), 0) << n;
  }
  for (int k = 1; k <= B.seeds; ++k) {
    const auto dir = out / "rl" / fmt::format("seed{}", k);
    for (const char* f : {"policy.bin", "learning_curve.csv", "resolved.yaml", "done", "train_cost.json"})
      EXPECT_TRUE(std::filesystem::exists(dir / f)) << dir / f;
  }

  // --- the solver benchmark: solvers.md, results.json["solvers"] --------------------------------
  {
    ASSERT_TRUE(j.contains("solvers")) << "no solvers object";
    const auto& s = j["solvers"];
    std::vector<std::string> listed = split(solvers, ',');
    EXPECT_EQ(s.size(), listed.size());
    for (const auto& name : listed) {
      SCOPED_TRACE(name);
      ASSERT_TRUE(s.contains(name));
      const auto& e = s[name];
      EXPECT_TRUE(e["mean_reward"].is_number());
      EXPECT_TRUE(e["mean_reward_ci95"].is_number());
      if (B.optimal) {
        EXPECT_TRUE(e["normalised_score"].is_number());
      }
      EXPECT_TRUE(by_name.count(e["row"].get<std::string>())) << e["row"];
      EXPECT_DOUBLE_EQ(e["mean_reward"].get<double>(),
                       by_name[e["row"].get<std::string>()]["mean_reward"].get<double>());
      // (times live under timing_seconds, at the path they would have had)
      EXPECT_FALSE(e["cost"].contains("wall_seconds"));
      const auto& t = j["timing_seconds"]["solvers"][name]["cost"];
      EXPECT_GT(t["wall_seconds"].get<double>(), 0.0);
      EXPECT_GT(t["cpu_seconds"].get<double>(), 0.0);
      if (e["kind"] == "learning") {
        EXPECT_EQ(e["seeds"], B.seeds);
        EXPECT_EQ(e["cost"]["episodes"], B.episodes);
        // Every episode runs at most the horizon (500 steps), at least one.
        EXPECT_LE(e["cost"]["env_steps"].get<double>(), 500.0 * B.episodes);
        EXPECT_GE(e["cost"]["env_steps"].get<double>(), 1.0 * B.episodes);
        EXPECT_EQ(e["runs"].size(), static_cast<std::size_t>(B.seeds));
      }
    }
    EXPECT_EQ(s["nlopt-tune"]["kind"], "tuning");
    EXPECT_NE(s["nlopt-tune"]["row"].get<std::string>().find("@tuned"), std::string::npos);
    // nlopt-tune reports the best tuned controller.
    for (const auto& [name, c] : by_name) {
      if (c["kind"] == "tuned") {
        EXPECT_LE(c["mean_reward"].get<double>(), s["nlopt-tune"]["mean_reward"].get<double>()) << name;
      }
    }
    if (B.optimal) {
      EXPECT_DOUBLE_EQ(s["dynamic-programming"]["normalised_score"].get<double>(), 1.0);
    }
    const auto md = lines_of(slurp(out / "solvers.md"));
    auto h = std::find_if(md.begin(), md.end(), [](const std::string& l) { return l.rfind("| solver |", 0) == 0; });
    ASSERT_NE(h, md.end());
    std::vector<std::string> rows;
    const auto columns = split(*h, '|').size();
    for (auto it = h + 2; it != md.end() && it->rfind("| ", 0) == 0; ++it) {
      EXPECT_EQ(split(*it, '|').size(), columns) << *it;
      rows.push_back(trim(split(*it, '|')[1]));
    }
    EXPECT_EQ(rows, listed);
    for (const auto& x : extra)
      for (int k = 1; k <= B.seeds; ++k)
        EXPECT_TRUE(std::filesystem::exists(out / "solvers" / x / fmt::format("seed{}", k) / "policy.bin")) << x;
  }

  // --- plots -------------------------------------------------------------------------------------
  std::vector<std::string> plots{"learning_curve", "cooldown", "warmup", "solver_benchmark"};
  if (B.alpha) plots.push_back("alpha");
  for (const auto& p : plots) expect_plot(out / "plots", p);
  // The learning curve names the solver and marks the schedule events the solver reports (the ε
  // switch at epsilon_until 0.95 of the episodes), each where the curve spans it.
  {
    const auto gp = slurp(out / "plots" / "learning_curve.gp");
    EXPECT_NE(gp.find("sarsa-lambda learning curve on the test scenarios"), std::string::npos) << gp;
    EXPECT_EQ(gp.find("Sarsa(λ)"), std::string::npos);
    std::istringstream csv(slurp(out / "rl" / "seed1" / "learning_curve.csv"));
    std::string line;
    std::getline(csv, line);
    ASSERT_EQ(line.rfind("episode,epsilon,", 0), 0u) << line;
    std::vector<double> episodes;
    while (std::getline(csv, line))
      if (!line.empty()) episodes.push_back(std::stod(split(line, ',').at(0)));
    ASSERT_FALSE(episodes.empty());
    Registry reg;
    register_all_plugins(reg);
    auto P = Problem::load(cabin_file(), reg, {parse_override(fmt::format("solver.episodes={}", B.episodes))});
    int marked = 0;
    for (const auto& e : P->make_solver()->schedule()) {
      EXPECT_EQ(e.episode, std::lround(0.95 * B.episodes)) << e.label;  // the file's epsilon_until
      const auto d = static_cast<double>(e.episode);
      if (d < episodes.front() || d > episodes.back()) continue;
      ++marked;
      EXPECT_NE(gp.find(fmt::format("set arrow {} from {}, graph 0", marked, e.episode)), std::string::npos) << gp;
    }
    if (marked == 0) {
      EXPECT_EQ(gp.find("set arrow 1 from"), std::string::npos) << gp;  // ("unset arrow" is there)
    }
    if (!sanitized()) {
      EXPECT_GT(marked, 0);  // the Release budget's curve spans the ε switch
    }
  }
  if (B.alpha) {
    const auto a = parse_json(out / "alpha.json");
    EXPECT_EQ(a.size(), 7u);
  }
}

// Without --solvers, compare keeps today's rows: rl, rl-seed<k> and the controllers, no benchmark.
TEST(Compare, WithoutSolversNoBenchmark) {
  TempDir tmp("plain");
  const auto out = tmp / "out";
  const auto r = run_mdp(fmt::format(
      "compare {} --out {} --quick --seeds 1 --threads 2 --no-tune --no-alpha --no-optimal --set solver.episodes={} "
      "--set scenarios.test.count=4",
      quote(cabin_file()), quote(out), sanitized() ? 30 : 100));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = parse_json(out / "results.json");
  EXPECT_FALSE(j.contains("solvers"));
  EXPECT_FALSE(std::filesystem::exists(out / "solvers.md"));
  EXPECT_FALSE(std::filesystem::exists(out / "plots" / "solver_benchmark.gp"));
  std::vector<std::string> expected{"rl", "rl-seed1"};
  for (const auto& n : controller_names()) expected.push_back(n);
  std::vector<std::string> got;
  for (const auto& c : j["controllers"]) got.push_back(c["name"].get<std::string>());
  EXPECT_EQ(got, expected);
}

// Bad input: a problem file error is reported as FILE:LINE:COL with a non-zero exit status, before
// any training; so are an unknown --solvers name and a --set of a key that does not exist.
TEST(Compare, BadInputFailsWithPosition) {
  TempDir tmp("bad");
  const auto src = cabin_file().parent_path();
  std::filesystem::copy_file(src / "fuzzy.fll", tmp / "fuzzy.fll");
  auto text = slurp(cabin_file());
  const std::string from = "\nhorizon: 500";
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), "\nhorizon: -5");
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos) + 1, '\n')) + 1;
  const auto bad = tmp / "bad.yaml";
  {
    std::ofstream f(bad);
    f << text;
  }
  const auto r = run_mdp(fmt::format("compare {} --out {} --quick", quote(bad), quote(tmp / "out")));
  EXPECT_NE(r.status, 0) << r.output;
  const auto where = fmt::format("{}:{}:10:", bad.string(), line);  // the value's column: "horizon: " is 9 wide
  EXPECT_NE(r.output.find(where), std::string::npos) << "expected " << where << " in:\n" << r.output;
  EXPECT_NE(r.output.find("horizon"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / "rl")) << "training started on a bad file";

  const auto u = run_mdp(fmt::format("compare {} --out {} --quick --solvers sarsa-lambda,no-such-solver",
                                     quote(cabin_file()), quote(tmp / "out2")));
  EXPECT_NE(u.status, 0) << u.output;
  EXPECT_NE(u.output.find("no-such-solver"), std::string::npos) << u.output;
  EXPECT_NE(u.output.find("sarsa-lambda"), std::string::npos) << "the message should list the registered solvers:\n"
                                                              << u.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out2" / "rl"));

  const auto s = run_mdp(
      fmt::format("compare {} --out {} --quick --set reward.no_such_key=1", quote(cabin_file()), quote(tmp / "out3")));
  EXPECT_NE(s.status, 0) << s.output;
  EXPECT_NE(s.output.find("no_such_key"), std::string::npos) << s.output;
}

}  // namespace
}  // namespace mdp::apptest
