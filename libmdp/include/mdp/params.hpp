#pragma once
// Named, bounded parameters: the only thing generic tools (the NLopt tuner, sweeps, `mdp validate`)
// see of a controller or solver (OMPL's ParamSet idea). A parameter's name is its key in the
// plugin's YAML section, so `--set solver.NAME=` and `--grid solver.NAME=` reach it. Controllers
// keep their live values in one and read them by index on the hot path; mdp/param_config.hpp
// declares one from a YAML key.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "mdp/error.hpp"

namespace mdp {

struct Parameter {
  std::string name;
  double value = 0.0;
  double min = 0.0;
  double max = 0.0;
  bool integer = false;  ///< rounded to the nearest integer when set
  std::string description;

  bool contains(double v) const { return v >= min && v <= max && (!integer || v == std::round(v)); }
  /// `v` brought inside [min, max] (and rounded for an integer parameter).
  double admit(double v) const {
    const double c = std::clamp(v, min, max);
    return integer ? std::round(c) : c;
  }
  /// "0 to 10", "whole numbers 1 to 1000000", "at least 0", "any number": for messages and listings.
  std::string describe_range() const {
    const char* kind = integer ? "whole numbers " : "";
    if (std::isinf(min) && std::isinf(max)) return integer ? "any whole number" : "any number";
    // A closed range's "> 0" is written as the smallest positive double: say what it means.
    const bool positive = min > 0 && min <= std::numeric_limits<double>::min();
    if (positive && std::isinf(max)) return integer ? "positive whole numbers" : "any positive number";
    if (positive) return fmt::format("{}above 0 to {:g}", kind, max);
    if (std::isinf(max)) return fmt::format("{}at least {:g}", kind, min);
    if (std::isinf(min)) return fmt::format("{}at most {:g}", kind, max);
    return fmt::format("{}{:g} to {:g}", kind, min, max);
  }
};

class ParameterSet {
 public:
  ParameterSet() = default;
  explicit ParameterSet(std::vector<Parameter> p) : params_(std::move(p)) {}
  /// Appends `p` as given and returns its index (the handle a controller reads it by).
  std::size_t add(Parameter p) {
    params_.push_back(std::move(p));
    return params_.size() - 1;
  }
  /// Appends `p` with its value brought inside its bounds (a default from elsewhere, e.g. a rules file).
  std::size_t add_admitted(Parameter p) {
    p.value = p.admit(p.value);
    return add(std::move(p));
  }
  std::size_t size() const { return params_.size(); }
  bool empty() const { return params_.empty(); }
  const Parameter& operator[](std::size_t i) const { return params_[i]; }
  Parameter& operator[](std::size_t i) { return params_[i]; }
  double value(std::size_t i) const { return params_[i].value; }
  std::optional<std::size_t> find(std::string_view name) const {
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].name == name) return i;
    return std::nullopt;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& p : params_) n.push_back(p.name);
    return n;
  }
  std::vector<double> values() const {
    std::vector<double> v;
    for (const auto& p : params_) v.push_back(p.value);
    return v;
  }
  /// Sets every value by position, each brought inside its bounds (what `set_parameters` does).
  /// Throws Error when the count differs and NumericError on NaN.
  void assign(std::span<const double> v) {
    if (v.size() != params_.size())
      throw Error(fmt::format("set_parameters: got {} values for {} parameters", v.size(), params_.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::isnan(v[i])) throw NumericError(fmt::format("set_parameters: {} is NaN", params_[i].name));
    for (std::size_t i = 0; i < v.size(); ++i) params_[i].value = params_[i].admit(v[i]);
  }
  auto begin() const { return params_.begin(); }
  auto end() const { return params_.end(); }

 private:
  std::vector<Parameter> params_;
};

}  // namespace mdp
