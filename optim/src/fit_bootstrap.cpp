// Bootstrap intervals of a fit (fit.hpp, bootstrap_intervals): refits from the estimate on
// resampled data, each replicate its own seeded stream, side by side; the percentiles of the
// refits' estimates. Where the Gauss-Newton interval assumes independent residuals and a nearly
// linear model, the bootstrap assumes neither (the blocks keep the residuals' autocorrelation).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "mdp/optim/fit.hpp"
#include "mdp/parallel.hpp"
#include "mdp/rng.hpp"

namespace mdp::optim {
namespace {

constexpr std::size_t kMinLogs = 10;    ///< resample whole logs from this many on
constexpr std::size_t kMinBlocks = 20;  ///< residual blocks needed in each log and output

/// One output column of one log, ready to resample: its measured rows (but the first, which may
/// start the simulation, kept as logged), the simulation at the estimate there, the residuals.
struct Series {
  std::size_t log = 0, column = 0;
  std::vector<std::size_t> rows;
  std::vector<double> fitted, residual;
  std::size_t block = 1;
};

std::vector<Series> residual_series(const Problem& fitted, const std::vector<RunLog>& logs,
                                    const std::vector<FitParameter>& estimates) {
  const auto& outs = fitted.fit()->outputs;
  std::vector<Series> out;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const auto trace = trace_log(fitted, logs[l], estimates);
    for (std::size_t k = 0; k < outs.size(); ++k) {
      Series s;
      s.log = l;
      for (std::size_t c = 0; c < logs[l].measured.size(); ++c)
        if (logs[l].measured[c].name == outs[k].name) s.column = c;
      for (std::size_t r = 1; r < logs[l].rows(); ++r) {
        const double m = trace.measured[r * outs.size() + k];
        if (std::isnan(m)) continue;
        s.rows.push_back(r);
        s.fitted.push_back(trace.simulated[r * outs.size() + k]);
        s.residual.push_back(m - s.fitted.back());
      }
      s.block = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(std::cbrt(s.rows.size()))));
      out.push_back(std::move(s));
    }
  }
  return out;
}

/// The logs with each series' measurements replaced by the fit plus residuals in moving blocks.
std::vector<RunLog> resampled_residuals(const std::vector<RunLog>& logs, const std::vector<Series>& series, Rng& rng) {
  std::vector<RunLog> out = logs;
  for (const auto& s : series) {
    auto& values = out[s.log].measured[s.column].values;
    const std::size_t n = s.rows.size(), starts = n - s.block + 1;
    for (std::size_t i = 0; i < n;) {
      const std::size_t from =
          std::min(starts - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(starts)));
      for (std::size_t j = 0; j < s.block && i < n; ++j, ++i) values[s.rows[i]] = s.fitted[i] + s.residual[from + j];
    }
  }
  return out;
}

/// The estimate of every coordinate a fit of `logs` searches (model parameters, then each log's
/// start states), for a refit's start.
std::vector<double> start_of(const FitResult& r, const std::vector<RunLog>& logs) {
  std::vector<double> x;
  for (const auto& p : r.parameters)
    if (p.log.empty()) x.push_back(p.estimate);
  for (const auto& l : logs)
    for (const auto& p : r.parameters)
      if (p.log == l.file) x.push_back(p.estimate);
  return x;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(at);
  return i + 1 < v.size() ? v[i] + (at - static_cast<double>(i)) * (v[i + 1] - v[i]) : v.back();
}

/// What to resample, or why nothing: fills method, reason, block_length and blocks.
void choose_method(FitBootstrap& b, const std::vector<RunLog>& logs, const std::vector<Series>& series) {
  if (logs.size() >= kMinLogs) {
    b.method = "logs";
    b.blocks = static_cast<long>(logs.size());
    return;
  }
  b.blocks = -1;
  for (const auto& s : series) {
    const long blocks = static_cast<long>(s.rows.size() / s.block);
    b.blocks = b.blocks < 0 ? blocks : std::min(b.blocks, blocks);
    b.block_length = std::max(b.block_length, static_cast<long>(s.block));
  }
  if (b.blocks >= static_cast<long>(kMinBlocks)) {
    b.method = "residual blocks";
    return;
  }
  b.reason = fmt::format(
      "too little data: {} logs (whole logs are resampled from {}) and at most {} residual blocks in a log and output "
      "(from {})",
      logs.size(), kMinLogs, b.blocks, kMinBlocks);
}

}  // namespace

void bootstrap_intervals(const Problem& problem, const std::vector<RunLog>& logs, const FitOptions& options,
                         FitResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  auto& b = result.bootstrap;
  std::vector<Override> ov = options.fixed;
  for (const auto& o : result.overrides()) ov.push_back(o);
  const auto fitted = problem.with_overrides(ov);
  const auto series = residual_series(*fitted, logs, result.parameters);
  choose_method(b, logs, series);
  if (b.method.empty()) return;
  const bool by_logs = b.method == "logs";
  // Each refit: one short search from the estimate, then the local one (no global stage).
  FitOptions refit = options;
  refit.bootstrap = 0;
  refit.starts = 1;
  refit.global_share = 0;
  refit.threads = 1;
  refit.progress = nullptr;
  refit.max_evals = std::max<long>(200, options.max_evals / 4);
  const std::size_t dims =
      by_logs ? static_cast<std::size_t>(std::count_if(result.parameters.begin(), result.parameters.end(),
                                                       [](const FitParameter& p) { return p.log.empty(); }))
              : result.parameters.size();
  const auto n = static_cast<std::size_t>(options.bootstrap);
  std::vector<std::vector<double>> estimates(n);
  const int threads = options.threads <= 0 ? hardware_threads() : options.threads;
  parallel_for(n, std::min<int>(threads, static_cast<int>(n)), [&](std::size_t i, int) {
    if (options.stop()) return;
    Rng rng(derive_seed(derive_seed(options.seed, 0xb0075ULL), i));
    std::vector<RunLog> data;
    if (by_logs)
      for (std::size_t k = 0; k < logs.size(); ++k)
        data.push_back(logs[std::min(logs.size() - 1,
                                     static_cast<std::size_t>(rng.uniform() * static_cast<double>(logs.size())))]);
    else
      data = resampled_residuals(logs, series, rng);
    FitOptions o = refit;
    o.start = start_of(result, data);
    try {
      const auto r = fit_logs(problem, data, o);
      for (std::size_t j = 0; j < dims; ++j) estimates[i].push_back(r.parameters[j].estimate);
    } catch (const Error&) {
      // (a replicate whose simulation fails next to its optimum: left out, counted)
    }
  });
  std::vector<std::vector<double>> by_parameter(dims);
  for (const auto& e : estimates) {
    if (e.size() != dims) {
      ++b.failed;
      continue;
    }
    ++b.replicates;
    for (std::size_t j = 0; j < dims; ++j) by_parameter[j].push_back(e[j]);
  }
  for (std::size_t j = 0; j < dims && b.replicates >= 2; ++j) {
    auto& p = result.parameters[j];
    if (!p.determined) continue;  // (a direction the data do not fix: the refits wander, no interval)
    p.boot_lo = percentile(by_parameter[j], 0.025);
    p.boot_hi = percentile(by_parameter[j], 0.975);
  }
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace mdp::optim
