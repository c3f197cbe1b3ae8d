#pragma once
// KPI tables, JSON and per-scenario CSV from evaluation summaries: shared by `mdp evaluate`,
// `mdp compare` and the Python package (libmdp.evaluate), so all print and write the same figures
// the same way.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mdp/evaluate.hpp"
#include "mdp/problem.hpp"

namespace mdp::runs {

/// Figures a table shows: mean_reward, then the problem's metrics in file order.
std::vector<std::string> report_figures(const Problem& p);
/// Unit of a figure ("" when none).
std::string figure_unit(const Problem& p, const std::string& figure);

/// A checksum of a scenario set's start states ("test" or "train"; 0 for another name), written to
/// results so that rows read back from another run are known to share the scenarios.
std::uint32_t scenarios_crc32(const Problem& p, const std::string& scenario_set);

/// One row per controller: mean ± 95 % CI of each report figure.
std::string report_table(const Problem& p, std::span<const EvalSummary> rows);
/// {"problem", "problem_file", "scenario_set", "scenarios", "scenarios_crc32", "figures": [{name, unit}],
///  "controllers": [{"name", F, F_ci95, F_std for every figure (mean_reward, return, steps, r_*, metrics)}]}.
nlohmann::json report_json(const Problem& p, std::span<const EvalSummary> rows, const std::string& scenario_set);
/// controller,scenario,<every figure>: one row per controller and scenario.
std::string report_csv(const Problem& p, std::span<const EvalSummary> rows);
/// Writes JSON (2-space indent) atomically.
void write_json(const std::string& file, const nlohmann::json& j);

}  // namespace mdp::runs
