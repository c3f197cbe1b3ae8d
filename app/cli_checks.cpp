// Checks of numeric command-line values with messages a person can act on. CLI11's own
// (CLI::PositiveNumber, CLI::Range) print "Value abc not in range 0.000000 to 1797693134862315…",
// and an option without a check prints "Could not convert: --seed = abc".
#include <charconv>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "app.hpp"

namespace mdp::app {
namespace {

/// "a positive whole number", "a whole number from 1 to 1000", ...: what the option takes.
// Bounds at a type's limit (int, long) are there for the conversion only: not worth naming.
bool unbounded(std::int64_t max) { return max >= std::numeric_limits<int>::max(); }

std::string describe_whole(std::int64_t min, std::int64_t max) {
  if (unbounded(max) && min == 1) return "a positive whole number";
  if (unbounded(max)) return fmt::format("a whole number, {} or more", min);
  return fmt::format("a whole number from {} to {}", min, max);
}

std::string describe_real(double min, double max) {
  if (std::isinf(max)) return fmt::format("a number, {:g} or more", min);
  return fmt::format("a number from {:g} to {:g}", min, max);
}

/// The whole number `text` stands for ("12", "+12", "2e7"), or nullopt.
std::optional<std::int64_t> parse_whole(const std::string& text) {
  std::int64_t v = 0;
  const char* first = text.data() + (text.starts_with('+') ? 1 : 0);
  const char* last = text.data() + text.size();
  if (auto [end, ec] = std::from_chars(first, last, v); ec == std::errc() && end == last) return v;
  // 2e7 and the like: exact whole numbers written as reals (below 2^53, where doubles are exact).
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(d) || d != std::floor(d) ||
      std::fabs(d) > 9007199254740992.0)
    return std::nullopt;
  return static_cast<std::int64_t>(d);
}

}  // namespace

CLI::Validator whole_number(std::int64_t min, std::int64_t max) {
  const std::string what = describe_whole(min, max);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const auto v = parse_whole(text);
        if (!v || *v < min || *v > max)
          return fmt::format("expected {}, got '{}'{}", what, text,
                             v && *v > max && unbounded(max) ? " (too large)" : "");
        text = std::to_string(*v);  // what CLI11 then converts
        return {};
      },
      !unbounded(max) ? fmt::format("[{} - {}]", min, max)
      : min == 1      ? std::string("POSITIVE")
      : min == 0      ? std::string("NONNEGATIVE")
                      : fmt::format(">= {}", min));
}

CLI::Validator real_number(double min, double max) {
  const std::string what = describe_real(min, max);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v < min || v > max)
          return fmt::format("expected {}, got '{}'", what, text);
        return {};
      },
      std::isinf(max) ? (min == 0 ? std::string("NONNEGATIVE") : fmt::format(">= {:g}", min))
                      : fmt::format("[{:g} - {:g}]", min, max));
}

CLI::Validator thread_count() { return whole_number(0, std::numeric_limits<int>::max()); }

}  // namespace mdp::app
