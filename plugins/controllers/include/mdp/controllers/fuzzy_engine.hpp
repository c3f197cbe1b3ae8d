#pragma once
// A fuzzylite Mamdani engine loaded from an FLL file, with the set shapes the fuzzy controller tunes.
// fuzzylite engines are stateful (inputs, outputs and aggregated terms live in the engine), so every
// controller clone owns its own copy; fuzzylite's headers stay out of this one (pimpl).
#include <array>
#include <filesystem>
#include <memory>
#include <string>

namespace fl {
class Engine;
class InputVariable;
class OutputVariable;
}  // namespace fl

namespace mdp::controllers {

/// FLL variable names the controller binds to.
struct FuzzyNames {
  std::string sensor = "T_s";  ///< input: sensor temperature
  std::string mass = "T_m";    ///< input: interior-mass temperature
  std::string vent = "T_i";    ///< output: vent temperature
  std::string fan = "v_i";     ///< output: fan flow
};

/// The tunable shape of the sets.
///  inputs  cold    = Ramp(c - h, c - h - r)                 (1 below c - h - r)
///          neutral = Trapezoid(c - h - r, c - h, c + h, c + h + r)
///          hot     = Ramp(c + h, c + h + r)                 (1 above c + h + r)
///  outputs low     = Trapezoid(min, min, lo, mid)           (1 below lo)
///          medium  = Triangle(lo, mid, hi)
///          high    = Trapezoid(mid, hi, max, max)           (1 above hi)
/// so that each variable's memberships sum to one everywhere.
struct FuzzyShape {
  struct Input {
    double centre = 24, halfwidth = 1, ramp = 1;
  };
  struct Output {
    double low = 0, medium = 0, high = 0;
  };
  Input sensor, mass;
  Output vent, fan;
  static constexpr std::size_t count = 12;
  std::array<double, count> to_array() const;
  static FuzzyShape from_array(const std::array<double, count>& v);
};

class FuzzyEngine {
 public:
  /// Loads and checks an FLL file: the four variables exist, have the terms cold/neutral/hot and
  /// low/medium/high of the shapes above, and the engine is ready. Throws Error naming the file.
  FuzzyEngine(const std::filesystem::path& fll, FuzzyNames names);
  FuzzyEngine(const FuzzyEngine& other);
  FuzzyEngine& operator=(const FuzzyEngine& other);
  ~FuzzyEngine();

  const FuzzyShape& shape() const { return shape_; }
  /// Output variable ranges (bounds for the output breakpoints).
  std::array<double, 2> vent_range() const { return vent_range_; }
  std::array<double, 2> fan_range() const { return fan_range_; }
  /// Rewrites the terms; breakpoints are ordered (medium >= low, high >= medium) and the result kept.
  void set_shape(const FuzzyShape& s);

  /// Runs the engine. Outputs are NaN where no rule fired (callers substitute a fallback).
  void process(double sensor, double mass, double& vent, double& fan);
  bool ready(std::string* status = nullptr) const;
  fl::Engine& engine() { return *engine_; }

 private:
  void bind();
  std::unique_ptr<fl::Engine> engine_;
  FuzzyNames names_;
  std::string file_;
  fl::InputVariable* in_s_ = nullptr;
  fl::InputVariable* in_m_ = nullptr;
  fl::OutputVariable* out_v_ = nullptr;
  fl::OutputVariable* out_f_ = nullptr;
  FuzzyShape shape_;
  std::array<double, 2> vent_range_{}, fan_range_{};
};

}  // namespace mdp::controllers
