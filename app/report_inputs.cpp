#include "report_inputs.hpp"

#include <fmt/format.h>

#include "compare_stages.hpp"
#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"
#include "report_html.hpp"
#include "run_record.hpp"

namespace mdp::app {
namespace {

std::string start_states_csv(const Problem& p) {
  std::string out = "scenario";
  for (const auto& n : p.state_space().names()) out += "," + n;
  for (const auto& n : p.signals().draw_names()) out += "," + n;  // a scenario's values end with its draws
  out += "\n";
  const auto& test = p.test_scenarios();
  for (std::size_t i = 0; i < test.size(); ++i) {
    out += fmt::format("{}", i);
    for (double v : test[i]) out += fmt::format(",{}", v);  // shortest round-trip form
    out += "\n";
  }
  return out;
}

nlohmann::json declared_parameters(const ComparePlan& plan) {
  auto j = nlohmann::json::object();
  for (const auto& t : plan.tunings) {
    auto list = nlohmann::json::array();
    for (const auto& p : make_controller(*plan.problem, t.controller).controller->parameters())
      list.push_back({{"name", p.name}, {"value", p.value}, {"min", p.min}, {"max", p.max}});
    j[t.controller] = list;
  }
  return j;
}

}  // namespace

void write_compare_report(const Context& ctx, const ComparePlan& plan) {
  const auto& out = plan.options.out;
  write_atomic(out / "test_scenarios.csv", start_states_csv(*plan.problem));
  write_atomic(out / "parameters.json", declared_parameters(plan).dump(2) + "\n");
  const auto results = nlohmann::json::parse(read_file(out / "results.json"));
  write_run_record(out / "run.json", ctx.start, results.value("timing_seconds", nlohmann::json::object()));
  write_report(out);
}

}  // namespace mdp::app
