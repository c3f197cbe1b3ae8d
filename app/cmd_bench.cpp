// mdp bench: steps per second of a problem's inner loops. Each measured loop is a section in
// bench_sections() (later sections, e.g. learning steps, are added to that list); every section
// runs single-threaded on preallocated buffers, so the timed loop allocates nothing.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/problem.hpp"

namespace mdp::app {
namespace {

struct BenchConfig {
  const Problem& problem;
  long steps = 0;
  std::size_t action = 0;  ///< the fixed action's index
  std::uint64_t seed = 1;
};

struct BenchRun {
  long steps = 0;
  double seconds = 0.0;  ///< thread CPU time
  double wall_seconds = 0.0;
  double checksum = 0.0;  ///< printed so the loop cannot be optimised away
};

struct BenchSection {
  std::string name;
  std::string description;
  std::function<BenchRun(const BenchConfig&)> run;
};

/// This thread's CPU time: the one-core figure, unaffected by other processes sharing the machine.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
using Clock = std::chrono::steady_clock;
struct Timer {
  Clock::time_point wall = Clock::now();
  double cpu = cpu_seconds();
};

/// Transition::step alone (virtual call, no reward, no checks). Random actions are drawn inside the
/// loop with the project's Rng (a few ns of the figure).
BenchRun transition_loop(const BenchConfig& c, bool random) {
  const Problem& p = c.problem;
  const Transition& T = p.transition();
  const auto& A = p.actions();
  // The first test scenario's start state; its signal draws (if any) give the signals, sampled per step.
  const auto& scenario = p.test_scenarios().front();
  const std::size_t n = p.state_space().size();
  std::vector<double> x(scenario.begin(), scenario.begin() + static_cast<std::ptrdiff_t>(n)), xn(n),
      info(p.info_names().size()), signals(p.signals().size());
  const std::span<const double> draws(scenario.data() + n, scenario.size() - n);
  Rng rng(c.seed), step_rng(c.seed + 1);
  const auto fixed = A.values(c.action);
  const Timer t0;
  for (long s = 0; s < c.steps; ++s) {
    const auto a = random ? A.values(static_cast<std::size_t>(rng.below(A.size()))) : fixed;
    if (signals.empty()) {
      T.step(x, a, xn, info, step_rng);
    } else {
      p.signals().sample(draws, p.dt() * static_cast<double>(s % p.horizon()), signals);
      T.step_with_signals(x, a, signals, xn, info, step_rng);
    }
    x.swap(xn);
  }
  return {c.steps, cpu_seconds() - t0.cpu, std::chrono::duration<double>(Clock::now() - t0.wall).count(),
          x[0] + (info.empty() ? 0.0 : info[0])};
}

/// Problem::step: transition, checks, out-of-bounds, reward; episodes restart over the test set.
BenchRun problem_loop(const BenchConfig& c, bool random) {
  const Problem& p = c.problem;
  const auto& starts = p.test_scenarios();
  Episode ep = p.make_episode(c.seed);
  Rng rng(c.seed);
  std::size_t next = 0;
  p.reset(ep, starts[next++ % starts.size()]);
  double sum = 0.0;
  const Timer t0;
  for (long s = 0; s < c.steps; ++s) {
    const std::size_t a = random ? static_cast<std::size_t>(rng.below(p.actions().size())) : c.action;
    const StepOutcome o = p.step(ep, a);
    sum += o.reward;
    if (o.terminated || o.truncated) p.reset(ep, starts[next++ % starts.size()]);
  }
  return {c.steps, cpu_seconds() - t0.cpu, std::chrono::duration<double>(Clock::now() - t0.wall).count(), sum};
}

/// The problem's learning solver's steps (act + learn + simulate) at its settings and initial
/// exploration rate, whole episodes from the solver's start distribution; no evaluation. Skipped
/// (0 steps) when the problem's solver has no learning loop to time (Solver::learning_loop).
BenchRun learning_loop(const BenchConfig& c) {
  const Problem& p = c.problem;
  if (p.solver_type().empty()) return {};
  const auto loop = p.make_solver()->learning_loop(p);
  if (!loop) return {};
  Rng starts(c.seed), explore(c.seed + 1);
  Episode ep = p.make_episode(c.seed + 2);
  std::vector<double> x0(p.scenario_size());
  double sum = 0.0;
  const Timer t0;
  while (loop->steps() < c.steps) {
    p.sample_start(starts, x0);
    sum += loop->run_episode(ep, x0, explore);
  }
  return {loop->steps(), cpu_seconds() - t0.cpu, std::chrono::duration<double>(Clock::now() - t0.wall).count(), sum};
}

std::vector<BenchSection> bench_sections() {
  return {
      {"transition-fixed", "Transition::step, one fixed action",
       [](const BenchConfig& c) { return transition_loop(c, false); }},
      {"transition-random", "Transition::step, uniform random actions",
       [](const BenchConfig& c) { return transition_loop(c, true); }},
      {"problem-fixed", "Problem::step (transition + reward + checks), fixed action",
       [](const BenchConfig& c) { return problem_loop(c, false); }},
      {"problem-random", "Problem::step, uniform random actions",
       [](const BenchConfig& c) { return problem_loop(c, true); }},
      // (named for the paper's learner; it times whichever learning solver the problem names)
      {"sarsa-learn", "the solver's learning step (act + learn + simulate), its initial epsilon", learning_loop},
  };
}

}  // namespace

void add_bench_command(CLI::App& app, Context& ctx) {
  struct Opts {
    ProblemOptions problem;
    long steps = 20'000'000;
    long action = -1;
    int repeat = 3;
    std::vector<std::string> only;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("bench", "steps per second of the problem's inner loops (one core)");
  add_problem_options(*cmd, o->problem);
  cmd->add_option("--steps", o->steps, "steps per timed run (default 2e7)")->transform(whole_number(1));
  cmd->add_option("--action", o->action, "fixed action index (default: the problem's initial_action)")
      ->transform(whole_number(0));
  cmd->add_option("--repeat", o->repeat, "timed runs per section; the fastest is reported (default 3)")
      ->transform(whole_number(1, 1000));
  cmd->add_option("--only", o->only, "run only these sections (repeatable)");
  cmd->callback([&ctx, o] {
    auto p = load_problem(ctx, o->problem);
    check_overrides(*p);
    if (o->action >= static_cast<long>(p->actions().size()))
      throw Error(fmt::format("--action {}: the action set has {} actions", o->action, p->actions().size()));
    const std::size_t action = o->action < 0 ? p->initial_action_index() : static_cast<std::size_t>(o->action);
    auto sections = bench_sections();
    for (const auto& name : o->only)
      if (std::none_of(sections.begin(), sections.end(), [&](const BenchSection& s) { return s.name == name; }))
        throw Error(fmt::format("--only {}: no such section", name));
    std::string act;
    const auto av = p->actions().values(action);
    for (std::size_t d = 0; d < av.size(); ++d)
      act += fmt::format("{}{}={}", d ? "," : "", p->actions().dim(d).name, av[d]);
    fmt::print("problem {}  fixed action {} ({})  {} steps x {} runs, best reported\n", p->name(), action, act,
               o->steps, o->repeat);
    fmt::print("{:<20} {:>14} {:>10} {:>14}  {}\n", "section", "steps/s (cpu)", "ns/step", "steps/s (wall)",
               "checksum");
    for (const auto& s : sections) {
      if (!o->only.empty() && std::find(o->only.begin(), o->only.end(), s.name) == o->only.end()) continue;
      BenchRun best;
      best.seconds = std::numeric_limits<double>::infinity();
      for (int r = 0; r < o->repeat; ++r) {
        const BenchRun run = s.run(BenchConfig{*p, o->steps, action, 1});
        if (run.seconds < best.seconds) best = run;
      }
      if (best.steps == 0) {
        fmt::print("{:<20} skipped (not applicable to this problem)\n", s.name);
        continue;
      }
      const double rate = static_cast<double>(best.steps) / best.seconds;
      fmt::print("{:<20} {:>14.4g} {:>10.2f} {:>14.4g}  {:.6g}\n", s.name, rate, 1e9 / rate,
                 static_cast<double>(best.steps) / best.wall_seconds, best.checksum);
    }
  });
}

}  // namespace mdp::app
