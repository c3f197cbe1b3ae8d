// mdp train: trains a policy with the problem's solver into an output folder (see
// mdp/runs/train.hpp). Ctrl-C writes a checkpoint at the next episode boundary and exits.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/optim/learner_tune.hpp"
#include "mdp/progress.hpp"
#include "mdp/runs/train.hpp"

namespace mdp::app {
namespace {

// A signal handler can only reach a global; this flag is the one piece of global state, and only
// this command installs the handler.
std::atomic<bool> g_stop{false};

extern "C" void on_interrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void add_train_command(CLI::App& app, Context& ctx) {
  struct Opts {
    ProblemOptions problem;
    std::string solver, out, resume_dir, tuned;
    long episodes = 0, eval_every = 0, checkpoint_every = 0;
    std::uint64_t seed = 1;
    int threads = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("train",
                                 "train a policy with the problem's solver; writes DIR/policy.bin, "
                                 "DIR/learning_curve.csv, DIR/resolved.yaml and checkpoints");
  add_problem_options(*cmd, o->problem);
  cmd->add_option("--solver", o->solver, "solver type (default: the problem's solver section)");
  cmd->add_option("--tuned", o->tuned, "solver settings found by `mdp tune --solver` (FILE.yaml; --set still wins)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--episodes", o->episodes, "training episodes (shortcut for --set solver.episodes=N)")
      ->transform(whole_number(1));
  cmd->add_option("--seed", o->seed, "run seed (start states, exploration and dynamics streams derive from it)")
      ->transform(whole_number(0));
  cmd->add_option("--eval-every", o->eval_every, "evaluate the greedy policy on the test set every N episodes")
      ->transform(whole_number(1));
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "write DIR/checkpoint.bin every N episodes")
      ->transform(whole_number(1));
  cmd->add_option("--threads", o->threads, "threads for evaluations (0: all cores; results do not depend on it)")
      ->transform(thread_count());
  cmd->add_option("--out", o->out, "output folder DIR");
  cmd->add_option("--resume", o->resume_dir, "continue DIR from its last checkpoint (a fresh start when it has none)")
      ->expected(0, 1);
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([&ctx, o, cmd] {
    const bool resume = cmd->count("--resume") > 0;
    std::string out = o->out;
    if (resume && !o->resume_dir.empty()) {
      if (!out.empty() && std::filesystem::path(out) != std::filesystem::path(o->resume_dir))
        throw Error(fmt::format("--resume {} and --out {} name different folders", o->resume_dir, out));
      out = o->resume_dir;
    }
    if (out.empty()) throw Error("mdp train: give the output folder with --out DIR (or --resume DIR)");
    auto popts = o->problem;
    if (!o->tuned.empty()) {
      popts.sets.clear();
      for (const auto& ov : optim::read_tuned_solver(o->tuned)) popts.sets.push_back(ov.path + "=" + ov.text);
      for (const auto& s : o->problem.sets) put_set(popts.sets, s);
    }
    if (o->episodes > 0) popts.sets.push_back(fmt::format("solver.episodes={}", o->episodes));
    auto p = load_problem(ctx, popts, o->solver);  // builds the solver once: bad solver keys fail here

    runs::TrainOptions t;
    t.solver = o->solver;
    t.seed = o->seed;
    t.eval_every = o->eval_every;
    t.checkpoint_every = o->checkpoint_every;
    t.resume = resume;
    t.threads = o->threads;
    t.stop = StopCondition(&g_stop);
    std::unique_ptr<Progress> bar;
    std::string last_status;
    t.progress = [&](long done, long total, const std::string& status) {
      if (!bar) bar = std::make_unique<Progress>("train", total, !o->quiet);
      last_status = status;
      if (done < total) bar->update(done, status);  // finish() draws the last line
    };
    check_overrides(*p);
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    auto result = runs::train_to_dir(*p, out, t);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (bar) bar->finish(last_status);
    const double rate = result.seconds > 0 ? static_cast<double>(result.env_steps) / result.seconds : 0.0;
    if (is_interrupted(result.status)) {
      fmt::print(stderr,
                 "interrupted after {} episodes; checkpoint written to {}/checkpoint.bin\n"
                 "continue with: mdp train {} --resume {} (same --seed and --set values)\n",
                 result.episodes, out, o->problem.file, out);
      std::fflush(stderr);
      std::exit(130);
    }
    fmt::print(stderr, "trained {} episodes ({} steps) in {:.1f} s wall ({:.3g} steps/s); {}\n", result.episodes,
               result.env_steps, result.seconds, rate, last_status);
    if (result.policy_file.empty())  // (a solver returning its policy in memory only, e.g. a plugin's)
      fmt::print(stderr, "solver '{}' wrote no policy file: `mdp compare` evaluates its policy in the same run\n",
                 p->solver_type());
    else
      fmt::print("{}\n", result.policy_file.string());
  });
}

}  // namespace mdp::app
