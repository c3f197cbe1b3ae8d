#pragma once
// Controller specifications as users type them after --controller:
//   constant:NAME=VALUE,...   one fixed action (values must be in the action set)
//   policy:FILE               a trained policy file (format chosen by its magic bytes)
//   NAME                      a controller declared under `controllers:` in the problem
//   NAME@FILE.yaml            the same with tuned parameters from FILE ("NAME@tuned" in tables)
#include <filesystem>
#include <memory>
#include <string>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"

namespace mdp {

struct NamedController {
  std::string name;  ///< display name for tables and JSON
  std::unique_ptr<Controller> controller;
};

NamedController make_controller(const Problem& problem, const std::string& spec);

/// Always applies the same action.
class ConstantController final : public Controller {
 public:
  explicit ConstantController(std::size_t action) : action_(action) {}
  std::size_t act(const Observation&) override { return action_; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<ConstantController>(*this); }

 private:
  std::size_t action_;
};

/// Writes a tuned-parameter file read by NAME@FILE.yaml: controller name, and name: value pairs.
void write_parameter_file(const std::filesystem::path& file, const std::string& controller, const ParameterSet& params,
                          const std::string& comment = {});
/// Applies a parameter file to a controller (names and bounds checked, errors with position).
void apply_parameter_file(Controller& c, const std::string& controller_name, const std::filesystem::path& file);

}  // namespace mdp
