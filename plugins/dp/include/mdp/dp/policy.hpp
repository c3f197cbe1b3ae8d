#pragma once
// The DP policy: at a stage boundary (or every step with `replan`) it simulates each action
// exactly up to the next boundary and adds the interpolated value there; it takes the best and
// holds it to the boundary, so its rollout follows the schedule the values were computed for.
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "mdp/dp/layout.hpp"
#include "mdp/dp/slice_solver.hpp"
#include "mdp/plugin.hpp"

namespace mdp::dp {

/// What clones share: the layout and, with constants: grid, every presolved slice. Immutable.
struct PolicyData {
  PolicyData(const Problem& problem, const DpOptions& options) : layout(problem, options) {}
  Layout layout;
  std::vector<std::vector<double>> constant_values;  ///< constants: grid -- values per constant variable
  std::vector<std::size_t> constant_stride;          ///< slice index strides (first constant fastest)
  std::vector<SliceValues> slices;                   ///< constants: grid -- one per value combination
  long model_steps = 0;                              ///< steps taken by the presolve
};

/// Throws Error when the tables these options need are past options.max_memory_gib (what
/// build_policy_data would refuse), without building them: the solver checks it when it is built.
void check_tables_fit(const Problem& problem, const DpOptions& options, int threads);

/// Builds the shared data; with constants: grid solves every slice (progress per slice; a set
/// `stop` flag returns null). Throws Error when the tables would not fit in memory.
std::shared_ptr<const PolicyData> build_policy_data(const Problem& problem, const DpOptions& options, int threads,
                                                    const SolveHooks* hooks = nullptr);

/// V_0 at each episode's start state, as controllers see it (shared by clones; for solve_optimal).
class EstimateLog {
 public:
  void record(std::span<const double> x0, double v);
  std::optional<double> find(std::span<const double> x0) const;

 private:
  mutable std::mutex mu_;
  std::map<std::vector<double>, double> values_;
};

class DpController final : public Controller {
 public:
  explicit DpController(std::shared_ptr<const PolicyData> data, std::shared_ptr<EstimateLog> log = nullptr);
  std::size_t act(const Observation& obs) override;
  void reset() override;
  std::unique_ptr<Controller> clone() const override;
  /// V at stage boundary k (0 at the horizon) and state x; solves x's slice first if needed.
  double value(int k, std::span<const double> x);

 private:
  void ensure_slice(std::span<const double> x);
  double slice_value(const SliceValues& s, int k, std::span<const double> x);

  std::shared_ptr<const PolicyData> data_;
  std::shared_ptr<EstimateLog> log_;
  const Problem* problem_;
  std::unique_ptr<SliceSolver> solver_;  ///< constants: episode -- this clone's own
  SliceValues slice_;                    ///< constants: episode -- the current episode's slice
  bool have_slice_ = false;
  Episode scratch_;
  std::vector<double> frac_, constants_;
  std::size_t held_ = 0;
  int held_from_ = 0, held_until_ = -1;  ///< the held action is valid for steps [from, until)
};

}  // namespace mdp::dp
