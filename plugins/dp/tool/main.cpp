// mdp-dp: solves a problem with the dynamic-programming solver and rolls the policy out on the
// test scenarios: the figures (rollout, grid estimate, time) behind docs/dp.md.
//   mdp-dp examples/cabin/paper.yaml --dp grid.T_c=101 --dp grid.T_m=101 --dp hold=10 [--scenarios 40]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "mdp/dp/oracle.hpp"
#include "mdp/parallel.hpp"
#include "mdp/plugins/all.hpp"

namespace {
// CPU seconds of this process (all threads): on a shared machine wall time says little.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Dynamic-programming oracle: rollout mean reward and the grid's estimate on the test scenarios"};
  std::string file, json;
  std::vector<std::string> sets, dps;
  int scenarios = 0, threads = 0;
  app.add_option("problem", file, "problem file (YAML)")->required();
  app.add_option("--set", sets, "override a problem value: key.path=value (repeatable)");
  app.add_option("--dp", dps, "a solver option: grid.T_c=101, hold=10, replan=true, constants=grid, ... (repeatable)");
  app.add_option("--scenarios", scenarios, "use the first N test scenarios (0: all)");
  app.add_option("--threads", threads, "worker threads (0: all cores)");
  app.add_option("--json", json, "also write the figures to this JSON file");
  CLI11_PARSE(app, argc, argv);
  try {
    mdp::Registry registry;
    mdp::register_all_plugins(registry);
    std::vector<mdp::Override> ov;
    for (const auto& s : sets) ov.push_back(mdp::parse_override(s));
    auto problem = mdp::Problem::load(file, registry, std::move(ov));
    mdp::ConfigNode::check_overrides_used(problem->config());
    std::vector<mdp::Override> dov;
    for (const auto& s : dps) dov.push_back(mdp::parse_override(s));
    auto node = mdp::ConfigNode::load_string("{}", "--dp", std::move(dov));
    const auto options = mdp::dp::read_options(*problem, node);
    node.finish();
    mdp::ConfigNode::check_overrides_used(node.document());
    auto S = problem->test_scenarios();
    if (scenarios > 0 && static_cast<std::size_t>(scenarios) < S.size()) S.resize(static_cast<std::size_t>(scenarios));
    const double cpu0 = cpu_seconds();
    const auto r = mdp::dp::solve_optimal(*problem, options, S, threads);
    const double cpu = cpu_seconds() - cpu0;
    const auto& mr = r.rollout.at("mean_reward");
    std::string grid;
    for (const auto& a : options.grid) grid += fmt::format("{}{}={}", grid.empty() ? "" : ",", a.variable, a.points);
    fmt::print("problem {}  horizon {}  scenarios {}  threads {}\n", problem->name(), problem->horizon(), S.size(),
               threads <= 0 ? mdp::hardware_threads() : threads);
    fmt::print("grid {}  hold {}  replan {}  constants {}\n", grid, options.hold, options.replan,
               options.constants == mdp::dp::DpOptions::Constants::grid ? "grid" : "episode");
    fmt::print("rollout mean_reward  {:.5f} +- {:.5f}\n", mr.mean, mr.ci95);
    fmt::print("grid estimate        {:.5f} +- {:.5f}  (V_0 / horizon)\n", r.grid_estimate_mean.mean,
               r.grid_estimate_mean.ci95);
    const auto gv = mdp::aggregate(r.grid_value);
    fmt::print("rollout return       {:.4f}   grid V_0 {:.4f}   steps {:.2f}\n", r.rollout.at("return").mean, gv.mean,
               r.rollout.at("steps").mean);
    for (const auto& f : r.rollout.figure_names)
      if (f != "mean_reward" && f != "return" && f != "steps") fmt::print("  {:<22} {:.5f}\n", f, r.rollout.at(f).mean);
    fmt::print("seconds              {:.2f} wall, {:.2f} CPU ({:.3f} CPU per scenario)\n", r.seconds, cpu,
               cpu / S.size());
    if (!json.empty()) {
      std::string figs;
      for (const auto& f : r.rollout.figure_names) figs += fmt::format(", \"{}\": {:.17g}", f, r.rollout.at(f).mean);
      std::ofstream out(json);
      out << fmt::format(
          "{{\"problem\": \"{}\", \"horizon\": {}, \"scenarios\": {}, \"grid\": \"{}\", \"hold\": {}, \"replan\": {}, "
          "\"rollout_ci95\": {:.17g}, \"grid_estimate\": {:.17g}, \"grid_value\": {:.17g}, \"seconds\": {:.6g}, "
          "\"cpu_seconds\": {:.6g}{}}}\n",
          problem->name(), problem->horizon(), S.size(), grid, options.hold, options.replan, mr.ci95,
          r.grid_estimate_mean.mean, gv.mean, r.seconds, cpu, figs);
    }
  } catch (const mdp::Error& e) {
    std::fprintf(stderr, "mdp-dp: %s\n", e.what());
    return 1;
  }
  return 0;
}
