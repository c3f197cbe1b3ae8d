#pragma once
// A conductance declared as an expression of the problem's signals (issue 26): muparser text
// compiled once at build, evaluated per step without allocating, checked against its declared max.
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"

namespace mdp::cabin {

class SignalExpression {
 public:
  /// Reads {expr: "...", max: W/K} from `node` over the signals named in `signals`; a syntax error
  /// or unknown name fails at FILE:LINE:COL of `expr`.
  SignalExpression(const ConfigNode& node, const std::vector<std::string>& signals);
  SignalExpression(const SignalExpression&) = delete;
  SignalExpression& operator=(const SignalExpression&) = delete;
  ~SignalExpression();

  /// The value at the signals held over a step; throws Error when it is not finite or outside
  /// [0, max]. Thread-safe: the parser's stack and variable slots are guarded by a mutex.
  double evaluate(std::span<const double> signals) const;
  double max() const noexcept { return max_; }
  /// Whether the expression reads any signal (a constant one can also step without signals).
  bool uses_signals() const noexcept { return !used_.empty(); }
  const std::string& text() const noexcept { return text_; }

 private:
  struct Compiled;
  std::unique_ptr<Compiled> c_;
  std::vector<std::size_t> used_;  ///< signal indices the expression reads
  std::string text_, where_;
  double max_ = 0.0;
};

}  // namespace mdp::cabin
