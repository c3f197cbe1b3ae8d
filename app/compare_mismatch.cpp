// `mdp compare --mismatch`: every row again on perturbed plants. Per level, the tables of the
// nominal run (OUT/mismatch/LEVEL/); then the summary over levels: mismatch.md, mismatch.json and
// plots/mismatch.{png,svg}, each family's score against the level.
#include <algorithm>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "compare_stages.hpp"
#include "mdp/io.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace mdp::app {
namespace {

std::string level_name(double level) { return fmt::format("{}", level); }

/// The rows the summary follows across levels, chosen on the nominal model: each learner's mean
/// row and each family's best tuned row (its best untuned one where it has no tuning).
std::vector<std::string> followed_rows(const ComparePlan& plan, const CompareResults& nominal) {
  std::vector<std::string> rows;
  for (std::size_t i = 0; i < nominal.rows.size(); ++i)
    if (nominal.info[i].kind == RowKind::learned_mean) rows.push_back(nominal.rows[i].controller);
  for (const auto& f : family_bests(plan, nominal)) {
    const auto* r = f.tuned ? f.tuned : f.untuned;
    if (r) rows.push_back(r->controller);
  }
  const auto model_predictive = [&](std::size_t i) {
    const auto kind = nominal.info[i].kind;
    if (kind != RowKind::controller && kind != RowKind::tuned && kind != RowKind::parity) return false;
    const auto& name = nominal.rows[i].controller;
    return plan.problem->controller_traits(name.substr(0, name.find('@'))).model_predictive;
  };
  for (std::size_t i = 0; i < nominal.rows.size(); ++i)  // a model-predictive row and its tuning, both
    if (model_predictive(i) && std::find(rows.begin(), rows.end(), nominal.rows[i].controller) == rows.end())
      rows.push_back(nominal.rows[i].controller);
  return rows;
}

struct LevelScores {
  double level = 0;
  std::map<std::string, stats::Interval> score;  ///< row -> normalised score (or rank_by) interval
};

LevelScores scores_of(const CompareResults& res, const CompareStatistics& st, double level) {
  LevelScores s;
  s.level = level;
  for (std::size_t i = 0; i < res.rows.size(); ++i) s.score[res.rows[i].controller] = st.rows[i].mean;
  return s;
}

std::string summary_md(const ComparePlan& plan, const std::vector<std::string>& rows,
                       const std::vector<LevelScores>& levels, const std::string& figure) {
  const auto& P = *plan.problem;
  std::string md = fmt::format("# {} — {} under plant mismatch\n\n", P.name(), figure);
  md += fmt::format(
      "Each test scenario runs on its own plant: the `plant_variation` keys ({}) {}, drawn from the scenario's seed. "
      "Controllers keep the nominal model (an MPC plans on it, learners and tunings were trained on it); the oracle "
      "is re-solved on each plant, so the score stays relative to the best achievable on that plant. Mean and 95 % "
      "bootstrap interval over the test scenarios (and seeds).\n\n",
      [&] {
        std::string k;
        for (const auto& v : P.plant_variation()) k += (k.empty() ? "" : ", ") + v.key;
        return k;
      }(),
      drawn_from_fit(P.plant_variation())
          ? "drawn from the fit's multivariate normal (fit.json: estimates and covariance), its standard deviations "
            "times the level"
          : "scaled by relative factors within ±level");
  std::string head = "| row |", rule = "|---|";
  for (const auto& l : levels)
    head += l.level == 0 && &l == &levels.front()
                ? " nominal |"
                : fmt::format(" {} |", plant_level_text(P.plant_variation(), l.level)),
        rule += "---|";
  md += head + "\n" + rule + "\n";
  for (const auto& r : rows) {
    md += fmt::format("| {} |", r);
    for (const auto& l : levels) {
      const auto it = l.score.find(r);
      md += it == l.score.end()
                ? " – |"
                : fmt::format(" {:.3f} [{:.3f}, {:.3f}] |", it->second.estimate, it->second.lo, it->second.hi);
    }
    md += "\n";
  }
  return md;
}

void summary_plot(const ComparePlan& plan, const std::vector<std::string>& rows, const std::vector<LevelScores>& levels,
                  const std::string& figure) {
  const auto plots = plan.options.out / "plots";
  std::filesystem::create_directories(plots);
  std::string dat = "# level";
  for (const auto& r : rows) dat += fmt::format(" {0} {0}_lo {0}_hi", r);
  dat += "\n";
  const bool fit = drawn_from_fit(plan.problem->plant_variation());
  const double unit = fit ? 1.0 : 100.0;  // a fit's levels are standard deviations, the others ± %
  for (const auto& l : levels) {
    dat += fmt::format("{}", unit * l.level);
    for (const auto& r : rows) {
      const auto& i = l.score.at(r);
      dat += fmt::format(" {} {} {}", i.estimate, i.lo, i.hi);
    }
    dat += "\n";
  }
  write_atomic(plots / "mismatch.dat", dat);
  std::string body = fmt::format(
      "set title {} noenhanced\nset xlabel '{}'\nset ylabel {} noenhanced\nset key outside right\n"
      "set grid\n"
      "set xtics ({})\nplot ",
      gp_quote(plan.problem->name() + ": each family's score on perturbed plants"),
      fit ? "plants drawn from the fit (standard deviations)" : "plant mismatch (± %)", gp_quote(figure), [&] {
        std::string t;
        for (const auto& l : levels) t += fmt::format("{}{:g}", t.empty() ? "" : ", ", unit * l.level);
        return t;
      }());
  for (std::size_t k = 0; k < rows.size(); ++k)
    body += fmt::format("{}'mismatch.dat' using 1:{}:{}:{} with yerrorlines lw 2 dt {} title {} noenhanced",
                        k ? ", " : "", 2 + 3 * k, 3 + 3 * k, 4 + 3 * k, 1 + k / 8, gp_quote(rows[k]));  // (8 colours)
  render_plot(plots, "mismatch", body + "\n", 1100, 640);
}

}  // namespace

void write_mismatch(const ComparePlan& plan, const RunOutputs& run, const std::vector<CompareResults>& results,
                    const CompareStatistics& nominal_statistics) {
  if (plan.plants.size() < 2) return;
  const auto rows = followed_rows(plan, results.front());
  std::vector<LevelScores> levels{scores_of(results.front(), nominal_statistics, 0)};
  nlohmann::json j;
  j["figure"] = nominal_statistics.figure;
  for (std::size_t k = 1; k < plan.plants.size(); ++k) {
    const double level = *plan.plants[k].mismatch;
    ComparePlan at = plan;  // the same reports, written for this level
    at.options.out = plan.options.out / "mismatch" / level_name(level);
    at.plant_level = level;
    at.bench.clear();
    at.imports.clear();
    std::filesystem::create_directories(at.options.out);
    const auto st = compute_statistics(at, results[k]);
    write_tables(at, run, results[k], st);
    levels.push_back(scores_of(results[k], st, level));
  }
  for (const auto& l : levels) {
    nlohmann::json row;
    row["mismatch"] = l.level;
    for (const auto& r : rows) row["rows"][r] = interval_json(l.score.at(r));
    j["levels"].push_back(row);
  }
  write_json((plan.options.out / "mismatch.json").string(), j);
  write_atomic(plan.options.out / "mismatch.md", summary_md(plan, rows, levels, nominal_statistics.figure));
  summary_plot(plan, rows, levels, nominal_statistics.figure);
}

}  // namespace mdp::app
