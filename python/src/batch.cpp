#include "batch.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "mdp/error.hpp"

namespace mdp::python {

Batch::Batch(std::shared_ptr<const Problem> problem, std::size_t n, int threads, const std::string& scenario_set,
             Absorbing absorbing)
    : p_(std::move(problem)),
      n_(n),
      odim_(observation_size(*p_)),
      nterms_(p_->term_names().size()),
      nmetrics_(p_->metrics().size()),
      absorbing_(absorbing),
      pool_(threads) {
  if (n == 0) throw Error("num_envs must be at least 1");
  if (scenario_set == "test")
    scen_ = &p_->test_scenarios();
  else if (scenario_set == "train")
    scen_ = &p_->train_scenarios();
  else
    throw std::invalid_argument(fmt::format("scenarios '{}': expected 'train' or 'test'", scenario_set));
  if (scen_->empty()) throw Error(fmt::format("the {} scenario set of {} is empty", scenario_set, p_->name()));
  obs.assign(n * odim_, 0.0);
  reward.assign(n, 0.0);
  terms.assign(n * nterms_, 0.0);
  signals.assign(n * nmetrics_, 0.0);
  terminated.assign(n, 0);
  truncated.assign(n, 0);
  absorbed.assign(n, 0);
  pending_reset.assign(n, 1);  // stepping before reset() resets
  actions.assign(n, 0);
  scenario.assign(n, -1);
  next_scenario.assign(n, 0);
  steps.assign(n, 0);
  for (const auto& m : p_->metrics())
    signal_scale_.push_back(m.scale * (m.kind == MetricSpec::Kind::integral ? p_->dt() : 1.0));
  eps_.reserve(n);
  writers_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    eps_.push_back(p_->make_episode());
    writers_.emplace_back(*p_);
  }
}

void Batch::write_obs(std::size_t i) { writers_[i].write(eps_[i], std::span<double>(obs.data() + i * odim_, odim_)); }

void Batch::reset_env(std::size_t i, std::int64_t k) {
  if (k < 0 || static_cast<std::size_t>(k) >= scen_->size())
    throw std::invalid_argument(fmt::format("scenario {} is outside the scenario set (size {})", k, scen_->size()));
  auto& ep = eps_[i];
  // The evaluator's per-scenario stream: scenario k runs exactly as `mdp evaluate` runs it.
  ep.rng.reseed(derive_seed(p_->solver_seed(), 1'000'000 + static_cast<std::uint64_t>(k)));
  p_->reset(ep, (*scen_)[static_cast<std::size_t>(k)]);
  scenario[i] = k;
  refresh(i);
  reward[i] = 0.0;
  for (std::size_t j = 0; j < nterms_; ++j) terms[j * n_ + i] = 0.0;
  for (std::size_t m = 0; m < nmetrics_; ++m) signals[m * n_ + i] = 0.0;
}

void Batch::refresh(std::size_t i) {
  const auto& ep = eps_[i];
  write_obs(i);
  terminated[i] = ep.terminated ? 1 : 0;
  truncated[i] = 0;
  absorbed[i] = ep.absorbed ? 1 : 0;
  pending_reset[i] = ep.terminated ? 1 : 0;
  steps[i] = ep.t;
}

void Batch::step_env(std::size_t i) {
  auto& ep = eps_[i];
  const auto out = p_->step(ep, static_cast<std::size_t>(actions[i]));
  double r = out.reward;
  bool term = out.terminated, trunc = out.truncated;
  if (out.absorbed && absorbing_ == Absorbing::terminate) {
    // This step and the horizon - t steps the evaluator would run after it, each paying the penalty.
    r = p_->out_of_bounds_penalty() * static_cast<double>(p_->horizon() - ep.t + 1);
    ep.terms.back() = r;
    term = true;
    trunc = false;
  }
  reward[i] = r;
  terminated[i] = term ? 1 : 0;
  truncated[i] = trunc ? 1 : 0;
  absorbed[i] = out.absorbed ? 1 : 0;
  pending_reset[i] = (term || trunc) ? 1 : 0;
  steps[i] = ep.t;
  write_obs(i);
  if (!infos_) return;
  for (std::size_t j = 0; j < nterms_; ++j) terms[j * n_ + i] = ep.terms[j];
  const auto& ms = p_->metrics();
  for (std::size_t m = 0; m < nmetrics_; ++m) signals[m * n_ + i] = p_->signal(ep, ms[m]) * signal_scale_[m];
}

void Batch::reset(std::span<const std::uint8_t> mask) {
  for (std::size_t i = 0; i < n_; ++i)
    if (mask[i]) reset_env(i, next_scenario[i]);
}

void Batch::copy_out(const Out& out, std::size_t begin, std::size_t end) const {
  const std::size_t m = end - begin;
  std::copy_n(obs.data() + begin * odim_, m * odim_, out.f + begin * odim_);
  double* f = out.f + n_ * odim_;
  std::copy_n(reward.data() + begin, m, f + begin);
  std::copy_n(terminated.data() + begin, m, out.u + begin);
  std::copy_n(truncated.data() + begin, m, out.u + n_ + begin);
  std::copy_n(absorbed.data() + begin, m, out.u + 2 * n_ + begin);
  if (!infos_) return;
  f += n_;
  for (std::size_t j = 0; j < nterms_; ++j) std::copy_n(terms.data() + j * n_ + begin, m, f + j * n_ + begin);
  f += nterms_ * n_;
  for (std::size_t k = 0; k < nmetrics_; ++k) std::copy_n(signals.data() + k * n_ + begin, m, f + k * n_ + begin);
}

void Batch::step(Out out) {
  const auto na = static_cast<std::int64_t>(p_->actions().size());
  for (std::size_t i = 0; i < n_; ++i)
    if (!pending_reset[i] && (actions[i] < 0 || actions[i] >= na))
      throw std::invalid_argument(
          fmt::format("actions[{}] = {} is outside the action space Discrete({})", i, actions[i], na));
  pool_.run(n_, [this, out](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (pending_reset[i]) {
        reset_env(i, next_scenario[i]);
        terminated[i] = 0;  // Gymnasium: the reset step itself never ends
        pending_reset[i] = 0;
      } else {
        step_env(i);
      }
    }
    if (out.f) copy_out(out, begin, end);  // while the chunk is in cache, on its own thread
  });
}

void Batch::step_one(std::int64_t action) {
  const auto na = static_cast<std::int64_t>(p_->actions().size());
  if (action < 0 || action >= na)
    throw std::invalid_argument(fmt::format("action {} is outside the action space Discrete({})", action, na));
  if (pending_reset[0]) throw Error("the episode has ended (or was never started): call reset() first");
  actions[0] = action;
  step_env(0);
}

}  // namespace mdp::python
