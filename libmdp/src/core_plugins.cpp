// The core's own plugins: the generic pieces any problem may use.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mdp/controller_spec.hpp"
#include "mdp/problem.hpp"
#include "mdp/registry.hpp"

namespace mdp {
namespace {

/// Uniform over per-variable ranges, with optional rejection of pairs that differ too much
/// (the cabin rejects |T_m - T_c| > 30) and fixed values for the rest.
class UniformStart final : public StartDistribution {
 public:
  UniformStart(const BuildContext& ctx, const ConfigNode& node) {
    lo_.assign(ctx.state.size(), 0.0);
    hi_.assign(ctx.state.size(), 0.0);
    std::vector<bool> set(ctx.state.size(), false);
    auto ranges = node.child("ranges");
    for (const auto& k : ranges.keys()) {
      auto i = ctx.state.find(k);
      if (!i) ranges.fail(k, fmt::format("'{}' is not a state variable{}", k, did_you_mean(k, ctx.state.names())));
      auto r = ranges.numbers(k);
      if (r.size() != 2 || !(r[0] <= r[1])) ranges.fail(k, "expected [min, max] with min <= max");
      const auto& d = ctx.state[*i];
      if (r[0] < d.min || r[1] > d.max)
        ranges.fail(k, fmt::format("range [{}, {}] leaves the state space [{}, {}]", r[0], r[1], d.min, d.max));
      lo_[*i] = r[0];
      hi_[*i] = r[1];
      set[*i] = true;
    }
    ranges.finish();
    auto fixed = node.optional_child("fixed");
    for (const auto& k : fixed.keys()) {
      auto i = ctx.state.find(k);
      if (!i) fixed.fail(k, fmt::format("'{}' is not a state variable{}", k, did_you_mean(k, ctx.state.names())));
      if (set[*i]) fixed.fail(k, "is both ranged and fixed");
      const auto& d = ctx.state[*i];
      lo_[*i] = hi_[*i] = fixed.number(k, Range{d.min, d.max});
      set[*i] = true;
    }
    fixed.finish();
    if (node.has("reject")) {
      for (auto& r : node.list("reject")) {
        auto vars = r.strings("abs_difference");
        if (vars.size() != 2) r.fail("abs_difference", "expected two state variables");
        Rule rule;
        for (int j = 0; j < 2; ++j) {
          auto i = ctx.state.find(vars[static_cast<std::size_t>(j)]);
          if (!i)
            r.fail("abs_difference", fmt::format("'{}' is not a state variable", vars[static_cast<std::size_t>(j)]));
          rule.idx[j] = *i;
        }
        rule.limit = r.number("greater_than", Range::at_least(0));
        r.finish();
        rules_.push_back(rule);
      }
    }
    // Bounded so that rules that reject (almost) everything fail in about a second, not hang.
    max_tries_ = node.integer("max_tries", 100000, Range{1, 1e7});
    // Unknown keys first: a misspelt 'fixed' would otherwise surface as a missing range.
    node.finish();
    for (std::size_t i = 0; i < set.size(); ++i)
      if (!set[i])
        node.fail("ranges", fmt::format("no range or fixed value for state variable '{}'", ctx.state[i].name));
  }
  void sample(Rng& rng, std::span<double> x) const override {
    for (std::int64_t tries = 0; tries < max_tries_; ++tries) {
      for (std::size_t i = 0; i < lo_.size(); ++i) x[i] = lo_[i] == hi_[i] ? lo_[i] : rng.uniform(lo_[i], hi_[i]);
      bool ok = true;
      for (const auto& r : rules_)
        if (std::fabs(x[r.idx[0]] - x[r.idx[1]]) > r.limit) ok = false;
      if (ok) return;
    }
    throw Error("start distribution: the rejection rules reject every sample");
  }

 private:
  struct Rule {
    std::size_t idx[2]{};
    double limit = 0;
  };
  std::vector<double> lo_, hi_;
  std::vector<Rule> rules_;
  std::int64_t max_tries_ = 100000;
};

/// Reads one state variable.
class StateSensor final : public Sensor {
 public:
  StateSensor(const BuildContext& ctx, const ConfigNode& node) {
    const auto v = node.string("variable");
    auto i = ctx.state.find(v);
    if (!i) node.fail("variable", fmt::format("'{}' is not a state variable{}", v, did_you_mean(v, ctx.state.names())));
    idx_ = *i;
  }
  double read(std::span<const double> x, std::span<const double>) const override { return x[idx_]; }

 private:
  std::size_t idx_ = 0;
};

/// Weighted mean of state variables (equal weights by default).
class MeanSensor final : public Sensor {
 public:
  MeanSensor(const BuildContext& ctx, const ConfigNode& node) {
    for (const auto& v : node.strings("variables")) {
      auto i = ctx.state.find(v);
      if (!i) node.fail("variables", fmt::format("'{}' is not a state variable", v));
      idx_.push_back(*i);
    }
    if (idx_.empty()) node.fail("variables", "needs at least one variable");
    if (node.has("weights")) {
      w_ = node.numbers("weights");
      if (w_.size() != idx_.size()) node.fail("weights", "needs one weight per variable");
    } else {
      w_.assign(idx_.size(), 1.0 / static_cast<double>(idx_.size()));
    }
  }
  double read(std::span<const double> x, std::span<const double>) const override {
    double s = 0;
    for (std::size_t k = 0; k < idx_.size(); ++k) s += w_[k] * x[idx_[k]];
    return s;
  }

 private:
  std::vector<std::size_t> idx_;
  std::vector<double> w_;
};

/// Reads one exogenous signal (its value now, which the next step holds): how controllers and the
/// learners' tilings see a drive cycle's speed.
class SignalSensor final : public Sensor {
 public:
  SignalSensor(const BuildContext& ctx, const ConfigNode& node) {
    const auto v = node.string("signal");
    const auto it = std::find(ctx.signals.begin(), ctx.signals.end(), v);
    if (it == ctx.signals.end())
      node.fail("signal", fmt::format("'{}' is not a signal of the problem's 'signals' section{}", v,
                                      did_you_mean(v, ctx.signals)));
    idx_ = static_cast<std::size_t>(it - ctx.signals.begin());
  }
  double read(std::span<const double>, std::span<const double>) const override {
    throw Error("the signal sensor reads an exogenous signal: read it through Problem::observe");
  }
  double read_with_signals(std::span<const double>, std::span<const double>,
                           std::span<const double> signals) const override {
    return signals[idx_];
  }

 private:
  std::size_t idx_ = 0;
};

}  // namespace

void register_core_plugins(Registry& r) {
  r.add_start("uniform", "uniform over per-variable ranges, with rejection rules",
              [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<UniformStart>(c, n); });
  r.add_sensor("state", "one state variable",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<StateSensor>(c, n); });
  r.add_sensor("mean", "weighted mean of state variables",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<MeanSensor>(c, n); });
  r.add_sensor("signal", "one exogenous signal (signals: section)",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<SignalSensor>(c, n); });
  r.add_controller("constant", "one fixed action: action: {dim: value, ...}",
                   [](const Problem& p, const ConfigNode& n) {
                     auto a = n.child("action");
                     std::vector<double> v(p.actions().dim_count());
                     for (std::size_t d = 0; d < v.size(); ++d) v[d] = a.number(p.actions().dim(d).name);
                     a.finish();
                     auto idx = p.actions().find(v);
                     if (!idx) n.fail("action", "is not in the action set");
                     return std::make_unique<ConstantController>(*idx);
                   });
}

}  // namespace mdp
