#pragma once
// Named, bounded parameters: the only thing generic tools (the NLopt tuner, sweeps) see of a
// controller or solver (OMPL's ParamSet idea).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mdp {

struct Parameter {
  std::string name;
  double value = 0.0;
  double min = 0.0;
  double max = 0.0;
  bool integer = false;  ///< rounded to the nearest integer when set
  std::string description;
};

class ParameterSet {
 public:
  ParameterSet() = default;
  explicit ParameterSet(std::vector<Parameter> p) : params_(std::move(p)) {}
  void add(Parameter p) { params_.push_back(std::move(p)); }
  std::size_t size() const { return params_.size(); }
  bool empty() const { return params_.empty(); }
  const Parameter& operator[](std::size_t i) const { return params_[i]; }
  Parameter& operator[](std::size_t i) { return params_[i]; }
  std::optional<std::size_t> find(std::string_view name) const {
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].name == name) return i;
    return std::nullopt;
  }
  std::vector<double> values() const {
    std::vector<double> v;
    for (const auto& p : params_) v.push_back(p.value);
    return v;
  }
  auto begin() const { return params_.begin(); }
  auto end() const { return params_.end(); }

 private:
  std::vector<Parameter> params_;
};

}  // namespace mdp
