#include "mdp/stop.hpp"

#include <algorithm>
#include <limits>

namespace mdp {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::completed:
      return "completed";
    case SolveStatus::converged:
      return "converged";
    case SolveStatus::evaluation_budget:
      return "evaluation budget";
    case SolveStatus::time_budget:
      return "time budget";
    case SolveStatus::interrupted:
      return "interrupted";
    case SolveStatus::nothing_to_do:
      return "nothing to do";
  }
  return "unknown";
}

StopCondition::StopCondition(const std::atomic<bool>* interrupt, double max_seconds) : interrupt_(interrupt) {
  if (max_seconds > 0) {
    has_deadline_ = true;
    deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_seconds));
  }
}

double StopCondition::seconds_left() const {
  if (!has_deadline_) return std::numeric_limits<double>::infinity();
  return std::max(0.0, std::chrono::duration<double>(deadline_ - Clock::now()).count());
}

StopCondition StopCondition::with_time_limit(double max_seconds) const {
  if (!(max_seconds > 0)) return *this;
  StopCondition out(interrupt_, max_seconds);
  if (has_deadline_) out.deadline_ = std::min(out.deadline_, deadline_);
  return out;
}

}  // namespace mdp
