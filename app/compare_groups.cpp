#include "compare_groups.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

namespace mdp::app {
namespace {

/// Row `r`'s figure `f` over the scenarios `in`.
Aggregate over(const EvalSummary& r, std::size_t f, const std::vector<std::size_t>& in) {
  std::vector<double> v;
  v.reserve(in.size());
  for (auto i : in) v.push_back(r.scenarios[i].values[f]);
  return aggregate(v);
}

/// The objective, then the table's KPI columns (as the results table shows them).
std::vector<ReportFigure> columns_of(const Problem& p) {
  std::vector<ReportFigure> out{{p.objective().figure, p.objective().figure, 1.0, false}};
  for (const auto& c : p.report().table)
    if (c.figure != p.objective().figure) out.push_back(c);
  return out;
}

/// The rows ordered as the results table orders them (worst first by the objective), on the bin's scenarios.
std::vector<const EvalSummary*> worst_first(const Problem& p, const std::vector<EvalSummary>& rows,
                                            const std::vector<std::size_t>& in) {
  const auto& o = p.objective();
  std::vector<std::pair<double, const EvalSummary*>> keyed;
  for (const auto& r : rows) keyed.emplace_back(o.score(over(r, r.index(o.figure), in).mean), &r);
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<const EvalSummary*> out;
  for (const auto& k : keyed) out.push_back(k.second);
  return out;
}

std::string range_text(const ScenarioGroups::Bin& b) { return fmt::format("[{:g}, {:g})", b.low, b.high); }

}  // namespace

std::vector<std::vector<std::size_t>> scenarios_per_group(const Problem& p, const ScenarioGroups& g) {
  std::vector<std::vector<std::size_t>> out(g.bins.size());
  const auto& test = p.test_scenarios();
  for (std::size_t i = 0; i < test.size(); ++i) {
    const auto b = g.bin_of(test[i][g.index]);
    if (b < out.size()) out[b].push_back(i);
  }
  return out;
}

nlohmann::json groups_json(const Problem& p, const std::vector<EvalSummary>& rows) {
  const auto& g = p.report().groups;
  if (!g) return nullptr;
  const auto in = scenarios_per_group(p, *g);
  std::size_t grouped = 0;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t b = 0; b < g->bins.size(); ++b) {
    grouped += in[b].size();
    nlohmann::json per_row = nlohmann::json::object();
    for (const auto& r : rows) {
      auto& figures = per_row[r.controller] = nlohmann::json::object();
      if (in[b].empty()) continue;
      for (std::size_t f = 0; f < r.figure_names.size(); ++f) {
        const auto a = over(r, f, in[b]);
        figures[r.figure_names[f]] = {{"mean", a.mean}, {"ci95", a.ci95}, {"std", a.stddev}};
      }
    }
    list.push_back({{"name", g->bins[b].name},
                    {"range", {g->bins[b].low, g->bins[b].high}},
                    {"count", in[b].size()},
                    {"scenarios", in[b]},
                    {"rows", std::move(per_row)}});
  }
  return {{"by", g->by}, {"outside", p.test_scenarios().size() - grouped}, {"groups", std::move(list)}};
}

std::string groups_md(const Problem& p, const std::vector<EvalSummary>& rows) {
  const auto& g = p.report().groups;
  if (!g || rows.empty()) return "";
  const auto in = scenarios_per_group(p, *g);
  const auto columns = columns_of(p);
  std::string md = fmt::format(
      "\n## Per group of {}\n\nThe test scenarios binned by their {} (a bin holds [low, high); the highest "
      "includes its high end); mean ± 95 % confidence interval over the bin's scenarios.",
      g->by, g->by);
  std::size_t grouped = 0;
  for (const auto& s : in) grouped += s.size();
  if (grouped < p.test_scenarios().size())
    md += fmt::format(" {} scenarios lie outside every bin.", p.test_scenarios().size() - grouped);
  md += "\n";
  for (std::size_t b = 0; b < g->bins.size(); ++b) {
    md += fmt::format("\n### {}: {} in {} ({} scenarios)\n\n", g->bins[b].name, g->by, range_text(g->bins[b]),
                      in[b].size());
    if (in[b].empty()) continue;
    std::string head = "| agent |", rule = "|---|";
    for (const auto& c : columns) head += fmt::format(" {} |", c.label), rule += "---|";
    md += head + "\n" + rule + "\n";
    for (const auto* r : worst_first(p, rows, in[b])) {
      md += fmt::format("| {} |", r->controller);
      for (const auto& c : columns) {
        const auto a = over(*r, r->index(c.figure), in[b]);
        md += c.total ? fmt::format(" {:.4g} |", a.mean * c.scale * static_cast<double>(in[b].size()))
                      : fmt::format(" {:.3g} ± {:.2g} |", a.mean * c.scale, a.ci95 * c.scale);
      }
      md += "\n";
    }
  }
  return md;
}

}  // namespace mdp::app
