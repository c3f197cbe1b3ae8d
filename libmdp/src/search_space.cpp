// Search spaces declared in a problem file (search_space.hpp).
#include "mdp/search_space.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mdp {
namespace {

void read_range(const ConfigNode& node, const std::string& key, const std::vector<double>& r, SearchDim& d) {
  if (r.size() != 2) node.fail(key, fmt::format("a range is [min, max], got {} numbers", r.size()));
  d.min = r[0];
  d.max = r[1];
  if (!(d.min < d.max)) node.fail(key, fmt::format("min {} must be less than max {}", d.min, d.max));
  if (d.scale == SearchDim::Scale::log && !(d.min > 0))
    node.fail(key, fmt::format("a log range needs min > 0, got [{}, {}]", d.min, d.max));
  if (d.integer && std::ceil(d.min) > std::floor(d.max))
    node.fail(key, fmt::format("no whole number in [{}, {}]", d.min, d.max));
}

}  // namespace

SearchDim read_search_dim(const ConfigNode& node, const std::string& key) {
  SearchDim d;
  d.key = key;
  d.where = node.where(key);
  if (!node.is_map_at(key)) {
    read_range(node, key, node.numbers(key), d);
    return d;
  }
  const auto e = node.child(key);
  if (e.has("choices")) {
    d.scale = SearchDim::Scale::choice;
    d.choices = e.strings("choices");
    if (d.choices.empty()) e.fail("choices", "an empty list of choices");
  } else {
    d.scale =
        e.choice("scale", {"linear", "log"}, "linear") == "log" ? SearchDim::Scale::log : SearchDim::Scale::linear;
    d.integer = e.boolean("integer", false);
    read_range(e, "range", e.numbers("range"), d);
  }
  e.finish();
  return d;
}

namespace {

std::string value_text(const SearchDim& d, Rng& rng) {
  using S = SearchDim::Scale;
  if (d.scale == S::choice) return d.choices[rng.below(d.choices.size())];
  if (d.integer) {
    const auto lo = static_cast<std::int64_t>(std::ceil(d.min)), hi = static_cast<std::int64_t>(std::floor(d.max));
    if (d.scale == S::linear) return fmt::format("{}", lo + static_cast<std::int64_t>(rng.below(hi - lo + 1)));
    // log-uniform over [lo - 0.5, hi + 0.5) rounded, so each end gets its share
    const double a = std::log(std::max(0.5, lo - 0.5)), b = std::log(hi + 0.5);
    const auto v = static_cast<std::int64_t>(std::llround(std::exp(a + (b - a) * rng.uniform())));
    return fmt::format("{}", std::clamp(v, lo, hi));
  }
  const double u = rng.uniform();
  const double v = d.scale == S::log ? std::exp(std::log(d.min) + u * (std::log(d.max) - std::log(d.min)))
                                     : d.min + u * (d.max - d.min);
  return fmt::format("{}", v);  // shortest round-trip text: the override reads back this very double
}

}  // namespace

std::vector<SearchDim> read_search_space(const ConfigNode& node) {
  std::vector<SearchDim> dims;
  for (const auto& k : node.keys()) dims.push_back(read_search_dim(node, k));
  return dims;
}

SearchPoint sample_point(const std::vector<SearchDim>& dims, Rng& rng) {
  SearchPoint p;
  for (const auto& d : dims) p.emplace_back(d.key, value_text(d, rng));
  return p;
}

std::vector<Override> point_overrides(const std::string& section, const SearchPoint& point) {
  std::vector<Override> out;
  for (const auto& [k, v] : point) out.push_back(parse_override(section + "." + k + "=" + v));
  return out;
}

}  // namespace mdp
