#include "mdp/stats.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/rng.hpp"

namespace mdp::stats {
namespace {

[[noreturn]] void fail(std::string_view who, std::string_view what) {
  throw Error(fmt::format("stats::{}: {}", who, what));
}

void check_values(std::span<const double> x, std::string_view who, std::string_view name) {
  if (x.empty()) fail(who, fmt::format("{} is empty", name));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isnan(x[i])) fail(who, fmt::format("{}[{}] is NaN", name, i));
}

void check_runs(const Runs& runs, std::string_view who, std::string_view name) {
  if (runs.empty()) fail(who, fmt::format("{} has no seeds (empty runs)", name));
  for (std::size_t s = 0; s < runs.size(); ++s) {
    if (runs[s].empty()) fail(who, fmt::format("{} seed {} has no scenarios (empty runs)", name, s));
    for (std::size_t i = 0; i < runs[s].size(); ++i)
      if (std::isnan(runs[s][i])) fail(who, fmt::format("{}[{}][{}] is NaN", name, s, i));
  }
}

void check_options(const BootstrapOptions& o, std::string_view who) {
  if (o.resamples < 1) fail(who, fmt::format("resamples must be >= 1, got {}", o.resamples));
  // Written so that NaN fails too.
  if (!(o.confidence > 0 && o.confidence < 1))
    fail(who, fmt::format("confidence must lie in (0, 1), got {}", o.confidence));
}

std::vector<double> pooled(const Runs& runs) {
  std::vector<double> all;
  for (const auto& seed : runs) all.insert(all.end(), seed.begin(), seed.end());
  return all;
}

std::size_t max_pooled_size(const Runs& runs) {
  std::size_t longest = 0;
  for (const auto& seed : runs) longest = std::max(longest, seed.size());
  return runs.size() * longest;
}

// ---- statistics on non-empty, NaN-free data; `scratch` is reused for selections ----

double mean_of(std::span<const double> x) {
  double sum = 0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double gap_of(std::span<const double> x, double threshold) {
  double sum = 0;
  for (double v : x) sum += std::max(0.0, threshold - v);
  return sum / static_cast<double>(x.size());
}

double median_of(std::span<const double> x, std::vector<double>& scratch) {
  scratch.assign(x.begin(), x.end());
  const std::size_t n = scratch.size(), mid = n / 2;
  std::nth_element(scratch.begin(), scratch.begin() + mid, scratch.end());
  const double upper = scratch[mid];
  if (n % 2 == 1) return upper;
  // The lower middle value is the largest of those left of mid.
  const double lower = *std::max_element(scratch.begin(), scratch.begin() + mid);
  return 0.5 * (lower + upper);
}

std::size_t overlap(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) {
  const std::size_t lo = std::max(a0, b0), hi = std::min(a1, b1);
  return hi > lo ? hi - lo : 0;
}

// Selection finds the kept range's bounds L and H; the sum then runs over x in its own order (values
// strictly inside, plus the kept copies of L and H), not over nth_element's implementation-defined
// arrangement, so the result does not depend on the standard library.
double iqm_of(std::span<const double> x, std::vector<double>& scratch) {
  const std::size_t n = x.size(), k = n / 4, kept = n - 2 * k;
  if (k == 0) return mean_of(x);
  scratch.assign(x.begin(), x.end());
  std::nth_element(scratch.begin(), scratch.begin() + k, scratch.end());
  const double low = scratch[k];
  std::nth_element(scratch.begin() + k + 1, scratch.begin() + (n - k - 1), scratch.end());
  const double high = scratch[n - k - 1];
  if (low == high) return low;
  double inside = 0;
  std::size_t below_low = 0, at_low = 0, below_high = 0, at_high = 0;
  for (double v : x) {
    if (v > low && v < high) inside += v;
    below_low += v < low;
    at_low += v == low;
    below_high += v < high;
    at_high += v == high;
  }
  // Sorted positions [k, n - k) are kept; the copies of L (H) occupy [below, below + at).
  const auto n_low = overlap(below_low, below_low + at_low, k, n - k);
  const auto n_high = overlap(below_high, below_high + at_high, k, n - k);
  return (inside + low * static_cast<double>(n_low) + high * static_cast<double>(n_high)) / static_cast<double>(kept);
}

double compute(Statistic s, std::span<const double> x, std::vector<double>& scratch) {
  switch (s) {
    case Statistic::mean:
      return mean_of(x);
    case Statistic::median:
      return median_of(x, scratch);
    case Statistic::iqm:
      return iqm_of(x, scratch);
    case Statistic::optimality_gap:
      return gap_of(x, 1.0);
  }
  throw Error("stats: unknown Statistic");
}

// ---- resampling ----

/// Resample r's generator: its own sub-stream, so a resample does not depend on the ones before it.
Rng resample_rng(std::uint64_t seed, int r) { return Rng(derive_seed(seed, static_cast<std::uint64_t>(r))); }

/// Appends one stratified resample of `runs` to `out`: seeds with replacement, then each drawn
/// seed's scenarios with replacement.
void resample_row(const Runs& runs, Rng& rng, std::vector<double>& out) {
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& seed = runs[rng.below(runs.size())];
    for (std::size_t j = 0; j < seed.size(); ++j) out.push_back(seed[rng.below(seed.size())]);
  }
}

/// numpy's "linear" quantile of `v` (reorders v).
double quantile(std::vector<double>& v, double p) {
  const double h = static_cast<double>(v.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  const double a = v[lo], frac = h - static_cast<double>(lo);
  if (frac == 0 || lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + lo + 1, v.end());
  return a + frac * (b - a);
}

Interval percentile_interval(double estimate, std::vector<double>& resampled, double confidence, std::string_view who) {
  // Infinite inputs of both signs can make a resampled statistic NaN, which has no order.
  for (double v : resampled)
    if (std::isnan(v)) fail(who, "a resampled statistic is NaN (infinite inputs of both signs?)");
  const double lo = quantile(resampled, (1 - confidence) / 2);
  const double hi = quantile(resampled, (1 + confidence) / 2);
  return {estimate, lo, hi};
}

// ---- probability of improvement ----

/// Mann-Whitney P(A > B) + P(A = B)/2 over all pairs; sorts a and b. Counts are integers (twice the
/// wins plus the ties), so the result is exact up to the one division.
double mann_whitney(std::vector<double>& a, std::vector<double>& b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::uint64_t twice = 0;
  std::size_t below = 0, not_above = 0;
  for (double v : a) {
    while (below < b.size() && b[below] < v) ++below;
    while (not_above < b.size() && b[not_above] <= v) ++not_above;
    twice += 2 * below + (not_above - below);
  }
  return static_cast<double>(twice) / (2.0 * static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

/// Paired P(X > Y) over the scenarios `scen` and the seeds `xs` of x and `ys` of y (indices).
double paired_poi(const Runs& x, const Runs& y, std::span<const std::size_t> scen, std::span<const std::size_t> xs,
                  std::span<const std::size_t> ys) {
  double sum = 0;
  for (std::size_t i : scen) {
    std::uint64_t twice = 0;
    for (std::size_t s : xs)
      for (std::size_t t : ys) {
        const double a = x[s][i], b = y[t][i];
        twice += a > b ? 2 : (a == b ? 1 : 0);
      }
    sum += static_cast<double>(twice) / (2.0 * static_cast<double>(xs.size() * ys.size()));
  }
  return sum / static_cast<double>(scen.size());
}

void check_paired(const Runs& x, const Runs& y, std::string_view who) {
  const std::size_t n = x[0].size();
  for (std::size_t s = 0; s < x.size(); ++s)
    if (x[s].size() != n)
      fail(who, fmt::format("paired: x seed {} has {} scenarios, seed 0 has {} (seeds of different lengths)", s,
                            x[s].size(), n));
  for (std::size_t t = 0; t < y.size(); ++t)
    if (y[t].size() != n)
      fail(who,
           fmt::format("paired: y seed {} has {} scenarios, x has {} (seeds of different lengths)", t, y[t].size(), n));
}

std::vector<std::size_t> iota(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = i;
  return v;
}

void draw(std::vector<std::size_t>& out, std::size_t n, Rng& rng) {
  for (auto& v : out) v = rng.below(n);
}

Interval paired_interval(const Runs& x, const Runs& y, const BootstrapOptions& o, std::string_view who) {
  check_paired(x, y, who);
  const std::size_t n = x[0].size();
  const double estimate = paired_poi(x, y, iota(n), iota(x.size()), iota(y.size()));
  std::vector<std::size_t> scen(n), xs(x.size()), ys(y.size());
  std::vector<double> resampled(static_cast<std::size_t>(o.resamples));
  for (int r = 0; r < o.resamples; ++r) {
    Rng rng = resample_rng(o.seed, r);
    draw(scen, n, rng);
    draw(xs, x.size(), rng);
    draw(ys, y.size(), rng);
    resampled[static_cast<std::size_t>(r)] = paired_poi(x, y, scen, xs, ys);
  }
  return percentile_interval(estimate, resampled, o.confidence, who);
}

Interval unpaired_interval(const Runs& x, const Runs& y, const BootstrapOptions& o, std::string_view who) {
  std::vector<double> bx = pooled(x), by = pooled(y);
  const double estimate = mann_whitney(bx, by);
  bx.reserve(max_pooled_size(x));
  by.reserve(max_pooled_size(y));
  std::vector<double> resampled(static_cast<std::size_t>(o.resamples));
  for (int r = 0; r < o.resamples; ++r) {
    Rng rng = resample_rng(o.seed, r);
    bx.clear();
    by.clear();
    resample_row(x, rng, bx);
    resample_row(y, rng, by);
    resampled[static_cast<std::size_t>(r)] = mann_whitney(bx, by);
  }
  return percentile_interval(estimate, resampled, o.confidence, who);
}

/// Fraction of the sorted values above tau.
double fraction_above(std::span<const double> sorted, double tau) {
  const auto above = sorted.end() - std::upper_bound(sorted.begin(), sorted.end(), tau);
  return static_cast<double>(above) / static_cast<double>(sorted.size());
}

}  // namespace

std::string_view to_string(Statistic s) {
  switch (s) {
    case Statistic::mean:
      return "mean";
    case Statistic::median:
      return "median";
    case Statistic::iqm:
      return "iqm";
    case Statistic::optimality_gap:
      return "optimality_gap";
  }
  return "unknown";
}

double mean(std::span<const double> x) {
  check_values(x, "mean", "x");
  return mean_of(x);
}

double median(std::span<const double> x) {
  check_values(x, "median", "x");
  std::vector<double> scratch;
  return median_of(x, scratch);
}

double iqm(std::span<const double> x) {
  check_values(x, "iqm", "x");
  std::vector<double> scratch;
  return iqm_of(x, scratch);
}

double optimality_gap(std::span<const double> scores, double threshold) {
  check_values(scores, "optimality_gap", "scores");
  if (std::isnan(threshold)) fail("optimality_gap", "threshold is NaN");
  return gap_of(scores, threshold);
}

double statistic(Statistic s, std::span<const double> x) {
  check_values(x, "statistic", "x");
  std::vector<double> scratch;
  return compute(s, x, scratch);
}

double statistic(Statistic s, const Runs& runs) {
  check_runs(runs, "statistic", "runs");
  std::vector<double> scratch;
  return compute(s, pooled(runs), scratch);
}

Interval bootstrap(const Runs& runs, Statistic s, const BootstrapOptions& o) {
  check_runs(runs, "bootstrap", "runs");
  check_options(o, "bootstrap");
  std::vector<double> sample = pooled(runs), scratch;
  const double estimate = compute(s, sample, scratch);
  sample.reserve(max_pooled_size(runs));
  std::vector<double> resampled(static_cast<std::size_t>(o.resamples));
  for (int r = 0; r < o.resamples; ++r) {
    Rng rng = resample_rng(o.seed, r);
    sample.clear();
    resample_row(runs, rng, sample);
    resampled[static_cast<std::size_t>(r)] = compute(s, sample, scratch);
  }
  return percentile_interval(estimate, resampled, o.confidence, "bootstrap");
}

Interval probability_of_improvement(const Runs& x, const Runs& y, bool paired, const BootstrapOptions& o) {
  constexpr std::string_view who = "probability_of_improvement";
  check_runs(x, who, "x");
  check_runs(y, who, "y");
  check_options(o, who);
  return paired ? paired_interval(x, y, o, who) : unpaired_interval(x, y, o, who);
}

Profile performance_profile(const Runs& scores, std::span<const double> taus, const BootstrapOptions& o) {
  constexpr std::string_view who = "performance_profile";
  check_runs(scores, who, "scores");
  check_values(taus, who, "taus");
  check_options(o, who);
  const std::size_t n_tau = taus.size(), n_res = static_cast<std::size_t>(o.resamples);
  std::vector<double> sample = pooled(scores);
  std::sort(sample.begin(), sample.end());
  Profile p{std::vector<double>(taus.begin(), taus.end()), std::vector<Interval>(n_tau)};
  for (std::size_t t = 0; t < n_tau; ++t) p.fraction[t].estimate = fraction_above(sample, taus[t]);
  // by_tau[t * R + r]: resample r's fraction above tau t; one sort per resample serves every tau.
  std::vector<double> by_tau(n_tau * n_res);
  sample.reserve(max_pooled_size(scores));
  for (std::size_t r = 0; r < n_res; ++r) {
    Rng rng = resample_rng(o.seed, static_cast<int>(r));
    sample.clear();
    resample_row(scores, rng, sample);
    std::sort(sample.begin(), sample.end());
    for (std::size_t t = 0; t < n_tau; ++t) by_tau[t * n_res + r] = fraction_above(sample, taus[t]);
  }
  std::vector<double> column(n_res);
  for (std::size_t t = 0; t < n_tau; ++t) {
    std::copy_n(by_tau.begin() + static_cast<std::ptrdiff_t>(t * n_res), n_res, column.begin());
    p.fraction[t] = percentile_interval(p.fraction[t].estimate, column, o.confidence, who);
  }
  return p;
}

std::vector<double> linspace(double lo, double hi, int n) {
  if (n < 2) fail("linspace", fmt::format("needs n >= 2 points, got {}", n));
  if (!std::isfinite(lo) || !std::isfinite(hi))
    fail("linspace", fmt::format("bounds must be finite, got [{}, {}]", lo, hi));
  std::vector<double> v(static_cast<std::size_t>(n));
  const double step = (hi - lo) / (n - 1);
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo + i * step;
  v.back() = hi;  // exact end point despite rounding in the steps
  return v;
}

}  // namespace mdp::stats
