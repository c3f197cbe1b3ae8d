#pragma once
// Maps plugin names to factories, by kind. Each module exports an explicit registration
// function (no static initialisers, which static linking drops); the program calls them all.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/plugin.hpp"
#include "mdp/signals.hpp"
#include "mdp/space.hpp"

namespace mdp {

class Problem;

/// What a model-side plugin may know when it is built.
struct BuildContext {
  const StateSpace& state;
  const ActionSet& actions;
  double dt;
  /// The transition's info names (for rewards and sensors that read them); empty for transitions.
  std::vector<std::string> transition_info;
  /// The built transition, for rewards and sensors that derive bounds from the model (e.g. the
  /// cabin reward's worst case); null while the transition itself is built.
  const Transition* transition = nullptr;
  /// The problem's exogenous signals, in the order of the `signals` span the *_with_signals calls
  /// receive (mdp/signals.hpp); empty when it declares none.
  std::vector<std::string> signals = {};
  /// The signals themselves (their declared bounds); null when the problem declares none.
  const SignalSet* signal_set = nullptr;
};

template <class T>
using ModelFactory = std::function<std::unique_ptr<T>(const BuildContext&, const ConfigNode&)>;
template <class T>
using ProblemFactory = std::function<std::unique_ptr<T>(const Problem&, const ConfigNode&)>;
using PolicyLoader = std::function<std::unique_ptr<Controller>(const Problem&, const std::filesystem::path&)>;

/// What a controller type declares about itself, for front ends that treat some kinds apart.
struct ControllerTraits {
  /// It plans on the problem's own model each step (an MPC): compare makes it a row only on request
  /// (--mpc, --mismatch), times its decisions and tunes its planning grid.
  bool model_predictive = false;
};

template <class F>
struct Entry {
  std::string description;
  F factory;
};

class Registry {
 public:
  void add_transition(const std::string& name, std::string description, ModelFactory<Transition> f);
  void add_reward(const std::string& name, std::string description, ModelFactory<Reward> f);
  void add_sensor(const std::string& name, std::string description, ModelFactory<Sensor> f);
  void add_start(const std::string& name, std::string description, ModelFactory<StartDistribution> f);
  void add_controller(const std::string& name, std::string description, ProblemFactory<Controller> f,
                      ControllerTraits traits = {});
  void add_solver(const std::string& name, std::string description, ProblemFactory<Solver> f);
  /// `magic` is the first bytes of the policy file format this loader reads.
  void add_policy_loader(const std::string& magic, std::string description, PolicyLoader f);

  /// Build by the node's `type:`; unknown names are ConfigErrors listing what is registered.
  /// Every node is finish()ed, so unknown keys are reported.
  std::unique_ptr<Transition> make_transition(const BuildContext& ctx, const ConfigNode& node) const;
  std::unique_ptr<Reward> make_reward(const BuildContext& ctx, const ConfigNode& node) const;
  std::unique_ptr<Sensor> make_sensor(const BuildContext& ctx, const ConfigNode& node) const;
  std::unique_ptr<StartDistribution> make_start(const BuildContext& ctx, const ConfigNode& node) const;
  std::unique_ptr<Controller> make_controller(const Problem& p, const ConfigNode& node) const;
  /// (--solver TYPE reaches here as a section {type: TYPE}: see Problem::load.)
  std::unique_ptr<Solver> make_solver(const Problem& p, const ConfigNode& node) const;
  std::unique_ptr<Controller> load_policy(const Problem& p, const std::filesystem::path& file) const;
  bool has_solver(const std::string& name) const { return solvers_.count(name) > 0; }
  /// The traits a controller type was registered with (default traits for an unknown type).
  ControllerTraits controller_traits(const std::string& type) const;

  /// dlopen()s a plugin library and calls its `extern "C" void mdp_register_plugins(mdp::Registry&)`.
  /// Idempotent: a library already loaded into this registry (by any path to the same file) is
  /// not registered again, so a problem naming it may be loaded any number of times. It writes
  /// the registry: not concurrently with other use of it.
  void load_library(const std::filesystem::path& file);

  /// Kind -> (name -> description), for `mdp list`.
  std::map<std::string, std::map<std::string, std::string>> catalogue() const;

 private:
  // Declared first so it is destroyed last: factories may hold code from these libraries.
  std::vector<std::shared_ptr<void>> libraries_;  ///< keeps dlopen handles alive
  std::set<std::filesystem::path> loaded_paths_;  ///< canonical paths of the libraries loaded
  std::map<std::string, Entry<ModelFactory<Transition>>> transitions_;
  std::map<std::string, Entry<ModelFactory<Reward>>> rewards_;
  std::map<std::string, Entry<ModelFactory<Sensor>>> sensors_;
  std::map<std::string, Entry<ModelFactory<StartDistribution>>> starts_;
  std::map<std::string, Entry<ProblemFactory<Controller>>> controllers_;
  std::map<std::string, ControllerTraits> controller_traits_;
  std::map<std::string, Entry<ProblemFactory<Solver>>> solvers_;
  std::map<std::string, Entry<PolicyLoader>> policy_loaders_;
};

/// Registers the core's own plugins (uniform start, state/mean sensors, constant controller).
void register_core_plugins(Registry& registry);

}  // namespace mdp

/// Signature an external plugin library exports.
extern "C" {
using mdp_register_plugins_fn = void (*)(mdp::Registry&);
}
