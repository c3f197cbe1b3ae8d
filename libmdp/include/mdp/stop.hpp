#pragma once
// One termination condition and one typed status for every long computation (solving, tuning,
// sweeps), after OMPL's PlannerTerminationCondition and PlannerStatus.
#include <atomic>
#include <chrono>
#include <string_view>

namespace mdp {

/// Why a solve or a tuning returned.
enum class SolveStatus {
  completed,          ///< ran its whole budget (episodes, evaluations, sweeps)
  converged,          ///< stopped early because it met its own tolerance
  evaluation_budget,  ///< an evaluation budget ended it
  time_budget,        ///< the wall-clock budget ended it
  interrupted,        ///< Ctrl-C (or the caller's flag): checkpointed where supported
  nothing_to_do,      ///< nothing to solve or tune (e.g. a controller with no parameters)
};

/// Stable lower-case names ("completed", "time budget", ...), for messages, files and JSON.
std::string_view to_string(SolveStatus status);
/// True for the statuses that leave a result the caller should not treat as finished.
inline bool is_interrupted(SolveStatus s) { return s == SolveStatus::interrupted; }

/// When to stop: a caller's interrupt flag (Ctrl-C) and/or a wall-clock deadline. A value type,
/// cheap to copy; the flag is only read. A default-constructed condition never fires.
class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;
  StopCondition() = default;
  explicit StopCondition(const std::atomic<bool>* interrupt, double max_seconds = 0.0);

  /// True once the flag is set or the deadline has passed.
  bool operator()() const { return interrupted() || timed_out(); }
  bool interrupted() const { return interrupt_ && interrupt_->load(std::memory_order_relaxed); }
  bool timed_out() const { return has_deadline_ && Clock::now() >= deadline_; }
  /// The status a computation that stopped because of this condition reports.
  SolveStatus status() const { return interrupted() ? SolveStatus::interrupted : SolveStatus::time_budget; }
  /// Seconds left before the deadline (infinity without one, 0 when past).
  double seconds_left() const;
  bool has_deadline() const { return has_deadline_; }
  /// The same flag with a deadline no later than `max_seconds` from now (0: unchanged).
  StopCondition with_time_limit(double max_seconds) const;

 private:
  const std::atomic<bool>* interrupt_ = nullptr;
  bool has_deadline_ = false;
  Clock::time_point deadline_{};
};

}  // namespace mdp
