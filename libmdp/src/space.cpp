#include "mdp/space.hpp"

#include <cmath>
#include <cstring>
#include <set>

#include <fmt/format.h>

#include "mdp/error.hpp"

namespace mdp {

StateSpace::StateSpace(std::vector<Dimension> dims) : dims_(std::move(dims)) {
  std::set<std::string> seen;
  for (const auto& d : dims_) {
    if (d.name.empty()) throw Error("state dimension with an empty name");
    if (!seen.insert(d.name).second) throw Error(fmt::format("duplicate state dimension '{}'", d.name));
    if (!(d.min < d.max))
      throw Error(fmt::format("state dimension '{}': min {} must be below max {}", d.name, d.min, d.max));
  }
}

std::optional<std::size_t> StateSpace::find(std::string_view name) const {
  for (std::size_t i = 0; i < dims_.size(); ++i)
    if (dims_[i].name == name) return i;
  return std::nullopt;
}

std::size_t StateSpace::index(std::string_view name) const {
  if (auto i = find(name)) return *i;
  throw Error(fmt::format("unknown state variable '{}' (state: {})", name, fmt::join(names(), ", ")));
}

bool StateSpace::contains(std::span<const double> x) const {
  for (std::size_t i = 0; i < dims_.size(); ++i)
    if (!(x[i] >= dims_[i].min && x[i] <= dims_[i].max)) return false;
  return true;
}

std::vector<std::string> StateSpace::names() const {
  std::vector<std::string> n;
  for (const auto& d : dims_) n.push_back(d.name);
  return n;
}

ActionSet::ActionSet(std::vector<ActionDimension> dims) : dims_(std::move(dims)) {
  std::set<std::string> seen;
  count_ = dims_.empty() ? 0 : 1;
  for (const auto& d : dims_) {
    if (!seen.insert(d.name).second) throw Error(fmt::format("duplicate action dimension '{}'", d.name));
    if (d.values.empty()) throw Error(fmt::format("action dimension '{}' has no values", d.name));
    std::set<double> vs(d.values.begin(), d.values.end());
    if (vs.size() != d.values.size()) throw Error(fmt::format("action dimension '{}' repeats a value", d.name));
    count_ *= d.values.size();
  }
  const std::size_t n = dims_.size();
  strides_.assign(n, 1);
  for (std::size_t d = n; d-- > 1;) strides_[d - 1] = strides_[d] * dims_[d].values.size();
  table_.resize(count_ * n);
  components_.resize(count_ * n);
  for (std::size_t a = 0; a < count_; ++a) {
    for (std::size_t d = 0; d < n; ++d) {
      const std::size_t c = (a / strides_[d]) % dims_[d].values.size();
      components_[a * n + d] = c;
      table_[a * n + d] = dims_[d].values[c];
    }
  }
}

std::optional<std::size_t> ActionSet::find_dim(std::string_view name) const {
  for (std::size_t i = 0; i < dims_.size(); ++i)
    if (dims_[i].name == name) return i;
  return std::nullopt;
}

std::size_t ActionSet::dim_index(std::string_view name) const {
  if (auto i = find_dim(name)) return *i;
  throw Error(fmt::format("unknown action dimension '{}' (actions: {})", name, fmt::join(names(), ", ")));
}

std::size_t ActionSet::compose(std::span<const std::size_t> c) const {
  std::size_t a = 0;
  for (std::size_t d = 0; d < dims_.size(); ++d) a += c[d] * strides_[d];
  return a;
}

std::optional<std::size_t> ActionSet::find(std::span<const double> values) const {
  std::size_t a = 0;
  for (std::size_t d = 0; d < dims_.size(); ++d) {
    bool hit = false;
    for (std::size_t c = 0; c < dims_[d].values.size(); ++c) {
      const double v = dims_[d].values[c];
      if (std::fabs(v - values[d]) <= 1e-9 * std::max(1.0, std::fabs(v))) {
        a += c * strides_[d];
        hit = true;
        break;
      }
    }
    if (!hit) return std::nullopt;
  }
  return a;
}

std::size_t ActionSet::nearest_component(std::size_t d, double v) const {
  const auto& vals = dims_[d].values;
  std::size_t best = 0;
  double best_dist = std::fabs(vals[0] - v);
  for (std::size_t c = 1; c < vals.size(); ++c) {
    const double dist = std::fabs(vals[c] - v);
    if (dist < best_dist || (dist == best_dist && vals[c] < vals[best])) {
      best = c;
      best_dist = dist;
    }
  }
  return best;
}

std::size_t ActionSet::nearest(std::span<const double> values) const {
  std::size_t a = 0;
  for (std::size_t d = 0; d < dims_.size(); ++d) a += nearest_component(d, values[d]) * strides_[d];
  return a;
}

std::vector<std::string> ActionSet::names() const {
  std::vector<std::string> n;
  for (const auto& d : dims_) n.push_back(d.name);
  return n;
}

std::uint64_t space_hash(const StateSpace& s, const ActionSet& a) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto mix = [&h](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 0x100000001b3ULL;
    }
  };
  for (const auto& d : s.dims()) {
    mix(d.name.data(), d.name.size());
    mix(&d.min, sizeof d.min);
    mix(&d.max, sizeof d.max);
  }
  const char sep = '|';
  mix(&sep, 1);
  for (const auto& d : a.dims()) {
    mix(d.name.data(), d.name.size());
    for (double v : d.values) mix(&v, sizeof v);
  }
  return h;
}

}  // namespace mdp
