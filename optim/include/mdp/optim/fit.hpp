#pragma once
// Model calibration (`mdp fit`): weighted least squares of a problem's `fit:` parameters against
// logged runs, with NLopt (a global stage of local searches from several starts, then one local
// search to convergence), the Gauss-Newton covariance at the optimum scaled by the residual
// variance, 95 % intervals, correlations and the errors per log and output. Generic: the keys,
// outputs and start-state rules all come from the problem file (mdp/fit_spec.hpp).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/problem.hpp"
#include "mdp/run_log.hpp"
#include "mdp/stop.hpp"

namespace mdp::optim {

struct FitOptions {
  int starts = 6;                   ///< the global stage's local searches (the file's values first)
  long max_evals = 4000;            ///< model simulations (of every log) in all
  double global_share = 0.6;        ///< share of max_evals the global stage may use
  std::string local = "LN_BOBYQA";  ///< NLopt derivative-free local algorithm (LN_*)
  std::uint64_t seed = 1;           ///< the global stage's start points
  int threads = 1;                  ///< logs simulated side by side (0: all cores)
  bool model = true;                ///< false: only the per-log start states (validation runs)
  std::vector<Override> fixed;      ///< extra overrides every simulation gets (e.g. a fit's estimates)
  std::function<void(long evals, long max_evals, double best)> progress;
  StopCondition stop;
};

struct FitParameter {
  std::string key;  ///< a `fit.parameters` key, or `initial.VAR` for a start state
  std::string log;  ///< the log a start state belongs to (empty: a model parameter)
  bool log_scale = false;
  double estimate = 0.0;
  double min = 0.0, max = 0.0;      ///< the declared bounds
  double sd = 0.0;                  ///< standard deviation in its scale (log: of the logarithm); NaN when undetermined
  double ci_lo = 0.0, ci_hi = 0.0;  ///< 95 % interval (NaN when undetermined)
  bool determined = true;
  bool at_bound = false;  ///< the estimate sits on a declared bound (the interval then says little)
};

/// The errors of one output in one log at the estimate (output units).
struct OutputError {
  std::string log, output;
  long count = 0;
  double rmse = 0.0, max_abs = 0.0;
};

struct FitResult {
  std::vector<FitParameter> parameters;          ///< model parameters, then each log's start states
  std::vector<std::vector<double>> correlation;  ///< NaN where undetermined
  std::vector<std::string> warnings;             ///< inseparable pairs, estimates on bounds
  std::vector<OutputError> errors;
  std::vector<double> cost_history;  ///< the best cost after each evaluation
  double cost = 0.0;                 ///< weighted sum of squared residuals at the estimate
  long residuals = 0;                ///< measured values compared
  double residual_variance = 0.0;    ///< cost / (residuals - determined parameters)
  long evals = 0;
  long failed_evals = 0;  ///< simulations that diverged or could not be built (scored worst)
  double seconds = 0.0;
  SolveStatus status = SolveStatus::completed;
  /// The model parameters' estimates as `--set` overrides (shortest round-trip text).
  std::vector<Override> overrides() const;
};

/// Fits `problem`'s `fit:` parameters (and each log's estimated start states) to `logs`.
FitResult fit_logs(const Problem& problem, const std::vector<RunLog>& logs, const FitOptions& options);

/// The measured and simulated values of one log at a fit's estimate, for plots: rows x outputs
/// each (NaN where not measured), in `problem.fit()->outputs`' order.
struct LogTrace {
  std::vector<double> time, measured, simulated;
};
/// `problem` is the fitted plant; `start` the log's start states (initial.VAR estimates).
LogTrace trace_log(const Problem& problem, const RunLog& log, const std::vector<FitParameter>& start);

/// NLopt derivative-free local algorithms accepted above.
std::vector<std::string> local_algorithm_names();

}  // namespace mdp::optim
