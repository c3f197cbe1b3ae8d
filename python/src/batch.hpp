#pragma once
// N episodes of one problem stepped together (the vector environment; the single environment is a
// batch of one). Every output lives in a buffer allocated once, which Python sees as numpy arrays
// without copies; a batch step allocates nothing.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/problem.hpp"
#include "obs_writer.hpp"
#include "pool.hpp"

namespace mdp::python {

/// How leaving the legal region (the problem's `out_of_bounds`) reads in Gymnasium terms.
enum class Absorbing {
  terminate,  ///< the step that leaves pays the penalty of every step left to the horizon and terminates
  horizon,    ///< as the evaluator runs it: the episode goes on, every step pays the penalty
};

/// Where Batch::step also writes its outputs (a vector env's copies, written by the workers that
/// step each chunk): f = obs (n x obs) | reward (n) | then, with infos, terms (terms x n) |
/// signals (metrics x n); u = terminated (n) | truncated (n) | absorbed (n). Null: no copies.
struct BatchOut {
  double* f = nullptr;
  std::uint8_t* u = nullptr;
};

class Batch {
 public:
  Batch(std::shared_ptr<const Problem> problem, std::size_t n, int threads, const std::string& scenario_set,
        Absorbing absorbing);

  const Problem& problem() const { return *p_; }
  std::size_t size() const { return n_; }
  int threads() const { return pool_.threads(); }
  const std::vector<std::vector<double>>& scenarios() const { return *scen_; }

  /// Resets every env whose mask byte is set to scenario next_scenario[i].
  void reset(std::span<const std::uint8_t> mask);
  using Out = BatchOut;
  /// Doubles and bytes an Out needs.
  std::size_t out_doubles() const { return n_ * (odim_ + 1 + (infos_ ? nterms_ + nmetrics_ : 0)); }
  std::size_t out_bytes() const { return 3 * n_; }
  /// One step of every env with actions[i]; envs whose last step ended are reset instead
  /// (Gymnasium's next-step autoreset: the action is ignored, reward 0, not done).
  void step(Out out = {});
  /// A batch of one: checks the action and steps env 0.
  void step_one(std::int64_t action);

  /// The episode of env i (read-only, for tests and pickling).
  Episode& episode(std::size_t i) { return eps_[i]; }
  /// false: steps leave terms and signals unwritten (a vector env without info arrays).
  void set_infos(bool on) { infos_ = on; }
  /// Restores obs/flags of env i from its episode (after its state was set from a pickle).
  void refresh(std::size_t i);

  // Buffers; Python holds views. obs: n rows (row-major). terms and signals: one row of n per term
  // or metric, so that each info array is one contiguous row.
  std::vector<double> obs, reward, terms, signals;
  std::vector<std::uint8_t> terminated, truncated, absorbed, pending_reset;
  std::vector<std::int64_t> actions, scenario, next_scenario, steps;

 private:
  void reset_env(std::size_t i, std::int64_t k);
  void step_env(std::size_t i);
  void write_obs(std::size_t i);
  void copy_out(const Out& out, std::size_t begin, std::size_t end) const;

  std::shared_ptr<const Problem> p_;
  std::size_t n_, odim_, nterms_, nmetrics_;  ///< odim_: the observation's size
  const std::vector<std::vector<double>>* scen_;
  Absorbing absorbing_;
  bool infos_ = true;
  std::vector<double> signal_scale_;  ///< per metric: its scale (times dt for integrals)
  std::vector<Episode> eps_;
  std::vector<ObsWriter> writers_;  ///< one per env (feature parsers are mutable)
  Pool pool_;
};

}  // namespace mdp::python
