// Two sections of the compare page: the per-scenario view of two rows (its data for report.js) and
// each tuned row's chosen parameters against the declared ones, with what the tuning cost.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mdp/io.hpp"
#include "mdp/objective.hpp"
#include "numeric_csv.hpp"
#include "report_html.hpp"

namespace mdp::app {

using html::escape;
using html::num;
using nlohmann::json;

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

/// A per-scenario value for the page: 7 significant digits, beyond what it shows (the file's
/// shortest round-trip forms often carry 17, which would double the page's weight).
double for_page(const std::string& cell) { return std::stod(fmt::format("{:.7g}", std::stod(cell))); }

/// scenarios.csv as {figure: [[value per scenario] per results row]} (null where a row is missing).
json scenario_values(const std::filesystem::path& file, const json& rows, std::vector<std::string>& figures) {
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  const auto head = split_csv_line(line);
  figures.assign(head.begin() + std::min<std::ptrdiff_t>(2, static_cast<std::ptrdiff_t>(head.size())), head.end());
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < rows.size(); ++i) index.emplace(rows[i]["name"].get<std::string>(), i);
  std::vector<std::vector<std::vector<double>>> v(figures.size(), std::vector<std::vector<double>>(rows.size()));
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    const auto it = cells.size() == head.size() ? index.find(cells[0]) : index.end();
    if (it == index.end()) continue;
    for (std::size_t f = 0; f < figures.size(); ++f) v[f][it->second].push_back(for_page(cells[f + 2]));
  }
  json out = json::object();
  for (std::size_t f = 0; f < figures.size(); ++f) out[figures[f]] = v[f];
  return out;
}

/// test_scenarios.csv's start variables that differ between scenarios: {names, values[var][scenario]}.
json varying_starts(const std::filesystem::path& file) {
  json out = {{"names", json::array()}, {"values", json::array()}};
  if (!std::filesystem::exists(file)) return out;
  const auto csv = read_numeric_csv(file);
  for (std::size_t c = 1; c < csv.header.size(); ++c) {
    std::vector<double> col;
    for (const auto& r : csv.rows) col.push_back(r[c]);
    if (std::adjacent_find(col.begin(), col.end(), std::not_equal_to<>()) == col.end()) continue;
    out["names"].push_back(csv.header[c]);
    out["values"].push_back(col);
  }
  return out;
}

/// The rows the view starts with: the first row, and the best controller or tuned row by rank_by.
std::pair<std::size_t, std::size_t> default_pair(const json& rows, const std::string& rank_by) {
  std::size_t b = rows.size() > 1 ? 1 : 0;
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto kind = rows[i].value("kind", std::string());
    const double v = rows[i].value(rank_by, -std::numeric_limits<double>::infinity());
    if ((kind == "tuned" || kind == "controller" || kind == "parity") && v > best) best = v, b = i;
  }
  return {0, b};
}

std::string options(const std::vector<std::string>& labels, std::size_t selected) {
  std::string out;
  for (std::size_t i = 0; i < labels.size(); ++i)
    out += fmt::format("<option value=\"{}\"{}>{}</option>", i, i == selected ? " selected" : "", escape(labels[i]));
  return out;
}

}  // namespace

std::string per_scenario_section(const std::filesystem::path& dir, const json& res, json& data) {
  std::string out = "<h2 id=\"per-scenario\">Per scenario</h2>\n";
  const auto& rows = res["controllers"];
  const auto rank_by = res.value("rank_by", std::string(kMeanReward));
  if (!std::filesystem::exists(dir / "scenarios.csv")) return out + "<p class=\"note\">No scenarios.csv.</p>\n";
  std::vector<std::string> figures;
  data["rows"] = json::array();
  for (const auto& r : rows) data["rows"].push_back({{"name", r["name"]}, {"kind", r.value("kind", std::string())}});
  data["rank_by"] = rank_by;
  data["scenario_values"] = scenario_values(dir / "scenarios.csv", rows, figures);
  data["starts"] = varying_starts(dir / "test_scenarios.csv");
  std::vector<std::string> names;
  for (const auto& r : rows) names.push_back(r["name"].get<std::string>());
  const auto [a, b] = default_pair(rows, rank_by);
  const auto f = static_cast<std::size_t>(std::find(figures.begin(), figures.end(), rank_by) - figures.begin());
  std::string fig_options;
  for (std::size_t i = 0; i < figures.size(); ++i)
    fig_options += fmt::format("<option value=\"{0}\"{1}>{0}</option>", escape(figures[i]), i == f ? " selected" : "");
  std::string x_options = "<option value=\"\" selected>sorted differences</option>";
  for (std::size_t i = 0; i < data["starts"]["names"].size(); ++i)
    x_options +=
        fmt::format("<option value=\"{}\">start {}</option>", i, escape(data["starts"]["names"][i].get<std::string>()));
  out += fmt::format(
      "<p>Row A minus row B on every test scenario: where one beats the other.{}</p>\n<p class=\"controls\">"
      "<label>A <select id=\"pick-a\">{}</select></label><label>B <select id=\"pick-b\">{}</select></label>"
      "<label>figure <select id=\"pick-figure\">{}</select></label><label>against <select id=\"pick-x\">{}</select>"
      "</label></p>\n<p id=\"diff-summary\"></p>\n{}<details><summary>every scenario's difference</summary>"
      "<table id=\"diff-table\"><thead><tr></tr></thead><tbody></tbody></table></details>\n",
      std::filesystem::exists(dir / "test_scenarios.csv") ? ""
                                                          : " (No test_scenarios.csv: a run from before it was "
                                                            "written; the differences only sorted.)",
      options(names, a), options(names, b), fig_options, x_options,
      html::have_charts() ? "<div class=\"chart-box\"><canvas id=\"diff-chart\"></canvas></div>\n" : "");
  return out;
}

namespace {

/// The parameter file of a tuned row (NAME@tuned: tuned/NAME.yaml; NAME@parity: parity/NAME.yaml).
std::filesystem::path tuned_file(const std::filesystem::path& dir, const std::string& row) {
  const auto at = row.rfind('@');
  if (at == std::string::npos) return {};
  const auto folder = row.substr(at + 1) == "parity" ? "parity" : "tuned";
  return dir / folder / (row.substr(0, at) + ".yaml");
}

std::string scalar(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "—";
  if (n.IsScalar()) {
    try {
      return num(n.as<double>(), 6);
    } catch (const YAML::Exception&) {
      return escape(n.as<std::string>());
    }
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  return escape(e.c_str());
}

std::string comments_of(const std::filesystem::path& file) {
  std::istringstream in(read_file(file));
  std::string out;
  for (std::string l; std::getline(in, l);)
    if (l.rfind('#', 0) == 0) out += escape(l.substr(l.find_first_not_of("# "))) + "<br>";
  return out.empty() ? "" : "<p class=\"note\">" + out + "</p>";
}

/// Parameters chosen against the declared ones (a controller's file) or against the file's own
/// setting 0 (a learner's: `solver:` and its `settings`).
std::string parameter_table(const std::filesystem::path& file, const json& declared) {
  const auto y = YAML::LoadFile(file.string());
  std::string out =
      "<table "
      "class=\"params\"><thead><tr><th>parameter</th><th>declared</th><th>tuned</th><th>range</th></tr></"
      "thead><tbody>\n";
  if (y["parameters"]) {
    for (const auto& kv : y["parameters"]) {
      const auto name = kv.first.as<std::string>();
      std::string def = "—", range = "—";
      for (const auto& p : declared)
        if (p.value("name", std::string()) == name) {
          def = num(p["value"].get<double>(), 6);
          range = fmt::format("[{}, {}]", num(p["min"].get<double>(), 6), num(p["max"].get<double>(), 6));
        }
      out += fmt::format("<tr><td>{}</td><td>{}</td><td><b>{}</b></td><td>{}</td></tr>\n", escape(name), def,
                         scalar(kv.second), range);
    }
  } else if (y["solver"]) {
    const auto own = y["settings"] && y["settings"].size() ? y["settings"][0] : YAML::Node();
    for (const auto& kv : y["solver"]) {
      const auto name = kv.first.as<std::string>();
      out += fmt::format("<tr><td>solver.{}</td><td>{}</td><td><b>{}</b></td><td>solver.tune</td></tr>\n", escape(name),
                         own ? scalar(own[name]) : "—", scalar(kv.second));
    }
  }
  return out + "</tbody></table>\n";
}

std::string cost_text(const json& res, const std::string& row) {
  std::string out;
  if (res.contains("tuning_cost") && res["tuning_cost"].contains(row)) {
    const auto& c = res["tuning_cost"][row];
    out += escape(c.value("method", std::string()));
    if (c.contains("env_steps")) out += fmt::format("; {} environment steps", num(c["env_steps"].get<double>(), 6));
    if (c.contains("trainings")) out += fmt::format("; {} trainings", c["trainings"].dump());
  }
  const auto t = json::json_pointer("/timing_seconds/tuning_cost/" + row);
  if (res.contains(t)) {
    const auto& c = res[t];
    out += fmt::format("; {} s CPU, {} s wall", num(c.value("cpu_seconds", std::nan("")), 4),
                       num(c.value("wall_seconds", std::nan("")), 4));
  }
  return out;
}

}  // namespace

std::string tuning_section(const std::filesystem::path& dir, const json& res) {
  std::string out =
      "<h2 id=\"tuning\">Tuning</h2>\n<p>Each tuned row's parameters against the declared ones (on the training "
      "scenarios only), and what its search cost.</p>\n";
  json declared = json::object();
  if (std::filesystem::exists(dir / "parameters.json"))
    declared = json::parse(read_file(dir / "parameters.json"), nullptr, false);
  std::string items;
  for (const auto& r : res["controllers"]) {
    const auto kind = r.value("kind", std::string()), name = r["name"].get<std::string>();
    const bool tuned_learner = kind == "learned_mean" && name.size() > 6 && name.ends_with("@tuned");
    if (kind != "tuned" && kind != "parity" && !tuned_learner) continue;
    const auto file = tuned_file(dir, name);
    const auto controller = name.substr(0, name.rfind('@'));
    items += fmt::format("<div class=\"tuned\"><h3>{}</h3><p>{}</p>\n", escape(name), cost_text(res, name));
    if (!std::filesystem::exists(file)) {
      items +=
          fmt::format("<p class=\"note\">No {}.</p></div>\n", escape(std::filesystem::relative(file, dir).string()));
      continue;
    }
    items += comments_of(file) +
             parameter_table(file, declared.is_object() ? declared.value(controller, json::array()) : json::array()) +
             "</div>\n";
  }
  if (items.empty()) return out + "<p class=\"note\">No tuned rows in this run.</p>\n";
  if (!declared.is_object() || declared.empty())
    out += "<p class=\"note\">No parameters.json: the declared values are not known for this run.</p>\n";
  return out + "<div class=\"plots\">\n" + items + "</div>\n";
}

}  // namespace mdp::app
