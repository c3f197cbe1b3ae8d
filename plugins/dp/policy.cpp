#include "mdp/dp/policy.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/parallel.hpp"

namespace mdp::dp {
namespace {

void check_memory(const Layout& L, std::size_t slices, int workers, double max_gib) {
  const double G = static_cast<double>(L.grid_size()), A = static_cast<double>(L.problem().actions().size());
  const double values = static_cast<double>(slices) * L.stages() * G * 8.0;
  const double tables = workers * 2.0 * G * A * (4.0 + 8.0 + 4.0 * static_cast<double>(L.axes()));
  if (values + tables > max_gib * (1ull << 30))
    throw Error(
        fmt::format("dynamic-programming: the value tables ({:.3g} GiB for {} slice(s) x {} stages x {} grid points) "
                    "and transition tables ({:.3g} GiB) are past max_memory_gib ({:.3g}); use a coarser grid, a "
                    "longer hold or constants: episode",
                    values / (1ull << 30), slices, L.stages(), L.grid_size(), tables / (1ull << 30), max_gib));
}

/// The slices `constants: grid` solves (one per combination of the constants' points; 1 otherwise).
std::size_t slice_count(const Layout& L, const Problem& problem, const DpOptions& options) {
  if (options.constants == DpOptions::Constants::episode) return 1;
  std::size_t count = 1;
  for (auto dim : L.constant_dims())
    for (const auto& a : options.constant_grid)
      if (a.variable == problem.state_space()[dim].name) count *= static_cast<std::size_t>(std::max(a.points, 1));
  return count;
}

}  // namespace

void check_tables_fit(const Problem& problem, const DpOptions& options, int threads) {
  const Layout L(problem, options);
  const std::size_t slices = slice_count(L, problem, options);
  const int workers = threads <= 0 ? hardware_threads() : threads;
  const bool episode = options.constants == DpOptions::Constants::episode;
  check_memory(L, slices, episode ? 1 : static_cast<int>(std::min<std::size_t>(workers, slices)),
               options.max_memory_gib);
}

std::shared_ptr<const PolicyData> build_policy_data(const Problem& problem, const DpOptions& options, int threads,
                                                    const SolveHooks* hooks) {
  auto data = std::make_shared<PolicyData>(problem, options);
  const Layout& L = data->layout;
  const int workers = threads <= 0 ? hardware_threads() : threads;
  if (options.constants == DpOptions::Constants::episode) {
    check_memory(L, 1, 1, options.max_memory_gib);
    return data;
  }
  const auto& S = problem.state_space();
  if (L.constant_dims().size() > kMaxConstants)
    throw Error(
        fmt::format("dynamic-programming: constants: grid supports at most {} non-gridded variables", kMaxConstants));
  std::size_t count = 1;
  for (auto dim : L.constant_dims()) {
    int n = 0;
    for (const auto& a : options.constant_grid)
      if (a.variable == S[dim].name) n = a.points;
    if (n < 2)
      throw Error(fmt::format("dynamic-programming: constants: grid needs at least 2 points for '{}'", S[dim].name));
    std::vector<double> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      v[static_cast<std::size_t>(i)] = i == n - 1 ? S[dim].max : S[dim].min + i * (S[dim].max - S[dim].min) / (n - 1);
    data->constant_stride.push_back(count);
    count *= static_cast<std::size_t>(n);
    data->constant_values.push_back(std::move(v));
  }
  // Parallel over slices (each solved on one thread) when there are enough of them, else within each.
  const int outer = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(workers), count));
  const int inner = std::max(1, workers / outer);
  check_memory(L, count, outer, options.max_memory_gib);
  data->slices.resize(count);
  std::vector<std::unique_ptr<SliceSolver>> solvers;
  for (int w = 0; w < outer; ++w) solvers.push_back(std::make_unique<SliceSolver>(L));
  std::atomic<long> done{0};
  std::atomic<bool> stopped{false};
  std::mutex progress_mu;
  parallel_for(count, outer, [&](std::size_t s, int w) {
    if (hooks && hooks->stop()) {
      stopped = true;
      return;
    }
    std::vector<double> c(L.constant_dims().size());
    std::size_t rest = s;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto& v = data->constant_values[i];
      c[i] = v[rest % v.size()];
      rest /= v.size();
    }
    solvers[static_cast<std::size_t>(w)]->solve(c, data->slices[s], inner);
    const long d = ++done;
    if (hooks && hooks->progress) {
      std::lock_guard lock(progress_mu);
      hooks->progress(d, static_cast<long>(count), fmt::format("slice {}/{}", d, count));
    }
  });
  if (stopped) return nullptr;
  for (const auto& s : solvers) data->model_steps += s->model_steps();
  return data;
}

void EstimateLog::record(std::span<const double> x0, double v) {
  std::lock_guard lock(mu_);
  values_[std::vector<double>(x0.begin(), x0.end())] = v;
}

std::optional<double> EstimateLog::find(std::span<const double> x0) const {
  std::lock_guard lock(mu_);
  auto it = values_.find(std::vector<double>(x0.begin(), x0.end()));
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

DpController::DpController(std::shared_ptr<const PolicyData> data, std::shared_ptr<EstimateLog> log)
    : data_(std::move(data)), log_(std::move(log)), problem_(&data_->layout.problem()) {
  scratch_ = problem_->make_episode(problem_->solver_seed());
  frac_.resize(data_->layout.axes());
  constants_.resize(data_->layout.constant_dims().size());
  if (data_->layout.options().constants == DpOptions::Constants::episode)
    solver_ = std::make_unique<SliceSolver>(data_->layout);
}

std::unique_ptr<Controller> DpController::clone() const { return std::make_unique<DpController>(data_, log_); }

void DpController::reset() {
  held_ = 0;
  held_from_ = 0;
  held_until_ = -1;
}

void DpController::ensure_slice(std::span<const double> x) {
  if (!solver_) return;
  const auto& cd = data_->layout.constant_dims();
  bool same = have_slice_;
  for (std::size_t c = 0; c < cd.size(); ++c) {
    constants_[c] = x[cd[c]];
    same = same && constants_[c] == slice_.constants[c];
  }
  if (same) return;
  solver_->solve(constants_, slice_, 1);  // one thread: the evaluator runs episodes in parallel
  have_slice_ = true;
}

double DpController::slice_value(const SliceValues& s, int k, std::span<const double> x) {
  const Layout& L = data_->layout;
  const auto base = L.locate(x, frac_.data());
  return L.interpolate(s.V.data() + static_cast<std::size_t>(k) * L.grid_size(), base, frac_.data());
}

double DpController::value(int k, std::span<const double> x) {
  const Layout& L = data_->layout;
  if (k >= L.stages()) return 0.0;
  ensure_slice(x);
  if (solver_) return slice_value(slice_, k, x);
  // constants: grid -- multilinear between the neighbouring slices (clamped to the constant grid).
  const auto& cd = L.constant_dims();
  std::size_t base = 0;
  double f[kMaxConstants];
  for (std::size_t i = 0; i < cd.size(); ++i) {
    const auto& v = data_->constant_values[i];
    const double step = v[1] - v[0], top = static_cast<double>(v.size() - 1);
    const double u = std::clamp((x[cd[i]] - v[0]) / step, 0.0, top);
    const double j = std::min(std::floor(u), top - 1);
    f[i] = u - j;
    base += static_cast<std::size_t>(j) * data_->constant_stride[i];
  }
  double sum = 0.0;
  for (std::size_t c = 0; c < (std::size_t{1} << cd.size()); ++c) {
    double w = 1.0;
    std::size_t idx = base;
    for (std::size_t i = 0; i < cd.size(); ++i) {
      const bool up = c >> i & 1u;
      w *= up ? f[i] : 1.0 - f[i];
      if (up) idx += data_->constant_stride[i];
    }
    if (w != 0.0) sum += w * slice_value(data_->slices[idx], k, x);
  }
  return sum;
}

std::size_t DpController::act(const Observation& obs) {
  const Layout& L = data_->layout;
  const Problem& p = *problem_;
  const int t = obs.step;
  // Past the horizon, or in an absorbed (illegal) state, every action is worth the same.
  if (t < 0 || t >= L.horizon() || !p.state_space().contains(obs.state)) return held_;
  if (!L.options().replan && t >= held_from_ && t < held_until_) return held_;
  ensure_slice(obs.state);
  const int k = L.stage_of(t), next = L.stage_start(k + 1), len = next - t;
  const double gl = L.gamma_pow(len), absorbed = L.absorbed_value(k + 1);
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_a = 0;
  for (std::size_t a = 0; a < p.actions().size(); ++a) {
    p.reset(scratch_, obs.state);
    double q = 0.0;
    for (int j = 0; j < len && !scratch_.terminated; ++j) q += L.gamma_pow(j) * p.step(scratch_, a).reward;
    if (!scratch_.terminated) q += gl * (scratch_.absorbed ? absorbed : value(k + 1, scratch_.x));
    if (q > best) {  // ties: the lowest action index
      best = q;
      best_a = a;
    }
  }
  held_ = best_a;
  held_from_ = t;
  held_until_ = next;
  if (t == 0 && log_) log_->record(obs.state, value(0, obs.state));
  return held_;
}

}  // namespace mdp::dp
