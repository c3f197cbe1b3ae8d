#pragma once
// Shared pieces of the `mdp` subcommands. Each subcommand lives in its own cmd_*.cpp and is
// added by an add_*_command function listed in main.cpp.
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mdp/config.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"
#include "run_record.hpp"

namespace mdp::app {

struct Context {
  Registry registry;
  std::mutex load_mutex;          ///< problem loading may load plugin libraries into the registry
  std::atomic<bool> stop{false};  ///< set on SIGINT: long runs checkpoint and return
  RunStart start;                 ///< the command line and clocks at start (run.json)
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
/// Loads the problem, applying --set overrides; `solver_type` (e.g. from --solver) replaces the file's solver section
/// (see Problem::load).
std::shared_ptr<const Problem> load_problem(Context& ctx, const ProblemOptions& o, const std::string& solver_type = {});
/// Adds (or replaces: the last --set of a key wins) "key=value" in a list of --set assignments.
void put_set(std::vector<std::string>& sets, const std::string& assignment);
/// Checks --set overrides were all used (call after building everything that reads config).
void check_overrides(const Problem& p);

/// Checks for numeric options whose messages say what a person needs, e.g. "--episodes: expected a
/// positive whole number, got 'abc'" (CLI11 puts the option's name in front). A whole number may
/// be written 2e7; the check rewrites it as 20000000 for the conversion that follows, so add it
/// with Option::transform (Option::check hands a validator a copy).
CLI::Validator whole_number(std::int64_t min, std::int64_t max = std::numeric_limits<std::int64_t>::max());
CLI::Validator real_number(double min, double max = std::numeric_limits<double>::infinity());
/// Worker-thread counts: 0 (all cores) or more.
CLI::Validator thread_count();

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
void add_report_command(CLI::App& app, Context& ctx);    // cmd_report.cpp
void add_fit_command(CLI::App& app, Context& ctx);       // cmd_fit.cpp

}  // namespace mdp::app
