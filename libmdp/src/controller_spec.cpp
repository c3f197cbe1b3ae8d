#include "mdp/controller_spec.hpp"

#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mdp/io.hpp"

namespace mdp {
namespace {

std::size_t parse_constant(const Problem& p, const std::string& spec, const std::string& body) {
  const auto& A = p.actions();
  std::vector<double> v(A.dim_count(), 0.0);
  std::vector<bool> given(A.dim_count(), false);
  std::size_t start = 0;
  while (start <= body.size()) {
    auto comma = body.find(',', start);
    if (comma == std::string::npos) comma = body.size();
    const std::string item = body.substr(start, comma - start);
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw Error(fmt::format("--controller {}: expected NAME=VALUE, got '{}'", spec, item));
    const std::string name = item.substr(0, eq);
    auto d = A.find_dim(name);
    if (!d)
      throw Error(fmt::format("--controller {}: '{}' is not an action dimension (actions: {})", spec, name,
                              fmt::join(A.names(), ", ")));
    double x = 0;
    try {
      std::size_t used = 0;
      x = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw Error(fmt::format("--controller {}: '{}' is not a number", spec, item.substr(eq + 1)));
    }
    v[*d] = x;
    given[*d] = true;
    start = comma + 1;
  }
  for (std::size_t d = 0; d < v.size(); ++d)
    if (!given[d]) throw Error(fmt::format("--controller {}: no value for action dimension '{}'", spec, A.dim(d).name));
  auto a = A.find(v);
  if (!a) {
    std::string allowed;
    for (std::size_t d = 0; d < A.dim_count(); ++d)
      allowed += fmt::format("{}{} in {{{}}}", d ? "; " : "", A.dim(d).name, fmt::join(A.dim(d).values, ", "));
    throw Error(fmt::format("--controller {}: not in the action set ({})", spec, allowed));
  }
  return *a;
}

}  // namespace

NamedController make_controller(const Problem& problem, const std::string& spec) {
  if (spec.rfind("constant:", 0) == 0)
    return {spec, std::make_unique<ConstantController>(parse_constant(problem, spec, spec.substr(9)))};
  if (spec.rfind("policy:", 0) == 0) {
    const std::filesystem::path file = spec.substr(7);
    return {"policy:" + file.string(), problem.registry().load_policy(problem, file)};
  }
  const auto at = spec.find('@');
  if (at != std::string::npos) {
    const std::string name = spec.substr(0, at);
    auto c = problem.make_named_controller(name);
    apply_parameter_file(*c, name, spec.substr(at + 1));
    return {name + "@tuned", std::move(c)};
  }
  return {spec, problem.make_named_controller(spec)};
}

void write_parameter_file(const std::filesystem::path& file, const std::string& controller, const ParameterSet& params,
                          const std::string& comment) {
  YAML::Emitter out;
  if (!comment.empty()) out << YAML::Comment(comment);
  out << YAML::BeginMap << YAML::Key << "controller" << YAML::Value << controller;
  out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (const auto& p : params) out << YAML::Key << p.name << YAML::Value << YAML::Precision(17) << p.value;
  out << YAML::EndMap << YAML::EndMap;
  write_atomic(file, std::string(out.c_str()) + "\n");
}

void apply_parameter_file(Controller& c, const std::string& controller_name, const std::filesystem::path& file) {
  auto root = ConfigNode::load_file(file);
  const auto name = root.string("controller");
  if (name != controller_name)
    root.fail("controller", fmt::format("these parameters are for '{}', not '{}'", name, controller_name));
  auto params = c.parameters();
  if (params.empty()) root.fail("parameters", fmt::format("controller '{}' has no tunable parameters", name));
  auto node = root.child("parameters");
  std::vector<double> v;
  for (const auto& p : params) v.push_back(node.number(p.name, p.value, Range{p.min, p.max}));
  node.finish();
  root.finish();
  c.set_parameters(v);
}

}  // namespace mdp
