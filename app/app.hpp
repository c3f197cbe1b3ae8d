#pragma once
// Shared pieces of the `mdp` subcommands. Each subcommand lives in its own cmd_*.cpp and is
// added by an add_*_command function listed in main.cpp.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mdp/config.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"

namespace mdp::app {

struct Context {
  Registry registry;
  std::mutex load_mutex;          ///< problem loading may load plugin libraries into the registry
  std::atomic<bool> stop{false};  ///< set on SIGINT: long runs checkpoint and return
};

/// Installs a SIGINT/SIGTERM handler that sets ctx.stop (a second Ctrl-C exits at once).
void install_stop_handler(Context& ctx);

/// Options every problem-reading subcommand takes.
struct ProblemOptions {
  std::string file;
  std::vector<std::string> sets;
};

/// Adds PROBLEM.yaml and --set to a subcommand.
void add_problem_options(CLI::App& cmd, ProblemOptions& o);
/// Loads the problem, applying --set overrides; `solver_type` (e.g. from --solver) replaces the file's solver section (see Problem::load).
std::shared_ptr<const Problem> load_problem(Context& ctx, const ProblemOptions& o, const std::string& solver_type = {});
/// Adds (or replaces: the last --set of a key wins) "key=value" in a list of --set assignments.
void put_set(std::vector<std::string>& sets, const std::string& assignment);
/// Checks --set overrides were all used (call after building everything that reads config).
void check_overrides(const Problem& p);

using CommandAdder = void (*)(CLI::App& app, Context& ctx);
void add_validate_command(CLI::App& app, Context& ctx);
void add_list_command(CLI::App& app, Context& ctx);
void add_simulate_command(CLI::App& app, Context& ctx);
void add_evaluate_command(CLI::App& app, Context& ctx);  // cmd_evaluate.cpp
void add_train_command(CLI::App& app, Context& ctx);     // cmd_train.cpp
void add_tune_command(CLI::App& app, Context& ctx);      // cmd_tune.cpp
void add_compare_command(CLI::App& app, Context& ctx);   // cmd_compare.cpp
void add_sweep_command(CLI::App& app, Context& ctx);     // cmd_sweep.cpp
void add_bench_command(CLI::App& app, Context& ctx);     // cmd_bench.cpp

}  // namespace mdp::app
