#pragma once
// State spaces (named, bounded continuous dimensions) and action sets (products of named
// discrete dimensions, enumerated once into a flat table so an action is just an index).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mdp {

struct Dimension {
  std::string name;
  double min = 0.0;
  double max = 0.0;
  std::string unit;
};

class StateSpace {
 public:
  StateSpace() = default;
  explicit StateSpace(std::vector<Dimension> dims);  ///< throws on duplicate names or min >= max
  std::size_t size() const { return dims_.size(); }
  const Dimension& operator[](std::size_t i) const { return dims_[i]; }
  const std::vector<Dimension>& dims() const { return dims_; }
  std::optional<std::size_t> find(std::string_view name) const;
  std::size_t index(std::string_view name) const;  ///< throws Error naming the unknown variable
  bool contains(std::span<const double> x) const;
  std::vector<std::string> names() const;

 private:
  std::vector<Dimension> dims_;
};

struct ActionDimension {
  std::string name;
  std::vector<double> values;
  std::string unit;
};

/// Cartesian product of discrete dimensions; flat index with the last dimension fastest.
class ActionSet {
 public:
  ActionSet() = default;
  explicit ActionSet(std::vector<ActionDimension> dims);  ///< throws on empty/duplicate values
  std::size_t size() const { return count_; }
  std::size_t dim_count() const { return dims_.size(); }
  const ActionDimension& dim(std::size_t d) const { return dims_[d]; }
  const std::vector<ActionDimension>& dims() const { return dims_; }
  std::optional<std::size_t> find_dim(std::string_view name) const;
  std::size_t dim_index(std::string_view name) const;
  /// The values of action `a`, dim_count() doubles.
  std::span<const double> values(std::size_t a) const { return {table_.data() + a * dims_.size(), dims_.size()}; }
  double value(std::size_t a, std::size_t d) const { return table_[a * dims_.size() + d]; }
  /// Index of the value of dimension d in action a.
  std::size_t component(std::size_t a, std::size_t d) const { return components_[a * dims_.size() + d]; }
  /// Flat index from per-dimension value indices.
  std::size_t compose(std::span<const std::size_t> components) const;
  /// Exact match (within 1e-9 relative); nullopt when some value is not in the set.
  std::optional<std::size_t> find(std::span<const double> values) const;
  /// Nearest allowed value per dimension (ties go to the lower value): the documented rule for
  /// mapping continuous controller outputs onto the set.
  std::size_t nearest(std::span<const double> values) const;
  std::size_t nearest_component(std::size_t d, double v) const;
  std::vector<std::string> names() const;

 private:
  std::vector<ActionDimension> dims_;
  std::vector<double> table_;
  std::vector<std::size_t> components_;
  std::vector<std::size_t> strides_;
  std::size_t count_ = 0;
};

/// A stable hash (FNV-1a over names, bounds and values) identifying a problem's spaces, recorded in
/// policy files so a policy is refused for a problem it does not fit.
std::uint64_t space_hash(const StateSpace& s, const ActionSet& a);

}  // namespace mdp
