#pragma once
// Model calibration (`mdp fit`): weighted least squares of a problem's `fit:` parameters against
// logged runs, with NLopt (a global stage of local searches from several starts, then one local
// search to convergence), the Gauss-Newton covariance at the optimum scaled by the residual
// variance, 95 % intervals, correlations and the errors per log and output. Generic: the keys,
// outputs and start-state rules all come from the problem file (mdp/fit_spec.hpp).
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/problem.hpp"
#include "mdp/run_log.hpp"
#include "mdp/stop.hpp"

namespace mdp::optim {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct FitOptions {
  int starts = 6;                   ///< the global stage's local searches (the file's values first)
  long max_evals = 4000;            ///< model simulations (of every log) in all
  double global_share = 0.6;        ///< share of max_evals the global stage may use
  std::string local = "LN_BOBYQA";  ///< NLopt derivative-free local algorithm (LN_*)
  std::uint64_t seed = 1;           ///< the global stage's start points
  int threads = 1;                  ///< logs simulated side by side (0: all cores)
  bool model = true;                ///< false: only the per-log start states (validation runs)
  std::vector<Override> fixed;      ///< extra overrides every simulation gets (e.g. a fit's estimates)
  /// The first search's start, natural values of every coordinate (model parameters, then each
  /// log's start states); empty: the file's values and the middle of each start state's range.
  std::vector<double> start;
  int bootstrap = 0;  ///< bootstrap replicates (0: none; fit_bootstrap.cpp)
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
  double boot_lo = kNoValue, boot_hi = kNoValue;  ///< the bootstrap's 95 % percentile interval (NaN: none)
};

/// How the bootstrap intervals were made (FitOptions::bootstrap).
struct FitBootstrap {
  std::string method;  ///< "residual blocks" or "logs"; empty: not run (`reason` says why)
  std::string reason;
  int replicates = 0, failed = 0;  ///< refits made, and those that failed (left out)
  long block_length = 0;           ///< residual blocks: rows per block
  long blocks = 0;                 ///< residual blocks: the fewest of any log and output; logs: the logs
  double seconds = 0.0;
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
  FitBootstrap bootstrap;
  /// The model parameters' estimates as `--set` overrides (shortest round-trip text).
  std::vector<Override> overrides() const;
};

/// Bootstrap intervals of `result` (fit_logs's on `logs`): `options.bootstrap` refits from the
/// estimate on resampled data, the logs themselves when there are at least 10 of them, else the
/// residuals at the estimate in moving blocks of about n^(1/3) rows within each log and output
/// (they keep the residuals' autocorrelation) when each has at least 20 blocks; the 2.5 and 97.5
/// percentiles of the refits' estimates. Called by fit_logs.
void bootstrap_intervals(const Problem& problem, const std::vector<RunLog>& logs, const FitOptions& options,
                         FitResult& result);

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
