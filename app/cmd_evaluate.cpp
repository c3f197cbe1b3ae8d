// mdp evaluate: KPIs of controllers over a fixed scenario set (the test set by default).
#include <chrono>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "report.hpp"

namespace mdp::app {

void add_evaluate_command(CLI::App& app, Context& ctx) {
  struct Opts {
    ProblemOptions problem;
    std::vector<std::string> controllers;
    std::string json, csv, set = "test";
    int threads = 0;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd =
      app.add_subcommand("evaluate", "evaluate controllers on the test scenario set: table, JSON, per-scenario CSV");
  add_problem_options(*cmd, o->problem);
  cmd->add_option("--controller", o->controllers,
                  "constant:NAME=VALUE,..., policy:FILE, NAME or NAME@FILE.yaml (repeatable); default: all named");
  cmd->add_option("--json", o->json, "write the summary as JSON");
  cmd->add_option("--csv", o->csv, "write one row per controller and scenario");
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores); results do not depend on it")
      ->transform(thread_count());
  cmd->add_option("--scenarios", o->set, "scenario set: test (default) or train")
      ->check(CLI::IsMember({"test", "train"}));
  cmd->callback([&ctx, o] {
    auto p = load_problem(ctx, o->problem);
    check_overrides(*p);
    auto specs = o->controllers;
    if (specs.empty()) specs = p->controller_names();
    if (specs.empty()) throw Error("no --controller given and the problem declares no controllers");
    std::vector<NamedController> ctrls;
    for (const auto& s : specs) ctrls.push_back(make_controller(*p, s));  // all specs checked before any run
    const auto& scen = o->set == "test" ? p->test_scenarios() : p->train_scenarios();
    std::vector<EvalSummary> rows;
    for (auto& c : ctrls) {
      const auto t0 = std::chrono::steady_clock::now();
      rows.push_back(evaluate(*p, *c.controller, c.name, scen, o->threads));
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print(stderr, "{}: {} scenarios in {:.2f} s\n", c.name, scen.size(), s);
    }
    fmt::print("{} ({} set, {} scenarios; mean ± 95 % CI)\n", p->name(), o->set, scen.size());
    fmt::print("{}", report_table(*p, rows));
    if (!o->json.empty()) write_json(o->json, report_json(*p, rows, o->set));
    if (!o->csv.empty()) write_atomic(o->csv, report_csv(*p, rows));
  });
}

}  // namespace mdp::app
