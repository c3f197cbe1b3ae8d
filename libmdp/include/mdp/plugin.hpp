#pragma once
// The plugin interfaces a YAML problem names by `type:`. Virtual calls sit only at these
// boundaries; implementations keep their per-step work allocation-free.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/params.hpp"
#include "mdp/rng.hpp"
#include "mdp/space.hpp"
#include "mdp/stop.hpp"
#include "mdp/training_log.hpp"

namespace mdp {

class Problem;
struct EvalSummary;
struct Episode;

/// Drives a transition through a logged run (`mdp fit`): inputs held over intervals of any length,
/// with values that need not be in the action set (a logger records what the car did, not what a
/// controller of this problem would choose). Stateful (it may cache a discretisation per distinct
/// input and interval): one per thread, built by Transition::make_replay.
class Replay {
 public:
  virtual ~Replay() = default;
  /// x_next = the state `duration` s after x with the action values `inputs` held (one per action
  /// dimension, within its bounds). x_next may not alias x.
  virtual void advance(std::span<const double> x, std::span<const double> inputs, double duration,
                       std::span<double> x_next) = 0;
  /// The same with the exogenous signals held over the interval (BuildContext::signals order, as
  /// logged at its start). The default ignores them: for transitions that read no signal.
  virtual void advance_with_signals(std::span<const double> x, std::span<const double> inputs,
                                    std::span<const double> /*signals*/, double duration, std::span<double> x_next) {
    advance(x, inputs, duration, x_next);
  }
};

/// The model: x' = T(x, a). Immutable; any randomness comes from the generator passed in.
class Transition {
 public:
  virtual ~Transition() = default;
  /// Names of the per-step values step() writes into `info` (e.g. heat-pump power "Q_h").
  virtual std::vector<std::string> info_names() const { return {}; }
  /// Advances one control step. Must not allocate.
  virtual void step(std::span<const double> x, std::span<const double> action, std::span<double> x_next,
                    std::span<double> info, Rng& rng) const = 0;
  /// The same step with the exogenous signals held over it (sampled at its start, in
  /// BuildContext::signals order). Problem::step calls this one when the problem declares signals;
  /// the default ignores them. Must not allocate.
  virtual void step_with_signals(std::span<const double> x, std::span<const double> action,
                                 std::span<const double> /*signals*/, std::span<double> x_next, std::span<double> info,
                                 Rng& rng) const {
    step(x, action, x_next, info, rng);
  }
  /// Terminal states end the episode (learning does not bootstrap from them).
  virtual bool is_terminal(std::span<const double> /*x*/) const { return false; }
  /// A replay of held inputs of any value and duration; nullptr (the default): this transition
  /// steps action-set values over dt only, and Problem::make_replay falls back to step().
  virtual std::unique_ptr<Replay> make_replay() const { return nullptr; }
};

/// r(x, a, x'), with its named terms (which sum to the reward) and extra per-step values.
class Reward {
 public:
  virtual ~Reward() = default;
  virtual std::vector<std::string> term_names() const = 0;
  virtual std::vector<std::string> info_names() const { return {}; }
  /// Returns the reward; writes the terms and info. `step_info` is the transition's info.
  virtual double evaluate(std::span<const double> x, std::span<const double> action, std::span<const double> x_next,
                          std::span<const double> step_info, std::span<double> terms, std::span<double> info) const = 0;
  /// The same with the signals held over the step (see Transition::step_with_signals).
  virtual double evaluate_with_signals(std::span<const double> x, std::span<const double> action,
                                       std::span<const double> x_next, std::span<const double> step_info,
                                       std::span<const double> /*signals*/, std::span<double> terms,
                                       std::span<double> info) const {
    return evaluate(x, action, x_next, step_info, terms, info);
  }
  /// The worst reward a single step can give (absorbing out-of-bounds states pay it).
  virtual double worst() const = 0;
};

/// What a controller sees of one variable: a function of the state and the last action taken.
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual double read(std::span<const double> x, std::span<const double> last_action) const = 0;
  /// The same with the signals at the current time (those the next step holds).
  virtual double read_with_signals(std::span<const double> x, std::span<const double> last_action,
                                   std::span<const double> /*signals*/) const {
    return read(x, last_action);
  }
};

/// Draws start states.
class StartDistribution {
 public:
  virtual ~StartDistribution() = default;
  virtual void sample(Rng& rng, std::span<double> x) const = 0;
};

/// What a controller receives each step.
struct Observation {
  std::span<const double> state;
  std::span<const double> sensors;      ///< in the problem's sensor order
  std::span<const double> last_action;  ///< the problem's initial_action at step 0
  int step = 0;
  std::span<const double> signals = {};  ///< exogenous signals now (held over the next step)
  /// The scenario's signal draws (what fixes the signals' whole trajectory): for planners given a
  /// perfect forecast (mpc `forecast: perfect`); empty where the observer does not provide them.
  std::span<const double> draws = {};
};

/// A policy: maps observations to action indices. Stateful controllers keep episode state and
/// reset it in reset(); clone() gives an independent copy for another thread.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::size_t act(const Observation& obs) = 0;
  virtual void reset() {}
  virtual std::unique_ptr<Controller> clone() const = 0;
  /// Tunable parameters with bounds (empty for learned policies).
  virtual ParameterSet parameters() const { return {}; }
  /// Sets parameters by position (as returned by parameters()). Values are clamped to bounds.
  virtual void set_parameters(std::span<const double> /*values*/) {}
};

/// Progress and hooks a solver reports through.
struct SolveHooks {
  std::function<void(long done, long total, const std::string& status)> progress;
  StopCondition stop;  ///< Ctrl-C and/or a deadline: checkpoint and return with its status
  /// After each learning-curve row, the log so far (the front ends write it to files as it grows).
  std::function<void(const TrainingLog& log)> on_evaluation;
};

struct SolveOptions {
  std::uint64_t seed = 1;
  std::filesystem::path out_dir;  ///< empty: write nothing
  long eval_every = 0;            ///< 0: solver's default
  long checkpoint_every = 0;      ///< 0: no checkpoints
  bool resume = false;
  int threads = 1;  ///< threads a solver may use internally
  /// Where a solver measures itself while it runs (learning curves, its final rollout); nullptr:
  /// the problem's test set. A tuner points it at training scenarios so no choice sees the test set.
  const std::vector<std::vector<double>>* eval_scenarios = nullptr;
};

/// A change in a solver's own schedule worth marking on its learning curve (an exploration switch,
/// a step-size change), at the episode where it takes effect.
struct ScheduleEvent {
  long episode = 0;
  std::string label;  ///< e.g. "ε 0.1 → 0.01"
};

struct SolveResult {
  std::unique_ptr<Controller> policy;
  SolveStatus status = SolveStatus::completed;
  long episodes = 0;  ///< episodes (or evaluations) done
  long env_steps = 0;
  double seconds = 0.0;
  std::filesystem::path policy_file;  ///< written policy, loadable as a controller spec
  TrainingLog log;                    ///< the learning curve and timings it measured (empty: none)
  /// Its final rollout of the policy on SolveOptions::eval_scenarios, when it made one there (a
  /// planner whose rollout is its costly part: the front ends use it instead of evaluating again).
  std::shared_ptr<const EvalSummary> evaluation;
  /// What it estimates of itself, by name (the dynamic-programming solver: `grid_estimate`, the grid's
  /// value of the mean reward over those scenarios).
  std::map<std::string, double> estimates;
};

/// A learning solver's inner loop alone, for benchmarks (`mdp bench`): whole learning episodes at
/// the solver's settings and initial exploration, nothing evaluated, nothing written.
class LearningLoop {
 public:
  virtual ~LearningLoop() = default;
  /// Learns through one episode from x0 (Problem::sample_start's layout); returns its return.
  virtual double run_episode(Episode& ep, std::span<const double> x0, Rng& explore) = 0;
  /// Environment steps learned from so far.
  virtual long steps() const = 0;
};

/// A solver: builds a policy for a problem. OMPL-style parameter set with ranges.
class Solver {
 public:
  virtual ~Solver() = default;
  /// Its learning loop alone, for `mdp bench` (nullptr: nothing to time step by step, e.g. a planner).
  virtual std::unique_ptr<LearningLoop> learning_loop(const Problem& /*p*/) const { return nullptr; }
  virtual ParameterSet parameters() const { return {}; }
  /// The schedule events a solve with these settings passes through (empty: none).
  virtual std::vector<ScheduleEvent> schedule() const { return {}; }
  virtual SolveResult solve(const Problem& problem, const SolveOptions& options, const SolveHooks& hooks) = 0;
};

}  // namespace mdp
