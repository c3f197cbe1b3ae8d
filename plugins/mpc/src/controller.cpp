#include "mdp/mpc/controller.hpp"

#include <algorithm>

#include "mdp/error.hpp"

namespace mdp::mpc {

MpcController::MpcController(const Problem& problem, const MpcOptions& options)
    : problem_(&problem),
      options_(options),
      search_(problem, decision_count(options.horizon, options.block), kMaxHorizon + options.terminal_hold,
              options.fused_step),
      relaxation_(problem, options.algorithm, options.max_evaluations, decision_count(options.horizon, options.block)),
      root_(problem.make_episode(problem.solver_seed())),
      start_(problem.scenario_size(), 0.0),
      last_(problem.initial_action_index()) {
  root_.hold_signals = options_.forecast == MpcOptions::Forecast::hold;
  if (options_.reachable_bound) {
    step_bounds_.resize(static_cast<std::size_t>(kMaxHorizon + options_.terminal_hold));
    bound_work_.resize(4 * problem.state_space().dims().size());
  }
  params_.add({"horizon", static_cast<double>(options.horizon), 1, kMaxHorizon, true, "look-ahead in control steps"});
  params_.add({"block", static_cast<double>(options.block), 1, kMaxBlock, true, "steps each planned action is held"});
  apply_parameters();
}

void MpcController::set_parameters(std::span<const double> values) {
  params_.assign(values);
  apply_parameters();
}

// Sizes every buffer for the new (H, B), so act() never allocates.
void MpcController::apply_parameters() {
  options_.horizon = static_cast<int>(params_.value(0));
  options_.block = std::min(static_cast<int>(params_.value(1)), options_.horizon);
  const int decisions = decision_count(options_.horizon, options_.block);
  search_.reserve(decisions, kMaxHorizon + options_.terminal_hold);
  relaxation_.reserve(decisions);
  const auto n = static_cast<std::size_t>(decisions);
  blocks_.resize(n);
  plan_.resize(n);
  hint_.resize(n);
  plan_size_ = std::min(plan_size_, n);
}

void MpcController::reset() {
  plan_size_ = 0;
  last_ = problem_->initial_action_index();
}

std::size_t MpcController::split(int steps) {
  const std::size_t n = static_cast<std::size_t>(decision_count(steps, options_.block));
  for (std::size_t d = 0; d < n; ++d)
    blocks_[d] = std::min(options_.block, steps - static_cast<int>(d) * options_.block);  // the last one shorter
  return n;
}

// The root of the plans: the observed state at the observed step, with the signals as the forecast has them.
void MpcController::start_root(const Observation& obs) {
  const Problem& p = *problem_;
  if (p.signals().empty()) return p.reset(root_, obs.state);
  if (options_.forecast == MpcOptions::Forecast::hold) {
    p.reset_at(root_, obs.state, obs.step);  // (the default draws: replaced by the values now)
    std::copy(obs.signals.begin(), obs.signals.end(), root_.signals.begin());
    std::copy(obs.signals.begin(), obs.signals.end(), root_.step_signals.begin());
    return;
  }
  if (obs.draws.size() != p.signals().draw_count())
    throw Error("mpc (forecast: perfect): the observation carries no signal draws to forecast the signals from");
  std::copy(obs.state.begin(), obs.state.end(), start_.begin());
  std::copy(obs.draws.begin(), obs.draws.end(), start_.begin() + static_cast<std::ptrdiff_t>(obs.state.size()));
  p.reset_at(root_, start_, obs.step);
}

std::size_t MpcController::act(const Observation& obs) {
  const Problem& p = *problem_;
  const int left = p.horizon() - obs.step;
  const int steps = std::min(options_.horizon, left);
  // Past the horizon, or in an absorbed (illegal) state, every action is worth the same: keep the last.
  if (steps <= 0 || !p.state_space().contains(obs.state)) return last_;
  start_root(obs);
  if (root_.terminated) return last_;
  root_.rng.reseed(p.solver_seed());  // the same plan for the same state, whatever came before
  const std::size_t n = split(steps);
  const int tail = std::min(options_.terminal_hold, left - steps);
  PlanSpec spec{std::span<const int>(blocks_.data(), n),
                tail,
                options_.discounted ? p.discount() : 1.0,
                options_.step_reward_bound,
                {}};
  if (options_.reachable_bound) {
    const std::span<double> bounds(step_bounds_.data(), static_cast<std::size_t>(steps + tail));
    if (p.reward_bounds(obs.state, bounds, bound_work_)) spec.step_bounds = bounds;
  }
  std::copy_n(plan_.begin(), plan_size_, hint_.begin());
  const std::span<const std::size_t> hint(hint_.data(), plan_size_);
  std::span<const std::size_t> best;
  if (options_.method == MpcOptions::Method::relaxation) {
    last_value_ = relaxation_.search(root_, spec, hint);
    best = relaxation_.best();
  } else {
    last_value_ = search_.search(root_, spec, hint);
    best = search_.best();
  }
  std::copy(best.begin(), best.end(), plan_.begin());
  plan_size_ = n;
  last_ = plan_[0];
  return last_;
}

std::unique_ptr<Controller> make_mpc(const Problem& problem, const ConfigNode& node) {
  return std::make_unique<MpcController>(problem, read_options(problem, node));
}

}  // namespace mdp::mpc
