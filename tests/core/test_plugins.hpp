#pragma once
// Test-only plugins, registered by the tests that need them (never by the program):
//   test-drift       x' = x + gain * a + noise * U(-1, 1) per dimension `x`, counter `k` += 1;
//                    info "noise"; with `nan_at: K` (and `nan_what: state|info`, `nan_value`)
//                    the step that makes k == K writes a non-finite value.
//   test-reward      r = -|x'|, term "distance"; with `nan_at: K` (`nan_what: reward|term|info`)
//                    the step that makes k == K returns a non-finite value there.
//   test-sensor      reads x, or a non-finite value once k >= `nan_at`.
#include <cmath>
#include <limits>

#include "mdp/registry.hpp"

namespace mdp::test {

inline double bad_value(const std::string& v) {
  if (v == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (v == "inf") return std::numeric_limits<double>::infinity();
  return -std::numeric_limits<double>::infinity();
}

class DriftTransition final : public Transition {
 public:
  DriftTransition(const BuildContext& ctx, const ConfigNode& n)
      : x_(ctx.state.index("x")),
        k_(ctx.state.index("k")),
        a_(ctx.actions.dim_index("a")),
        gain_(n.number("gain", 1.0)),
        noise_(n.number("noise", 0.0, Range::at_least(0))),
        nan_at_(n.integer("nan_at", -1)),
        what_(n.choice("nan_what", {"state", "info"}, std::string("state"))),
        bad_(bad_value(n.choice("nan_value", {"nan", "inf", "-inf"}, std::string("nan")))) {}
  std::vector<std::string> info_names() const override { return {"noise"}; }
  void step(std::span<const double> x, std::span<const double> a, std::span<double> out, std::span<double> info,
            Rng& rng) const override {
    std::copy(x.begin(), x.end(), out.begin());
    const double e = noise_ > 0 ? noise_ * rng.uniform(-1.0, 1.0) : 0.0;
    out[x_] = x[x_] + gain_ * a[a_] + e;
    out[k_] = x[k_] + 1;
    info[0] = e;
    if (nan_at_ >= 0 && out[k_] == static_cast<double>(nan_at_)) {
      if (what_ == "state")
        out[x_] = bad_;
      else
        info[0] = bad_;
    }
  }

 private:
  std::size_t x_, k_, a_;
  double gain_, noise_;
  std::int64_t nan_at_;
  std::string what_;
  double bad_;
};

class DistanceReward final : public Reward {
 public:
  DistanceReward(const BuildContext& ctx, const ConfigNode& n)
      : x_(ctx.state.index("x")),
        k_(ctx.state.index("k")),
        nan_at_(n.integer("nan_at", -1)),
        what_(n.choice("nan_what", {"reward", "term", "info"}, std::string("reward"))),
        bad_(bad_value(n.choice("nan_value", {"nan", "inf", "-inf"}, std::string("nan")))),
        weight_(n.number("weight", 1.0)) {}
  std::vector<std::string> term_names() const override { return {"distance"}; }
  std::vector<std::string> info_names() const override { return {"abs_x"}; }
  double evaluate(std::span<const double>, std::span<const double>, std::span<const double> xn, std::span<const double>,
                  std::span<double> terms, std::span<double> info) const override {
    double r = -weight_ * std::fabs(xn[x_]);
    terms[0] = r;
    info[0] = std::fabs(xn[x_]);
    if (nan_at_ >= 0 && xn[k_] == static_cast<double>(nan_at_)) {
      if (what_ == "reward")
        r = bad_;
      else if (what_ == "term")
        terms[0] = bad_;  // the sum stays finite: only the term is bad
      else
        info[0] = bad_;
    }
    return r;
  }
  double worst() const override { return -weight_ * 10.0; }

 private:
  std::size_t x_, k_;
  std::int64_t nan_at_;
  std::string what_;
  double bad_;
  double weight_;
};

class BadSensor final : public Sensor {
 public:
  BadSensor(const BuildContext& ctx, const ConfigNode& n)
      : x_(ctx.state.index("x")), k_(ctx.state.index("k")), nan_at_(n.integer("nan_at", 1000000)) {}
  double read(std::span<const double> x, std::span<const double>) const override {
    return x[k_] >= static_cast<double>(nan_at_) ? std::numeric_limits<double>::quiet_NaN() : x[x_];
  }

 private:
  std::size_t x_, k_;
  std::int64_t nan_at_;
};

inline void register_test_plugins(Registry& r) {
  r.add_transition("test-drift", "test only",
                   [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<DriftTransition>(c, n); });
  r.add_reward("test-reward", "test only",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<DistanceReward>(c, n); });
  r.add_sensor("test-sensor", "test only",
               [](const BuildContext& c, const ConfigNode& n) { return std::make_unique<BadSensor>(c, n); });
}

/// A small problem over the test plugins; `transition`, `reward` and `extra` are YAML inserted as is.
inline std::string drift_problem(const std::string& transition = "{type: test-drift}",
                                 const std::string& reward = "{type: test-reward}", const std::string& extra = "") {
  return "name: drift\n"
         "state:\n"
         "  - {name: x, min: -1, max: 1}\n"
         "  - {name: k, min: 0, max: 1000000}\n"
         "actions:\n"
         "  - {name: a, values: [-0.1, 0, 0.1]}\n"
         "initial_action: {a: 0}\n"
         "horizon: 50\n"
         "start: {type: uniform, ranges: {x: [-0.5, 0.5]}, fixed: {k: 0}}\n"
         "transition: " +
         transition +
         "\n"
         "reward: " +
         reward + "\n" + extra;
}

}  // namespace mdp::test
