#pragma once
// Per-group figures of `mdp compare` (the report spec's `groups:`): every row's objective and table
// KPIs over each bin of the test scenarios (e.g. seasons of the ambient temperature), for table.md,
// results.json and report.html. Generic: the bins are of any start-state variable or signal draw.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mdp/evaluate.hpp"
#include "mdp/problem.hpp"

namespace mdp::app {

/// The test scenarios of each bin, by index (a scenario outside every bin is in none).
std::vector<std::vector<std::size_t>> scenarios_per_group(const Problem& p, const ScenarioGroups& g);

/// results.json's `groups`: {by, outside, groups: [{name, range, scenarios, count, rows: {ROW: {FIGURE:
/// {mean, ci95, std}}}}]} for every figure; null when the problem declares no groups.
nlohmann::json groups_json(const Problem& p, const std::vector<EvalSummary>& rows);

/// table.md's section: per bin, every row's objective and table KPIs (mean ± 95 % CI over the bin's
/// scenarios); empty when the problem declares no groups.
std::string groups_md(const Problem& p, const std::vector<EvalSummary>& rows);

}  // namespace mdp::app
