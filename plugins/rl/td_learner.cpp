// The TD learner's episode loop and selection (see td_learner.hpp); the weights and traces are the
// TraceStore's, the per-algorithm target and trace discount td_rules.hpp's.
#include "mdp/rl/td_learner.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/rl/q_function.hpp"
#include "row_kernels.hpp"
#include "td_rules.hpp"

namespace mdp::rl {

std::string_view algorithm_name(TdAlgorithm a) noexcept {
  switch (a) {
    case TdAlgorithm::sarsa:
      return "sarsa-lambda";
    case TdAlgorithm::q_lambda:
      return "q-lambda";
    case TdAlgorithm::expected_sarsa:
      return "expected-sarsa";
    case TdAlgorithm::true_online_sarsa:
      return "true-online-sarsa";
  }
  return "?";
}

namespace {

TdSettings checked(TdSettings s, TdAlgorithm a) {
  if (!(s.alpha > 0) || !std::isfinite(s.alpha))
    throw Error(fmt::format("{}: alpha must be positive", algorithm_name(a)));
  if (a == TdAlgorithm::true_online_sarsa) s.accumulating = false;  // dutch traces
  return s;
}

}  // namespace

TdLearner::TdLearner(const Problem& problem, TileCoder coder, const TdSettings& settings, TdAlgorithm algorithm,
                     std::vector<FeatureSpec> features)
    : p_(&problem),
      s_(checked(settings, algorithm)),
      algo_(algorithm),
      beta_(settings.gamma * settings.lambda),
      store_(std::move(coder), settings.init, static_cast<std::uint64_t>(problem.horizon() + 1),
             algorithm == TdAlgorithm::true_online_sarsa),
      memory_(store_.coder()),
      sp_(store_.coder().tilings()),
      sp_prev_(store_.coder().tilings()),
      f_(store_.coder().tilings()),
      f_next_(store_.coder().tilings()),
      qv_(store_.stride(), 0.0),
      features_(std::move(features), FeatureScope::of(problem)),
      xa_(features_.empty() ? 0 : store_.coder().inputs(), 0.0) {
  if (store_.coder().actions() != problem.actions().size())
    throw Error("tile coder and problem disagree on the action count");
  if (feature_names(features_.specs()) != store_.coder().feature_names())
    throw Error("tile coder and learner disagree on the derived features");
}

void TdLearner::set_alpha(double alpha) {
  if (!(alpha > 0) || !std::isfinite(alpha))
    throw Error(fmt::format("{}: alpha must be positive (got {})", algorithm_name(algo_), alpha));
  s_.alpha = alpha;
}

void TdLearner::encode_features(Episode& ep) {
  if (features_.needs_sensors()) p_->observe(ep);
  features_.compute(ep.x, ep.sensors, ep.action, xa_);
  coder().state_part(xa_, sp_.data());
}

void TdLearner::set_memory(TileMemory m) {
  if (!m.fits(coder())) throw Error("tile-coded learner: the tile memory does not fit the tile coder");
  memory_ = std::move(m);
}

void TdLearner::values(std::span<const double> x, std::span<double> q) const {
  std::vector<std::uint64_t> sp(coder().tilings());
  coder().state_part(x, sp.data());
  memory_.find(sp.data());
  action_values(coder(), sp.data(), weights().data(), q.data());
}

void TdLearner::diverged(const char* what, double v) const {
  throw NumericError(fmt::format(
      "{} diverged: {} reached {} after {} steps (bound {:g}); lower alpha (now {:g} per weight) or lambda. "
      "No weights were written from this run after its last checkpoint.",
      algorithm_name(algo_), what, v, stats_.steps, s_.max_abs, s_.alpha));
}

void TdLearner::check_delta(double delta) const {
  if (!(std::fabs(delta) <= s_.max_abs)) diverged("the TD error", delta);
}

void TdLearner::fold() {
  double bad = 0.0;
  if (!store_.fold(s_.max_abs, bad)) diverged("a weight", bad);
}

void TdLearner::cut() {
  double bad = 0.0;
  if (!store_.cut(s_.max_abs, bad)) diverged("a weight", bad);
}

double TdLearner::absorbing_tail(const Episode& ep, double& ret) const {
  // Every remaining step of the horizon pays the penalty: learned as the final reward.
  const int m = p_->horizon() - ep.t;
  const double pen = p_->out_of_bounds_penalty(), gamma = s_.gamma;
  double tail = 0.0, g = 1.0;
  for (int k = 0; k < m; ++k) {
    g *= gamma;
    tail += g * pen;
  }
  ret += m * pen;
  return tail;
}

// --- selection ----------------------------------------------------------------------------------

void TdLearner::greedy_values(bool with_sum, Choice& c, double& floor) noexcept {
  ++stats_.greedy;
  const std::size_t A = coder().actions();
  double* const qv = qv_.data();
  c.best = store_.values(qv);
  if (with_sum) {
    // Expected Sarsa's sum over all actions in four chains (a 60-add chain would cost more than
    // the rest of the target).
    double s4[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t a = 0;
    for (; a + 4 <= A; a += 4)
      for (std::size_t k = 0; k < 4; ++k) s4[k] += qv[a + k];
    for (; a < A; ++a) s4[0] += qv[a];
    c.mean_all = ((s4[0] + s4[1]) + (s4[2] + s4[3])) / static_cast<double>(A);
  }
  floor = c.best - tie_tolerance * (1.0 + std::fabs(c.best));
}

std::size_t TdLearner::pick_tied(double floor, std::size_t ties, std::size_t last, Rng& rng) const noexcept {
  // Uniformly random among the actions within rounding noise of the best (ties are common while
  // weights are still 0; the lazy representation's rounding must not decide).
  if (ties <= 1) return last;
  auto k = rng.below(ties);
  for (std::size_t a = 0; a < coder().actions(); ++a)
    if (qv_[a] >= floor && k-- == 0) return a;
  return last;
}

template <class Rule>
TdLearner::Choice TdLearner::select(double epsilon, Rng& rng) noexcept {
  const std::size_t A = coder().actions();
  stats_.regathers += store_.refresh(sp_.data());
  Choice c;
  double floor = 0.0;
  std::size_t ties = 0;
  std::size_t last = 0;  // the last member of the greedy set: the argmax when ties == 1
  if constexpr (Rule::all_values) greedy_values(Rule::greedy_mean, c, floor);
  if constexpr (Rule::greedy_mean) last = detail::count_at_least(qv_.data(), A, floor, ties);
  if (epsilon > 0.0 && rng.uniform() < epsilon) {
    c.action = static_cast<std::size_t>(rng.below(A));
    c.q = store_.value(c.action);  // the same bits as qv_[c.action]
    c.greedy = Rule::all_values && c.q >= floor;
  } else {
    if constexpr (!Rule::all_values) greedy_values(false, c, floor);
    if constexpr (!Rule::greedy_mean) last = detail::count_at_least(qv_.data(), A, floor, ties);
    c.action = pick_tied(floor, ties, last, rng);
    c.q = qv_[c.action];
    c.greedy = true;
  }
  if constexpr (Rule::greedy_mean) {
    // Almost always one greedy action (then its value is the maximum), else summed in index order.
    c.mean_greedy = c.best;
    if (ties > 1) {
      double sum = 0.0;
      for (std::size_t a = 0; a < A; ++a)
        if (qv_[a] >= floor) sum += qv_[a];
      c.mean_greedy = sum / static_cast<double>(ties);
    }
  }
  coder().features(sp_.data(), c.action, f_next_.data());
  return c;
}

// --- the episode --------------------------------------------------------------------------------

double TdLearner::run_episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore) {
  switch (algo_) {
    case TdAlgorithm::sarsa:
      return episode<rules::Sarsa>(ep, x0, epsilon, explore);
    case TdAlgorithm::q_lambda:
      return episode<rules::QLambda>(ep, x0, epsilon, explore);
    case TdAlgorithm::expected_sarsa:
      return episode<rules::ExpectedSarsa>(ep, x0, epsilon, explore);
    case TdAlgorithm::true_online_sarsa:
      return episode<rules::TrueOnline>(ep, x0, epsilon, explore);
  }
  return 0.0;
}

template <class Rule>
double TdLearner::visit(std::size_t a, Deferred& deferred) noexcept {
  // Q(S, A) and its new trace; the rows are S's (refreshed when A was selected), and a visit leaves
  // w unchanged. Dutch: z += (1 - alpha beta z_old.x) x, where p already holds this step's decay, so
  // alpha beta z_old.x = p * (the b sum of x).
  const double p = store_.p(), alpha = s_.alpha;
  if constexpr (!Rule::dutch) {
    return store_.read_visit(f_.data(), a, alpha / p, s_.accumulating);
  } else if (!coder().hashed()) {
    const double db = alpha * (1.0 - p * store_.b_sum(a)) / p;  // z.x from the running b sum
    const bool fused = deferred.active;
    deferred.active = false;
    return fused ? store_.shift_visit(deferred.shift, f_.data(), a, db) : store_.read_visit(f_.data(), a, db, true);
  } else {
    double b_sum = 0.0;
    const double q = store_.read(f_.data(), a, b_sum);
    store_.visit(f_.data(), a, alpha * (1.0 - p * b_sum) / p, true);
    return q;
  }
}

void TdLearner::apply(Deferred& deferred) noexcept {
  if (deferred.active) store_.shift(deferred.shift);
  deferred.active = false;
}

template <class Rule>
double TdLearner::episode(Episode& ep, std::span<const double> x0, double epsilon, Rng& explore) {
  p_->reset(ep, x0);
  if (ep.terminated) return 0.0;
  const double gamma = s_.gamma;
  Deferred deferred;
  double ret = 0.0, q_old = 0.0;
  store_.begin_episode();
  encode(ep);
  Choice c = select<Rule>(epsilon, explore);
  std::swap(f_, f_next_);
  for (;;) {
    const std::size_t a = c.action;
    const double q = visit<Rule>(a, deferred);
    const StepOutcome out = p_->step(ep, a);
    ++stats_.steps;
    ret += out.reward;
    double delta = out.reward - q;
    bool end = true;
    c = Choice{};
    if (out.absorbed && !out.terminated) {
      delta += absorbing_tail(ep, ret);
    } else if (!out.terminated) {
      std::swap(sp_, sp_prev_);  // sp_prev_: S (for the dutch correction), sp_: S'
      encode(ep);
      c = select<Rule>(epsilon, explore);
      delta += gamma * Rule::target(c, epsilon);  // also at the horizon
      end = out.truncated;
    }
    check_delta(delta);
    if constexpr (Rule::dutch) {
      // w += alpha (delta + Q - Q_old) z - alpha (Q - Q_old) x, after Q(S', A') was read with the old
      // w. On a dense coder the second part waits for the next visit (nothing reads w in between but
      // a rebase, which applies it first); f_ and sp_prev_ stay untouched until then.
      const bool moved = !out.terminated && !out.absorbed;
      deferred.shift = {f_.data(), moved ? sp_prev_.data() : sp_.data(), a, s_.alpha * (q - q_old)};
      deferred.active = true;
      if (end || coder().hashed()) apply(deferred);
      store_.add_error(delta + q - q_old);
      q_old = c.q;
    } else {
      store_.add_error(delta);
    }
    if (end) break;
    if (Rule::trace_discount(c) == 0.0) {
      cut();
    } else if (store_.decay(beta_)) {
      apply(deferred);
      ++stats_.rebases;
      store_.rebase();
    }
    std::swap(f_, f_next_);
  }
  fold();
  return ret;
}

}  // namespace mdp::rl
