#pragma once
// Aggregate statistics and bootstrap intervals for benchmark results, after rliable (Agarwal et al.,
// "Deep RL at the Edge of the Statistical Precipice", NeurIPS 2021). All resampling uses mdp::Rng with
// one derive_seed sub-stream per resample, and every sum runs in a fixed order, so an interval is
// byte-identical across platforms for the same inputs and seed. See docs/statistics.md.
//
// Inputs: every function throws mdp::Error on empty input, on NaN anywhere, on resamples < 1 and on
// a confidence outside (0, 1). Seeds of one row may have different lengths except where pairing
// needs the same scenarios (probability_of_improvement with paired = true).
//
// Percentile rule: an interval's bounds are the (1 - c)/2 and (1 + c)/2 quantiles of the R resampled
// statistics, each the linear interpolation between order statistics at position h = (R - 1) p
// (0-based), i.e. v[floor(h)] + (h - floor(h)) (v[floor(h) + 1] - v[floor(h)]): numpy's default.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace mdp::stats {

/// One row's results: runs[s][i] is seed s's figure on scenario i. A deterministic row has one seed.
using Runs = std::vector<std::vector<double>>;

enum class Statistic { mean, median, iqm, optimality_gap };
std::string_view to_string(Statistic s);  // "mean", "median", "iqm", "optimality_gap"

struct BootstrapOptions {
  int resamples = 2000;
  std::uint64_t seed = 0;
  double confidence = 0.95;
};
struct Interval {
  double estimate = 0, lo = 0, hi = 0;  // point estimate on the data, percentile bounds
};

double mean(std::span<const double> x);
double median(std::span<const double> x);  // average of the two middle values for even n
/// Interquartile mean = scipy.stats.trim_mean(x, 0.25): drop floor(0.25 n) lowest and highest, mean
/// of the rest (what rliable uses). n < 4 drops nothing.
double iqm(std::span<const double> x);
double optimality_gap(std::span<const double> scores, double threshold = 1.0);  // mean of max(0, threshold - x)
/// optimality_gap uses threshold 1 (normalised scores).
double statistic(Statistic s, std::span<const double> x);
double statistic(Statistic s, const Runs& runs);  // over all values of all seeds pooled

/// Stratified bootstrap percentile interval: each resample draws seeds with replacement and, within
/// each drawn seed, its scenarios with replacement (scenarios are the strata's members), then
/// computes the statistic over the pooled resample. One seed: scenarios only.
Interval bootstrap(const Runs& runs, Statistic s, const BootstrapOptions& o);

/// P(X > Y) (ties count 1/2). paired=true (X and Y have the same scenarios, all seeds equal length):
/// mean over scenarios i of the fraction of seed pairs (s, t) with x[s][i] > y[t][i]; the bootstrap
/// resamples the scenario indices jointly for X and Y and the seeds of each independently.
/// paired=false: the Mann-Whitney probability over all pooled values; the bootstrap resamples each
/// row as bootstrap() does.
Interval probability_of_improvement(const Runs& x, const Runs& y, bool paired, const BootstrapOptions& o);

/// Performance profile: for each tau, the fraction of all runs (seed, scenario) whose score > tau,
/// with stratified-bootstrap percentile bands. tau keeps the order given.
struct Profile {
  std::vector<double> tau;
  std::vector<Interval> fraction;
};
Profile performance_profile(const Runs& scores, std::span<const double> taus, const BootstrapOptions& o);
std::vector<double> linspace(double lo, double hi, int n);  // n >= 2 points, inclusive (last is hi exactly)

}  // namespace mdp::stats
