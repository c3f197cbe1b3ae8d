// The page of an `mdp compare` folder: the results table, the statistics, the per-scenario view of
// two rows, every plot, the tuned rows' parameters and costs, the resolved configuration and the
// run's record. It reads the folder's files only (results.json, scenarios.csv, test_scenarios.csv,
// parameters.json, tuned/ and parity/, plots/, run.json, resolved.yaml).
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/io.hpp"
#include "mdp/objective.hpp"
#include "report_html.hpp"

namespace mdp::app {
namespace {

using html::escape;
using html::heat_colour;
using html::num;
using html::read_json;
using nlohmann::json;

double number_or_nan(const json& j, const std::string& key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

/// A value for a data-v attribute: the shortest round-trip form, "" for unknown.
std::string data_v(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

std::string interval_cell(const json& i) {
  if (!i.is_object() || !i.contains("ci95")) return "<td data-v=\"\">—</td>";
  const double e = number_or_nan(i, "estimate");
  return fmt::format("<td data-v=\"{}\">{} <span class=\"ci\">[{}, {}]</span></td>", data_v(e), num(e),
                     num(i["ci95"][0].get<double>()), num(i["ci95"][1].get<double>()));
}

/// One group per kind, numbered in order of first appearance.
std::map<std::string, int> kind_groups(const json& rows) {
  std::map<std::string, int> g;
  for (const auto& r : rows) g.emplace(r.value("kind", std::string("row")), static_cast<int>(g.size()));
  return g;
}

std::string results_table(const json& res) {
  const auto& rows = res["controllers"];
  const auto rank_by = res.value("rank_by", std::string(kMeanReward));
  const bool score = !rows.empty() && rows[0].contains("normalised_score");
  std::string out = fmt::format(
      "<p>Mean <span class=\"ci\">± 95 % confidence half-width</span> over the {} test scenarios (learners: the "
      "per-scenario mean over seeds); the objective, <b>{}</b>, is highlighted (higher is better). A click on a "
      "heading "
      "sorts; a click on a row's name picks it for the <a href=\"#per-scenario\">per-scenario view</a>. "
      "<label><input type=\"checkbox\" id=\"group-by-kind\" checked> group rows by kind</label></p>\n"
      "<div class=\"scroll\"><table id=\"results-table\" class=\"sortable\" data-grouped=\"true\">\n<thead><tr>"
      "<th data-type=\"text\">row</th><th data-type=\"text\">kind</th>",
      res.value("scenarios", 0), escape(rank_by));
  for (const auto& f : res["figures"]) {
    const auto name = f["name"].get<std::string>(), unit = f.value("unit", std::string());
    out += fmt::format("<th{}>{}{}</th>", name == rank_by ? " class=\"objective\"" : "", escape(name),
                       unit.empty() ? "" : " (" + escape(unit) + ")");
  }
  if (score) out += "<th>normalised score</th>";
  out += "<th>IQM</th></tr></thead>\n<tbody>\n";
  const auto groups = kind_groups(rows);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const auto kind = r.value("kind", std::string("row"));
    out += fmt::format("<tr data-row=\"{}\" data-group=\"{}\" data-kind=\"{}\"><td>{}</td><td class=\"kind\">{}</td>",
                       i, groups.at(kind), escape(kind), escape(r["name"].get<std::string>()), escape(kind));
    for (const auto& f : res["figures"]) {
      const auto name = f["name"].get<std::string>();
      const double m = number_or_nan(r, name), ci = number_or_nan(r, name + "_ci95");
      out += fmt::format("<td{} data-v=\"{}\">{} <span class=\"ci\">± {}</span></td>",
                         name == rank_by ? " class=\"objective\"" : "", data_v(m), num(m), num(ci, 2));
    }
    if (score) {
      const double s = number_or_nan(r, "normalised_score");
      out += fmt::format("<td data-v=\"{}\">{}</td>", data_v(s), num(s));
    }
    out += interval_cell(r.value("iqm", json())) + "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

std::string interval_table(const json& res) {
  const auto& rows = res["controllers"];
  const bool gap = !rows.empty() && rows[0].contains("optimality_gap");
  std::string out =
      "<table id=\"statistics-table\" class=\"sortable\"><thead><tr><th data-type=\"text\">row</th><th>seeds</th>"
      "<th>mean</th><th>IQM</th><th>median</th>";
  out += gap ? "<th>optimality gap</th></tr></thead><tbody>\n" : "</tr></thead><tbody>\n";
  for (const auto& r : rows) {
    out += fmt::format("<tr><td>{}</td><td data-v=\"{}\">{}</td>", escape(r["name"].get<std::string>()),
                       r.value("statistics_seeds", 0), r.value("statistics_seeds", 0));
    out += interval_cell(r.value("mean_interval", json())) + interval_cell(r.value("iqm", json())) +
           interval_cell(r.value("median", json()));
    if (gap) out += interval_cell(r.value("optimality_gap", json()));
    out += "</tr>\n";
  }
  return out + "</tbody></table>\n";
}

/// P(row > column) for every pair of rows but the single seeds (their mean rows stand for them).
std::string improvement_heat_map(const json& res) {
  std::vector<const json*> rows;
  for (const auto& r : res["controllers"])
    if (r.value("kind", std::string()) != "learned" && r.contains("probability_of_improvement")) rows.push_back(&r);
  if (rows.empty()) return "<p class=\"note\">No probability of improvement in results.json.</p>\n";
  std::string out =
      "<div class=\"scroll\"><table class=\"heat\" id=\"improvement-heat-map\"><thead><tr><th>P(row &gt; column)</th>";
  for (const auto* c : rows) out += fmt::format("<th class=\"col\">{}</th>", escape((*c)["name"].get<std::string>()));
  out += "</tr></thead><tbody>\n";
  for (const auto* r : rows) {
    out += fmt::format("<tr><th>{}</th>", escape((*r)["name"].get<std::string>()));
    const auto& poi = (*r)["probability_of_improvement"];
    for (const auto* c : rows) {
      const auto cname = (*c)["name"].get<std::string>();
      if (!poi.contains(cname)) {
        out += "<td></td>";
        continue;
      }
      const auto& i = poi[cname];
      const double e = number_or_nan(i, "estimate");
      out += fmt::format("<td style=\"background:{}\" title=\"{} over {}: {} [{}, {}]\">{:.2f}</td>", heat_colour(e),
                         escape((*r)["name"].get<std::string>()), escape(cname), num(e),
                         num(i["ci95"][0].get<double>()), num(i["ci95"][1].get<double>()), e);
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

std::string duels_table(const json& res) {
  if (!res.contains("tuned_learner_against_tuned")) return "";
  const auto& d = res["tuned_learner_against_tuned"];
  std::string out = fmt::format(
      "<h3>{} against every tuned row</h3><p>The paired per-scenario difference of the {} ({}); it wins where the "
      "whole interval is above 0.</p>\n<table class=\"sortable\"><thead><tr><th data-type=\"text\">row</th>"
      "<th>difference</th><th data-type=\"text\">wins</th></tr></thead><tbody>\n",
      escape(d.value("row", std::string())), escape(d.value("figure", std::string())),
      escape(d.value("paired", std::string())));
  for (const auto& [name, v] : d["rows"].items())
    out += fmt::format("<tr><td>{}</td>{}<td>{}</td></tr>\n", escape(name), interval_cell(v["difference"]),
                       v.value("won", false) ? "yes" : "no");
  return out + "</tbody></table>\n";
}

std::string image_of(const std::filesystem::path& dir, const std::string& rel) {
  for (const auto* ext : {".svg", ".png"}) {
    const auto f = dir / (rel + ext);
    if (std::filesystem::exists(f))
      return fmt::format("<figure class=\"plots\"><img alt=\"{0}\" src=\"{1}\"><figcaption>{0}</figcaption></figure>\n",
                         escape(rel + ext),
                         html::data_uri(ext[1] == 's' ? "image/svg+xml" : "image/png", read_file(f)));
  }
  return "";
}

std::string statistics_section(const std::filesystem::path& dir, const json& res) {
  std::string out = "<h2 id=\"statistics\">Statistics</h2>\n";
  if (res.contains("bootstrap")) {
    const auto& b = res["bootstrap"];
    out += fmt::format(
        "<p>Of the {} over seeds × test scenarios: estimate [95 % bootstrap interval; {} resamples, seed "
        "{}, {}].</p>\n",
        escape(b.value("of", std::string())), b.value("resamples", 0), b.value("seed", 0),
        escape(b.value("scheme", std::string())));
  }
  out += interval_table(res) + duels_table(res);
  out +=
      "<h3>Probability of improvement</h3><p>P(row &gt; column), paired per scenario (ties count ½); hover a cell "
      "for its interval.</p>\n" +
      improvement_heat_map(res);
  out += "<h3>Performance profiles</h3>\n";
  const auto profiles = image_of(dir, "plots/profiles");
  return out + (profiles.empty() ? "<p class=\"note\">No plots/profiles (no oracle, so no normalised score).</p>\n"
                                 : profiles);
}

/// results.json's `groups` (the report spec's bins of the test scenarios): one sortable table per bin.
std::string groups_section(const json& res) {
  if (!res.contains("groups") || !res["groups"].is_object()) return "";
  const auto& g = res["groups"];
  const auto by = g.value("by", std::string());
  std::string out = fmt::format(
      "<h2 id=\"groups\">Per group of {0}</h2>\n<p>The test scenarios binned by their {0}; mean <span "
      "class=\"ci\">± 95 % confidence half-width</span> over the bin's scenarios.{1}</p>\n",
      escape(by),
      g.value("outside", 0) > 0 ? fmt::format(" {} scenarios lie outside every bin.", g.value("outside", 0))
                                : std::string());
  for (const auto& bin : g["groups"]) {
    out += fmt::format("<h3>{}: {} in [{}, {}) ({} scenarios)</h3>\n", escape(bin.value("name", std::string())),
                       escape(by), num(bin["range"][0].get<double>()), num(bin["range"][1].get<double>()),
                       bin.value("count", 0));
    if (bin.value("count", 0) == 0) continue;
    out += "<div class=\"scroll\"><table class=\"sortable\"><thead><tr><th data-type=\"text\">row</th>";
    for (const auto& f : res["figures"]) out += fmt::format("<th>{}</th>", escape(f["name"].get<std::string>()));
    out += "</tr></thead><tbody>\n";
    for (const auto& [row, figures] : bin["rows"].items()) {
      out += fmt::format("<tr><td>{}</td>", escape(row));
      for (const auto& f : res["figures"]) {
        const auto& a = figures.value(f["name"].get<std::string>(), json());
        const double m = number_or_nan(a, "mean"), ci = number_or_nan(a, "ci95");
        out += fmt::format("<td data-v=\"{}\">{} <span class=\"ci\">± {}</span></td>", data_v(m), num(m), num(ci, 2));
      }
      out += "</tr>\n";
    }
    out += "</tbody></table></div>\n";
  }
  return out;
}

}  // namespace

std::string compare_page(const std::filesystem::path& dir) {
  const auto res = read_json(dir / "results.json");
  if (!res.contains("controllers") || !res["controllers"].is_array() || !res.contains("figures"))
    throw Error(fmt::format("{}: no controllers or figures: not a compare's results", (dir / "results.json").string()));
  html::Page page;
  page.kind = "compare";
  page.title = fmt::format("{} — mdp compare", res.value("problem", std::string("problem")));
  page.sections = {{"results", "results"}, {"statistics", "statistics"}};
  if (res.contains("groups")) page.sections.push_back({"groups", "groups"});
  page.sections.insert(page.sections.end(), {{"per-scenario", "per scenario"},
                                             {"plots", "plots"},
                                             {"tuning", "tuning"},
                                             {"run", "run"},
                                             {"configuration", "configuration"}});
  page.body =
      "<h2 id=\"results\">Results</h2>\n" + results_table(res) + statistics_section(dir, res) + groups_section(res);
  page.body += per_scenario_section(dir, res, page.data);
  page.body += "<h2 id=\"plots\">Plots</h2>\n" + html::plot_figures(dir, {"plots/profiles.svg", "plots/profiles.png"});
  page.body += tuning_section(dir, res);
  page.body += "<h2 id=\"run\">Run</h2>\n" + html::run_section(dir / "run.json");
  for (const auto* f : {"table.md", "solvers.md", "mismatch.md"})
    if (std::filesystem::exists(dir / f)) page.body += html::file_block(dir, f, "the run's markdown");
  page.body += "<h2 id=\"configuration\">Resolved configuration</h2>\n" +
               html::file_block(dir, "resolved.yaml", "every key the run used, defaults included");
  return html::render(page);
}

}  // namespace mdp::app
