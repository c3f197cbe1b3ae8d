// mdp simulate: one episode, one CSV row per step.
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"

namespace mdp::app {
namespace {

std::vector<double> parse_start(const Problem& p, const std::string& spec) {
  const auto& S = p.state_space();
  std::vector<double> x(S.size(), 0.0);
  std::vector<bool> given(S.size(), false);  // not a NaN sentinel: "nan" typed by the user is an error of its own
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw Error(fmt::format("--start {}: expected NAME=VALUE, got '{}'", spec, item));
    auto i = S.find(item.substr(0, eq));
    if (!i)
      throw Error(fmt::format("--start {}: '{}' is not a state variable (state: {})", spec, item.substr(0, eq),
                              fmt::join(S.names(), ", ")));
    try {
      std::size_t used = 0;
      x[*i] = std::stod(item.substr(eq + 1), &used);
      given[*i] = true;
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error(fmt::format("--start {}: '{}' is not a number", spec, item.substr(eq + 1)));
    }
  }
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!given[i]) throw Error(fmt::format("--start {}: no value for '{}'", spec, S[i].name));
  return x;
}

}  // namespace

void add_simulate_command(CLI::App& app, Context& ctx) {
  struct Opts {
    ProblemOptions problem;
    std::string controller, start, csv;
    long scenario = -1;
    int steps = -1;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("simulate", "run one episode and write one CSV row per step");
  add_problem_options(*cmd, o->problem);
  cmd->add_option("--controller", o->controller, "constant:NAME=VALUE,..., policy:FILE, NAME or NAME@FILE.yaml")
      ->required();
  auto* sc = cmd->add_option("--scenario", o->scenario, "index into the test scenario set")->transform(whole_number(0));
  auto* st = cmd->add_option("--start", o->start, "start state NAME=VALUE,...");
  sc->excludes(st);
  cmd->add_option("--steps", o->steps, "steps to run (default: the horizon)")
      ->transform(whole_number(0, std::numeric_limits<int>::max()));
  cmd->add_option("--csv", o->csv, "output file (default: standard output)");
  cmd->callback([&ctx, o] {
    auto p = load_problem(ctx, o->problem);
    check_overrides(*p);
    std::vector<double> x0;
    if (!o->start.empty()) {
      x0 = parse_start(*p, o->start);
    } else {
      const long n = static_cast<long>(p->test_scenarios().size());
      const long i = o->scenario < 0 ? 0 : o->scenario;
      if (i >= n) throw Error(fmt::format("--scenario {}: the test set has {} scenarios (0..{})", i, n, n - 1));
      x0 = p->test_scenarios()[static_cast<std::size_t>(i)];
    }
    auto c = make_controller(*p, o->controller);
    std::string out;
    out += "step,time_s";
    for (const auto& n : p->state_space().names()) out += "," + n;
    for (const auto& n : p->signals().names()) out += "," + n;  // sampled at the step's start, held
    for (const auto& n : p->actions().names()) out += "," + n;
    out += ",reward";
    for (const auto& n : p->term_names()) out += ",r_" + n;
    for (const auto& n : p->info_names()) out += "," + n;
    for (const auto& n : p->reward_info_names()) out += "," + n;
    out += "\n";
    StepObserver row = [&](const Episode& ep, const StepOutcome& r) {
      out += fmt::format("{},{}", ep.t - 1, (ep.t - 1) * p->dt());
      for (double v : ep.prev) out += fmt::format(",{}", v);
      for (double v : ep.step_signals) out += fmt::format(",{}", v);
      for (double v : ep.action) out += fmt::format(",{}", v);
      out += fmt::format(",{}", r.reward);
      for (double v : ep.terms) out += fmt::format(",{}", v);
      for (double v : ep.info) out += fmt::format(",{}", v);
      for (double v : ep.reward_info) out += fmt::format(",{}", v);
      out += "\n";
    };
    auto ep = p->make_episode(derive_seed(p->solver_seed(), 1'000'000));
    const auto figs = run_episode(*p, *c.controller, ep, x0, &row, o->steps);
    if (o->csv.empty()) {
      std::cout << out;
    } else {
      write_atomic(o->csv, out);
      const auto names = figure_names(*p);
      for (std::size_t i = 0; i < names.size(); ++i) fmt::print(stderr, "{:<22} {:.6g}\n", names[i], figs.values[i]);
    }
  });
}

}  // namespace mdp::app
