#include "app.hpp"

#include <algorithm>

namespace mdp::app {

void add_problem_options(CLI::App& cmd, ProblemOptions& o) {
  cmd.add_option("problem", o.file, "problem file (YAML)")->required();
  cmd.add_option("--set", o.sets, "override a configuration value: key.path=value (repeatable)");
}

std::shared_ptr<const Problem> load_problem(Context& ctx, const ProblemOptions& o, const std::string& solver_type) {
  std::vector<Override> ov;
  for (const auto& s : o.sets) ov.push_back(parse_override(s));
  return Problem::load(o.file, ctx.registry, std::move(ov), solver_type);
}

void put_set(std::vector<std::string>& sets, const std::string& assignment) {
  const auto key = assignment.substr(0, assignment.find('=') + 1);
  std::erase_if(sets, [&key](const std::string& s) { return s.rfind(key, 0) == 0; });
  sets.push_back(assignment);
}

void check_overrides(const Problem& p) { ConfigNode::check_overrides_used(p.config()); }

}  // namespace mdp::app

#include <csignal>
#include <cstdlib>

namespace mdp::app {
namespace {
std::atomic<bool>* g_stop = nullptr;  // the one place a signal handler can reach; points into main's Context
extern "C" void on_signal(int) {
  if (g_stop && !g_stop->exchange(true)) return;
  std::_Exit(130);
}
}  // namespace

void install_stop_handler(Context& ctx) {
  g_stop = &ctx.stop;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

}  // namespace mdp::app
