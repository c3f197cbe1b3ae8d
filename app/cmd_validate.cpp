// mdp validate / mdp list.
#include <algorithm>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/experiment.hpp"

namespace mdp::app {

void add_validate_command(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<ProblemOptions>();
  auto* cmd = app.add_subcommand("validate", "load and check a problem, print a summary");
  add_problem_options(*cmd, *opts);
  cmd->callback([&ctx, opts] {
    auto p = load_problem(ctx, *opts);
    check_overrides(*p);
    (void)load_experiment(opts->file, {});  // its keys and values (mdp compare checks it against the problem)
    fmt::print("problem   {} ({})\n", p->name(), opts->file);
    fmt::print("state     {} dimensions\n", p->state_space().size());
    for (const auto& d : p->state_space().dims())
      fmt::print("          {:<10} [{}, {}] {}\n", d.name, d.min, d.max, d.unit);
    fmt::print("actions   {} ({} dimensions)\n", p->actions().size(), p->actions().dim_count());
    for (const auto& d : p->actions().dims())
      fmt::print("          {:<10} {{{}}} {}\n", d.name, fmt::join(d.values, ", "), d.unit);
    const auto& sig = p->signals();
    for (std::size_t k = 0; k < sig.size(); ++k)
      fmt::print("signal    {:<10} [{}, {}], per scenario: {}\n", sig.names()[k], sig.min(k), sig.max(k),
                 fmt::join(sig.draw_names(), ", "));
    fmt::print("step      dt = {} s, horizon = {} steps, discount = {}\n", p->dt(), p->horizon(), p->discount());
    fmt::print("reward    terms: {}; worst per step {:.6g}\n", fmt::join(p->term_names(), ", "), p->reward().worst());
    if (p->has_out_of_bounds())
      fmt::print("bounds    illegal states absorb with penalty {:.6g} per step\n", p->out_of_bounds_penalty());
    fmt::print("info      {}\n", fmt::join(p->info_names(), ", "));
    fmt::print("sensors   {}\n", fmt::join(p->sensor_names(), ", "));
    std::vector<std::string> m;
    for (const auto& x : p->metrics()) m.push_back(x.name);
    fmt::print("metrics   {}\n", fmt::join(m, ", "));
    fmt::print("scenarios test {}, train {}\n", p->test_scenarios().size(), p->train_scenarios().size());
    fmt::print("controllers {}\n", fmt::join(p->controller_names(), ", "));
    if (!p->solver_type().empty()) {
      fmt::print("solver    {}\n", p->solver_type());
      // The parameters generic tools see (mdp sweep --grid solver.NAME=... checks against these ranges).
      const auto params = p->make_solver()->parameters();
      std::size_t width = 0;
      for (const auto& q : params) width = std::max(width, q.name.size());
      for (const auto& q : params)
        fmt::print("          {:<{}} {:<10g} {:<24} {}\n", q.name, width, q.value, q.describe_range(), q.description);
    }
    fmt::print("ok\n");
  });
}

void add_list_command(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("list", "list the registered plugins by kind");
  cmd->callback([&ctx] {
    for (const auto& [kind, entries] : ctx.registry.catalogue()) {
      fmt::print("{}:\n", kind);
      for (const auto& [name, desc] : entries) fmt::print("  {:<24} {}\n", name, desc);
    }
  });
}

}  // namespace mdp::app
