// A conductance as a muparser expression of the signals (see signal_expression.hpp).
#include "mdp/cabin/signal_expression.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <fmt/format.h>
#include <muParser.h>

#include "mdp/error.hpp"

namespace mdp::cabin {

// muparser's Eval writes its value stack and reads the variables through pointers, so one
// evaluation at a time: the slots and the parser live here, behind the mutex, never shared state
// an unlocked caller can see. The lock is uncontended in a single-threaded rollout (no allocation).
struct SignalExpression::Compiled {
  mu::Parser parser;
  std::vector<double> slots;  ///< one per signal, bound to the parser's variables
  std::mutex mutex;
};

namespace {

// An assignment ("x = 1") would write into a slot: refused (comparisons are fine).
bool has_assignment(const std::string& e) {
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] != '=') continue;
    const char prev = i > 0 ? e[i - 1] : ' ', next = i + 1 < e.size() ? e[i + 1] : ' ';
    if (next == '=') {
      ++i;
      continue;
    }
    if (prev != '<' && prev != '>' && prev != '!') return true;
  }
  return false;
}

}  // namespace

SignalExpression::SignalExpression(const ConfigNode& n, const std::vector<std::string>& signals)
    : c_(std::make_unique<Compiled>()) {
  text_ = n.string("expr");
  where_ = n.where("expr");
  max_ = n.number("max", Range::positive());
  const auto names = signals.empty() ? std::string("none") : fmt::format("{}", fmt::join(signals, ", "));
  if (has_assignment(text_)) n.fail("expr", fmt::format("'{}': assignments are not allowed", text_));
  c_->slots.assign(signals.size(), 0.0);
  try {
    for (std::size_t i = 0; i < signals.size(); ++i) c_->parser.DefineVar(signals[i], &c_->slots[i]);
    c_->parser.SetExpr(text_);
    c_->parser.Eval();
    if (c_->parser.GetNumResults() != 1) n.fail("expr", fmt::format("'{}': one expression (no commas)", text_));
  } catch (const mu::ParserError& e) {
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN || e.GetCode() == mu::ecUNEXPECTED_VAR)
      n.fail("expr", fmt::format("'{}': unknown name '{}' at character {}{} (signals: {})", text_, e.GetToken(),
                                 e.GetPos() + 1, did_you_mean(e.GetToken(), signals), names));
    n.fail("expr", fmt::format("'{}': {} (at character {})", text_, e.GetMsg(), e.GetPos() + 1));
  }
  for (const auto& [name, ptr] : c_->parser.GetUsedVar())
    used_.push_back(static_cast<std::size_t>(ptr - c_->slots.data()));
  std::sort(used_.begin(), used_.end());
  c_->parser.Eval();  // GetUsedVar drops the bytecode: build it again here, not in the first step
}

SignalExpression::~SignalExpression() = default;

double SignalExpression::evaluate(std::span<const double> signals) const {
  double v = 0.0;
  {
    std::lock_guard<std::mutex> lock(c_->mutex);
    for (std::size_t i : used_) c_->slots[i] = signals[i];
    v = c_->parser.Eval();
  }
  if (!std::isfinite(v) || v < 0 || v > max_)
    throw Error(
        fmt::format("{}: '{}' = {} W/K during a step, outside [0, {}] (the declared max)", where_, text_, v, max_));
  return v;
}

}  // namespace mdp::cabin
