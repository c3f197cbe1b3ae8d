#pragma once
// A problem: spaces, model, reward, start distribution, sensors, horizon and scenario sets,
// loaded from one YAML file. The Problem is immutable after loading; everything that changes
// during a rollout lives in an Episode (Drake's context), so rollouts run in parallel.
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/fit_spec.hpp"
#include "mdp/objective.hpp"
#include "mdp/observation.hpp"
#include "mdp/planning_step.hpp"
#include "mdp/plant_variation.hpp"
#include "mdp/plugin.hpp"
#include "mdp/registry.hpp"
#include "mdp/report_spec.hpp"
#include "mdp/rng.hpp"
#include "mdp/search_space.hpp"
#include "mdp/signals.hpp"
#include "mdp/space.hpp"

namespace mdp {

/// Gymnasium-style step result: time limits truncate, goals terminate.
struct StepOutcome {
  double reward = 0.0;
  bool terminated = false;  ///< reached a terminal state: do not bootstrap
  bool truncated = false;   ///< hit the horizon: bootstrap
  bool absorbed = false;    ///< this step left the legal region (or the state already had)
};

/// Mutable per-rollout state. Allocate once (Problem::make_episode) and reuse: step() allocates nothing.
struct Episode {
  std::vector<double> x;             ///< current state
  std::vector<double> prev;          ///< state at the start of the last step
  std::vector<double> action;        ///< values of the last action (initial_action before the first)
  std::vector<double> info;          ///< transition info of the last step
  std::vector<double> reward_info;   ///< reward info of the last step
  std::vector<double> terms;         ///< reward terms of the last step (+ out_of_bounds when configured)
  std::vector<double> sensors;       ///< sensor readings, filled by Problem::observe
  std::vector<double> draws;         ///< the scenario's signal draws (Problem::signals().draw_names())
  std::vector<double> signals;       ///< exogenous signals at time t: what the next step holds
  std::vector<double> step_signals;  ///< the signals the last step held (its start's samples)
  double reward = 0.0;               ///< reward of the last step
  std::size_t last_action = 0;
  int t = 0;
  bool absorbed = false;
  bool terminated = false;
  /// A planner's rollout that assumes the signals stay as they are now (no forecast): step() then
  /// holds every signal at its value instead of sampling the scenario's. Set by the rollout's owner
  /// after reset (which leaves it alone).
  bool hold_signals = false;
  Rng rng;
};

/// How a per-step signal is reduced to an episode metric. first_time: the time the signal first
/// exceeds 0.5 (never: the whole episode); never: 1 when it never exceeds 0.5, else 0.
struct MetricSpec {
  enum class Kind { mean, sum, integral, first_time, never, final, max, min };
  std::string name;
  Kind kind = Kind::mean;
  std::string signal;
  double scale = 1.0;
  std::string unit;
  /// Where the signal lives in an Episode after a step.
  enum class Source { state, action, info, reward_info, term, reward, signal };
  Source source = Source::state;  ///< state: at the end of the step; signal: held over the step
  std::size_t index = 0;          ///< into that vector (unused for reward)
};

struct ScenarioSetSpec {
  std::size_t count = 200;
  std::uint64_t seed = 1;
};

class Problem {
 public:
  /// Loads a problem file. Throws ConfigError naming FILE:LINE:COL and key on any bad input.
  /// `solver_type`, when given and not the file's, replaces the solver section with one of that
  /// type that reads its keys from `--set solver.*` overrides only (`mdp train --solver TYPE`).
  /// Loading records every value used into the configuration document, then freezes it: the
  /// problem is immutable and may be shared by threads.
  static std::shared_ptr<const Problem> load(const std::filesystem::path& file, Registry& registry,
                                             std::vector<Override> overrides = {}, const std::string& solver_type = {});
  /// Same, from text (tests, fuzzing). `base_dir` resolves relative file names.
  static std::shared_ptr<const Problem> load_string(const std::string& text, const std::string& display_name,
                                                    Registry& registry, std::vector<Override> overrides = {},
                                                    std::filesystem::path base_dir = {},
                                                    const std::string& solver_type = {});

  const std::string& name() const { return name_; }
  const std::filesystem::path& source_file() const { return source_file_; }
  const StateSpace& state_space() const { return state_; }
  const ActionSet& actions() const { return actions_; }
  double dt() const { return dt_; }
  int horizon() const { return horizon_; }
  double discount() const { return discount_; }
  const Transition& transition() const { return *transition_; }
  const Reward& reward() const { return *reward_; }
  const Registry& registry() const { return *registry_; }
  std::uint64_t space_hash() const { return space_hash_; }

  std::span<const double> initial_action() const { return initial_action_; }
  std::size_t initial_action_index() const { return initial_action_index_; }
  std::vector<std::string> sensor_names() const;
  std::optional<std::size_t> find_sensor(std::string_view name) const;
  const Sensor& sensor(std::size_t i) const { return *sensors_[i]; }
  const std::vector<std::string>& info_names() const { return info_names_; }
  const std::vector<std::string>& reward_info_names() const { return reward_info_names_; }
  const std::vector<std::string>& term_names() const { return term_names_; }  ///< incl. out_of_bounds
  const std::vector<MetricSpec>& metrics() const { return metrics_; }
  bool has_out_of_bounds() const { return !oob_dims_.empty(); }
  double out_of_bounds_penalty() const { return oob_penalty_; }

  /// The exogenous signals (`signals:`), sampled at each step's start and held over it.
  const SignalSet& signals() const { return signals_; }
  /// Values in a scenario: the start state, then the signal draws (signals().draw_names()).
  std::size_t scenario_size() const { return state_.size() + signals_.draw_count(); }

  /// Fixed, seeded scenario sets (start states, each followed by its signal draws when the problem
  /// declares signals: scenario_size() values), the same for every controller and run.
  const std::vector<std::vector<double>>& test_scenarios() const { return test_; }
  const std::vector<std::vector<double>>& train_scenarios() const { return train_; }
  /// Seed of the test set (its plants under a mismatch derive from it: scenario_plant_seed).
  std::uint64_t test_seed() const { return test_seed_; }
  /// Seed of the third stream, for solvers that draw their own start states.
  std::uint64_t solver_seed() const { return solver_seed_; }
  /// Draws a start state (x: the state's size) or a whole scenario (x: scenario_size(), the signal
  /// draws from the same generator after the state), for solvers that draw their own starts.
  void sample_start(Rng& rng, std::span<double> x) const;

  /// Named controllers declared in the problem (e.g. "bang-bang-air").
  std::vector<std::string> controller_names() const;
  std::unique_ptr<Controller> make_named_controller(const std::string& name) const;
  /// The `type:` of a named controller (throws for an unknown name).
  std::string controller_type(const std::string& name) const;
  /// The family reports group a named controller with: its `family:` key; else, for a law that
  /// names a `sensor:`, its type (bang-bang-air and bang-bang-et are both "bang-bang"); else its name.
  std::string controller_family(const std::string& name) const;
  /// What a named controller's type declares (Registry::controller_traits).
  ControllerTraits controller_traits(const std::string& name) const {
    return registry_->controller_traits(controller_type(name));
  }
  /// A new controller / solver built from a private copy of its section (ConfigNode::detached):
  /// safe from any thread; nothing is recorded into the problem.
  /// The solver of the file's section (or of the type given to load()).
  std::unique_ptr<Solver> make_solver() const;
  /// A solver of `type` (the file's own section when it is that type; else an empty section that
  /// reads `--set solver.*` only, and which the problem's resolved configuration does not show:
  /// to record it, pass the type to load()).
  std::unique_ptr<Solver> make_solver(const std::string& type) const;
  const std::string& solver_type() const { return solver_type_; }
  /// `solver.tune`: the solver's search space (`mdp tune --solver`); every key one the solver reads.
  const std::vector<SearchDim>& solver_search_space() const { return solver_search_; }
  /// Resolved configuration: every value the problem and its plugins used, defaults included.
  std::string resolved_yaml() const;
  const ConfigDocument& config() const { return *doc_; }
  /// `plant_variation:`: the transition keys a perturbed plant varies (empty: none declared).
  const std::vector<PlantVariation>& plant_variation() const { return plant_variation_; }
  /// The same file loaded again with `overrides` (replacing any override of the same key): a
  /// perturbed plant, a tuned variant. Nothing is written into this problem; safe from one thread
  /// at a time (building may load the file's plugin libraries into the registry).
  std::shared_ptr<const Problem> with_overrides(const std::vector<Override>& overrides) const;
  /// `fit:`: what `mdp fit` estimates from logged runs (nullptr: no such section).
  const FitSpec* fit() const { return fit_ ? &*fit_ : nullptr; }
  /// Replays logged inputs through the transition (run_log.hpp): the transition's own Replay, or
  /// one that steps action-set values over dt (check_replayable says which logs it takes). The
  /// problem must outlive it.
  std::unique_ptr<Replay> make_replay() const;
  /// The same for another transition of this problem's spaces (one of make_transition's).
  std::unique_ptr<Replay> make_replay(const Transition& transition) const;
  /// A transition built from the file's section with `overrides` (full paths, `transition.*`):
  /// a perturbed model without rebuilding the rest of the problem (`mdp fit`'s search). Nothing is
  /// recorded into this problem; safe from one thread at a time, as with_overrides.
  std::unique_ptr<Transition> make_transition(const std::vector<Override>& overrides) const;
  /// The `observation:` section (declared() false without one: the observation is the state).
  const ObservationSpec& observation() const { return observation_; }
  /// What reports of this problem show (the `report:` section, or defaults).
  const ReportSpec& report() const { return report_; }
  /// The figure experiments optimise and rank by, and its direction (`objective:`, or defaults).
  const Objective& objective() const { return objective_; }

  // --- episodes -----------------------------------------------------------------------------
  Episode make_episode(std::uint64_t seed = 0) const;
  /// Starts an episode at x0 (checked: finite and within the state space). x0 is a scenario
  /// (scenario_size() values) or a bare start state, which then takes the signals' default draws
  /// (SignalSet::default_draws).
  void reset(Episode& ep, std::span<const double> x0) const;
  /// The same at step t of the episode (0 <= t <= horizon): the signals sampled at t, so a planner
  /// rolling out from an observed state meets the scenario's signals from then on.
  void reset_at(Episode& ep, std::span<const double> x0, int t) const;
  /// Applies action index `a`. Checks the action and catches non-finite states and rewards at the
  /// step where they appear. Allocation-free.
  StepOutcome step(Episode& ep, std::size_t a) const;
  /// Fills ep.sensors and returns the observation for the controller.
  Observation observe(Episode& ep) const;
  /// The value of metric `m`'s signal after the last step.
  double signal(const Episode& ep, const MetricSpec& m) const;

  // --- bounds for planners ------------------------------------------------------------------
  /// Whether reward_bounds() works here: the transition and the reward bound themselves over
  /// boxes of states (mdp/box_bounds.hpp).
  bool bounds_rewards() const;
  /// Upper bounds on the rewards of the next bounds.size() steps from the legal, unabsorbed state
  /// x, whatever actions are taken: bounds[k] bounds the (k+1)-th step's reward, the out-of-bounds
  /// penalty included, and counts 0 for steps after a possible termination. `work` holds at least
  /// 4 x state dimensions. Returns false (nothing written) unless bounds_rewards(). Allocation-free.
  bool reward_bounds(std::span<const double> x, std::span<double> bounds, std::span<double> work) const;
  /// The fused step of this problem's transition and reward (mdp/planning_step.hpp), when its
  /// transition offers one; nullptr otherwise. The problem must outlive it.
  std::unique_ptr<PlanningStep> planning_step() const;

 private:
  Problem() = default;
  static std::shared_ptr<const Problem> build(ConfigNode root, Registry& registry, const std::string& solver_type);
  void read_solver(const ConfigNode& root, const std::string& type_override);
  void draw_scenarios(std::vector<std::vector<double>>& out, const ScenarioSetSpec& spec) const;
  [[noreturn]] void non_finite(const Episode& ep, const char* what, const std::string& name, double v) const;

  std::string name_;
  std::filesystem::path source_file_;
  StateSpace state_;
  ActionSet actions_;
  double dt_ = 1.0;
  int horizon_ = 1;
  double discount_ = 1.0;
  std::unique_ptr<Transition> transition_;
  std::unique_ptr<Reward> reward_;
  std::unique_ptr<StartDistribution> start_;
  std::vector<std::string> sensor_names_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
  SignalSet signals_;
  std::vector<std::string> info_names_, reward_info_names_, term_names_;
  std::vector<MetricSpec> metrics_;
  std::vector<std::size_t> oob_dims_;
  double oob_penalty_ = 0.0;
  std::vector<double> initial_action_;
  std::size_t initial_action_index_ = 0;
  std::vector<std::vector<double>> test_, train_;
  std::uint64_t solver_seed_ = 3;
  std::uint64_t space_hash_ = 0;
  std::vector<std::pair<std::string, ConfigNode>> controller_nodes_;
  std::optional<ConfigNode> solver_node_;
  ReportSpec report_;
  Objective objective_;
  std::string solver_type_;  ///< empty: no solver section
  std::vector<SearchDim> solver_search_;
  void check_search_keys() const;
  void read_plant_variation_section(const ConfigNode& root);
  void read_objective_and_report(const ConfigNode& root);
  std::vector<PlantVariation> plant_variation_;
  std::optional<FitSpec> fit_;
  void check_fit_keys() const;
  ObservationSpec observation_;
  std::uint64_t test_seed_ = 1001;
  std::optional<ConfigNode> root_;     ///< the document's root, for with_overrides
  std::string solver_type_requested_;  ///< load()'s solver_type, for with_overrides
  std::shared_ptr<ConfigDocument> doc_;
  Registry* registry_ = nullptr;
};

}  // namespace mdp
