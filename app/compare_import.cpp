// Rows of another run (`mdp compare --include`): a results.json naming the problem, scenario set
// and figures, with the per-scenario figures in scenarios.csv beside it (the files `mdp compare`
// and `mdp evaluate --json --csv` write, and that another program can write for its own rows).
// The rows are rebuilt from the per-scenario values, so their intervals are computed as ours are.
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "report.hpp"

namespace mdp::app {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// Checks the file is about the same problem and test scenarios, with every figure we report.
void check_header(const ComparePlan& plan, const nlohmann::json& j, const std::string& file) {
  const auto& P = *plan.problem;
  auto fail = [&](const std::string& why) { throw Error(fmt::format("--include {}: {}", file, why)); };
  if (!j.is_object() || !j.contains("problem") || !j.contains("scenarios") || !j.contains("scenario_set"))
    fail("not a results file (needs problem, scenario_set, scenarios)");
  if (j["problem"] != P.name()) fail(fmt::format("problem '{}', not '{}'", j["problem"].dump(), P.name()));
  if (j["scenario_set"] != "test") fail("rows on another scenario set than the test set");
  if (j["scenarios"] != P.test_scenarios().size())
    fail(fmt::format("{} scenarios, this run has {}", j["scenarios"].dump(), P.test_scenarios().size()));
  if (j.contains("scenarios_crc32")) {
    if (j["scenarios_crc32"] != scenarios_crc32(P, "test"))
      fail("other test scenarios (their checksum differs: another seed or start distribution?)");
  } else {
    fmt::print(stderr, "warning: --include {}: no scenarios_crc32, the scenarios are checked by count only\n", file);
  }
}

}  // namespace

std::vector<EvalSummary> read_included_rows(const ComparePlan& plan, const ImportEntry& entry) {
  const auto file = entry.results.string();
  const auto j = nlohmann::json::parse(read_file(entry.results), nullptr, false);
  if (j.is_discarded()) throw Error(fmt::format("--include {}: not JSON", file));
  check_header(plan, j, file);
  const auto csv_file = entry.results.parent_path() / "scenarios.csv";
  std::istringstream csv(read_file(csv_file));
  std::string line;
  std::getline(csv, line);
  const auto header = split_csv_line(line);
  const auto figures = figure_names(*plan.problem);
  std::vector<std::size_t> column;  // our figure f is their column column[f]
  for (const auto& f : figures) {
    const auto it = std::find(header.begin(), header.end(), f);
    if (it == header.end()) throw Error(fmt::format("--include {}: no column '{}'", csv_file.string(), f));
    column.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  const std::set<std::string> wanted(entry.rows.begin(), entry.rows.end());
  std::vector<std::string> order;
  std::map<std::string, EvalSummary> rows;
  const std::size_t n = plan.problem->test_scenarios().size();
  for (int line_no = 2; std::getline(csv, line); ++line_no) {
    if (line.empty()) continue;
    const auto cells = split_csv_line(line);
    const auto where = fmt::format("{}:{}", csv_file.string(), line_no);
    if (cells.size() != header.size())
      throw Error(fmt::format("{}: {} cells, the header has {}", where, cells.size(), header.size()));
    const auto& name = cells[0];
    if (!wanted.empty() && !wanted.count(name)) continue;
    auto& r = rows[name];
    if (r.controller.empty()) {
      r.controller = name;
      r.figure_names = figures;
      r.scenarios.resize(n);
      order.push_back(name);
    }
    std::size_t sc = 0;
    try {
      sc = std::stoul(cells[1]);
      if (sc >= n || !r.scenarios[sc].values.empty()) throw Error("");
      for (auto c : column) r.scenarios[sc].values.push_back(std::stod(cells[c]));
    } catch (const std::exception&) {
      throw Error(fmt::format("{}: not a new scenario index below {} with numeric figures: {}", where, n, line));
    }
  }
  for (const auto& w : entry.rows)
    if (!rows.count(w)) throw Error(fmt::format("--include {}: no row '{}' in {}", file, w, csv_file.string()));
  std::vector<EvalSummary> out;
  for (const auto& name : order) {
    auto& r = rows[name];
    for (std::size_t i = 0; i < n; ++i)
      if (r.scenarios[i].values.empty())
        throw Error(fmt::format("--include {}: row '{}' lacks scenario {}", csv_file.string(), name, i));
    std::vector<double> col(n);
    for (std::size_t f = 0; f < figures.size(); ++f) {
      for (std::size_t i = 0; i < n; ++i) col[i] = r.scenarios[i].values[f];
      r.aggregates.push_back(aggregate(col));
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace mdp::app
