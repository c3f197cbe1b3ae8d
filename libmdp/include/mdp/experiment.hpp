#pragma once
// The experiment a problem declares for `mdp compare` (its top-level `experiment:` section): which
// named controllers are rows and which are tuned, the learners' seeds and search, the parity
// re-tunes, the references, the studies, the front and the mismatch levels (docs/experiment.md).
// A file without the section gets default_experiment(). Read strictly: FILE:LINE:COL errors,
// unknown keys refused. Checks that need the problem loaded (names, keys a solver reads, grid
// sizes) are the plan's (mdp compare), which has the positions kept here for its messages.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mdp/config.hpp"

namespace mdp {

/// One point of a grid tuning: (parameter, value) pairs.
using ExperimentGridPoint = std::vector<std::pair<std::string, double>>;

/// A named controller tuned over declared points instead of NLopt (e.g. a model-predictive one's
/// horizon and block): each point evaluated on `train_scenarios`.
struct ExperimentGridTuning {
  std::string controller;
  std::vector<ExperimentGridPoint> points, quick_points;  ///< quick_points empty: points
  long train_scenarios = 20;
  std::string where;  ///< FILE:LINE:COL
};

struct ExperimentControllers {
  std::optional<std::vector<std::string>> rows;  ///< empty: every named controller not model-predictive
  std::string rows_where;
  enum class Tune { all, none, listed };
  Tune tune = Tune::all;                 ///< all: every row with parameters
  std::vector<std::string> tune_listed;  ///< Tune::listed
  std::string tune_where;
  long evaluations = 120;       ///< per NLopt tuning
  long quick_evaluations = 12;  ///< with --quick
  std::vector<ExperimentGridTuning> grids;
};

struct ExperimentLearners {
  int seeds = 3;
  bool tune = true;       ///< the learner's search (rl@tuned) where the solver declares solver.tune
  long max_episodes = 0;  ///< the search's last rung (0: a quarter of solver.episodes; --quick: all)
  int rungs = 4, quick_rungs = 3;
  int first_rung = 27, quick_first_rung = 9;
};

struct ExperimentParity {
  int rows = 3;                  ///< re-tune this many best tuned controllers (0: none)
  std::string budget = "steps";  ///< steps (reproducible) | cpu (measured, not reproducible)
};

/// A reference row: a solver section solved on the problem (`optimal`, kind oracle), or a named
/// controller (kind reference).
struct ExperimentReference {
  std::string controller;                                     ///< set: a named controller as a reference row
  std::string type;                                           ///< a solver type (the solver reference)
  long hold = 0;                                              ///< 0: the solver's default
  std::vector<std::pair<std::string, int>> grid, quick_grid;  ///< quick_grid empty: grid halved up
  std::vector<std::string> constant;  ///< state variables held constant over an episode (declared)
  double point_actions_limit = 2e6, quick_point_actions_limit = 2e5;
  double memory_gib = 0;  ///< > 0: the solver's own memory limit (its max_memory_gib), checked in the plan
  std::string where, grid_where, quick_grid_where, limit_where;  ///< FILE:LINE:COL
  /// The grid at `quick` or full size: quick_grid, or with none each count halved, rounded up.
  std::vector<std::pair<std::string, int>> grid_for(bool quick) const;
  /// The solver section for `quick` (YAML text, its grid the declared one).
  std::string section(bool quick) const;
  /// The grid's point count times `actions`, at `quick` or full size.
  double point_actions(bool quick, std::size_t actions) const;
};

/// A sweep of one configuration key with short trainings (e.g. the learning-rate study).
struct ExperimentStudy {
  std::string name;                 ///< output NAME.json, plots/NAME
  std::string key;                  ///< e.g. solver.alpha
  std::vector<std::string> values;  ///< as typed
  long episodes = 2000, quick_episodes = 400;
  std::string label;   ///< x axis (default: the key)
  std::string title;   ///< plot title's start (default: "NAME study")
  bool log_x = false;  ///< a logarithmic x axis
  std::string where, key_where;
};

/// The front (--front): learners along one key (default: report.front's key and values).
struct ExperimentFront {
  std::string key;
  std::vector<double> values;
  std::string where;
};

struct ExperimentSpec {
  bool declared = false;  ///< the file has an `experiment:` section
  std::string where;      ///< its FILE:LINE:COL
  ExperimentControllers controllers;
  ExperimentLearners learners;
  ExperimentParity parity;
  /// Empty optional: the default (the solver reference where its grid fits); empty list: none.
  std::optional<std::vector<ExperimentReference>> references;
  std::vector<ExperimentStudy> studies;
  std::optional<ExperimentFront> front;
  std::vector<double> mismatch;
};

/// Reads `experiment:` from `node` (a problem file's root); the default when absent.
ExperimentSpec read_experiment(const ConfigNode& root);
/// The problem file's experiment, read from the file with the `--set experiment.*` overrides.
ExperimentSpec load_experiment(const std::filesystem::path& file, const std::vector<std::string>& sets);
/// The solver type of the default reference (used where the registry has it).
std::string default_reference_type();

}  // namespace mdp
