#include "mdp/runs/report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "mdp/io.hpp"

namespace mdp::runs {

std::vector<std::string> report_figures(const Problem& p) {
  std::vector<std::string> f{"mean_reward"};
  for (const auto& m : p.metrics()) f.push_back(m.name);
  return f;
}

std::string figure_unit(const Problem& p, const std::string& figure) {
  for (const auto& m : p.metrics())
    if (m.name == figure) return m.unit;
  return {};
}

std::uint32_t scenarios_crc32(const Problem& p, const std::string& scenario_set) {
  if (scenario_set != "test" && scenario_set != "train") return 0;
  std::string text;  // shortest round-trip decimal forms: the same on every platform
  for (const auto& x : scenario_set == "test" ? p.test_scenarios() : p.train_scenarios())
    for (double v : x) text += fmt::format("{} ", v);
  return crc32(text);
}

std::string report_table(const Problem& p, std::span<const EvalSummary> rows) {
  const auto figs = report_figures(p);
  std::size_t name_w = 10;
  for (const auto& r : rows) name_w = std::max(name_w, r.controller.size());
  std::vector<std::vector<std::string>> cells(rows.size());
  std::vector<std::size_t> width(figs.size());
  for (std::size_t f = 0; f < figs.size(); ++f) {
    const auto unit = figure_unit(p, figs[f]);
    width[f] = figs[f].size() + (unit.empty() ? 0 : unit.size() + 3);
  }
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t f = 0; f < figs.size(); ++f) {
      const auto& a = rows[i].at(figs[f]);
      cells[i].push_back(fmt::format("{:.4g} ± {:.2g}", a.mean, a.ci95));
      width[f] = std::max(width[f], cells[i].back().size() - 1);  // "±" is two bytes, one column
    }
  std::string out = fmt::format("{:<{}}", "controller", name_w);
  for (std::size_t f = 0; f < figs.size(); ++f) {
    const auto unit = figure_unit(p, figs[f]);
    out += fmt::format("  {:>{}}", unit.empty() ? figs[f] : fmt::format("{} ({})", figs[f], unit), width[f]);
  }
  out += "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out += fmt::format("{:<{}}", rows[i].controller, name_w);
    for (std::size_t f = 0; f < figs.size(); ++f) out += fmt::format("  {:>{}}", cells[i][f], width[f] + 1);
    out += "\n";
  }
  return out;
}

nlohmann::json report_json(const Problem& p, std::span<const EvalSummary> rows, const std::string& scenario_set) {
  nlohmann::json j;
  j["problem"] = p.name();
  j["problem_file"] = p.source_file().string();
  j["scenario_set"] = scenario_set;
  j["scenarios"] = rows.empty() ? 0 : rows.front().scenarios.size();
  if (const auto crc = scenarios_crc32(p, scenario_set)) j["scenarios_crc32"] = crc;
  j["figures"] = nlohmann::json::array();
  for (const auto& f : figure_names(p)) j["figures"].push_back({{"name", f}, {"unit", figure_unit(p, f)}});
  j["controllers"] = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json c;
    c["name"] = r.controller;
    for (std::size_t f = 0; f < r.figure_names.size(); ++f) {
      const auto& a = r.aggregates[f];
      c[r.figure_names[f]] = a.mean;
      c[r.figure_names[f] + "_ci95"] = a.ci95;
      c[r.figure_names[f] + "_std"] = a.stddev;
    }
    j["controllers"].push_back(std::move(c));
  }
  return j;
}

std::string report_csv(const Problem& p, std::span<const EvalSummary> rows) {
  std::string out = "controller,scenario";
  for (const auto& f : figure_names(p)) out += "," + f;
  out += "\n";
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.scenarios.size(); ++i) {
      out += fmt::format("{},{}", r.controller, i);
      for (double v : r.scenarios[i].values) out += fmt::format(",{}", v);  // shortest round-trip form
      out += "\n";
    }
  return out;
}

void write_json(const std::string& file, const nlohmann::json& j) { write_atomic(file, j.dump(2) + "\n"); }

}  // namespace mdp::runs
