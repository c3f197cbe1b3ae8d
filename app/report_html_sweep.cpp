// The page of an `mdp sweep` folder: every point's figures (a sortable table), the grid as a heat
// map (two axes) and as lines (a figure against the first axis, one line per value of the others).
// It reads sweep.json, run.json and the folder's plots only.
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
using html::num;
using nlohmann::json;

double as_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

std::vector<std::string> figure_names(const json& points) {
  std::vector<std::string> out;
  for (const auto& p : points)
    if (p.contains("figures"))
      for (const auto& [n, v] : p["figures"].items())
        if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  return out;
}

std::string points_table(const json& sweep, const std::vector<std::string>& figures) {
  std::string out =
      "<div class=\"scroll\"><table id=\"sweep-table\" class=\"sortable\"><thead><tr><th data-type=\"text\">point</th>";
  for (const auto& a : sweep["grid"]) out += fmt::format("<th>{}</th>", escape(a["key"].get<std::string>()));
  out += "<th>seeds</th><th>diverged</th>";
  for (const auto& f : figures) out += fmt::format("<th>{}</th>", escape(f));
  out += "</tr></thead><tbody>\n";
  for (const auto& p : sweep["points"]) {
    out += fmt::format("<tr><td>{}</td>", escape(p.value("label", std::string())));
    for (const auto& a : sweep["grid"]) {
      const auto v = p["settings"].value(a["key"].get<std::string>(), std::string());
      out += fmt::format("<td data-v=\"{}\">{}</td>", std::isfinite(as_number(v)) ? v : "", escape(v));
    }
    out += fmt::format("<td data-v=\"{0}\">{0}</td><td data-v=\"{1}\">{1}</td>", p.value("seeds", 0),
                       p.value("diverged", 0));
    for (const auto& f : figures) {
      if (!p.contains("figures") || !p["figures"].contains(f)) {
        out += "<td data-v=\"\">diverged</td>";
        continue;
      }
      const auto& a = p["figures"][f];
      out += fmt::format("<td data-v=\"{}\">{} <span class=\"ci\">± {}</span></td>", a["mean"].get<double>(),
                         num(a["mean"].get<double>()), num(a["ci95"].get<double>(), 2));
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

/// A two-axis grid's figure as a table coloured from its lowest (white) to its highest (green) value.
std::string heat_map(const json& sweep, const std::string& figure) {
  const auto& g = sweep["grid"];
  if (g.size() != 2) return "";
  const auto k0 = g[0]["key"].get<std::string>(), k1 = g[1]["key"].get<std::string>();
  std::map<std::pair<std::string, std::string>, double> cell;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : sweep["points"])
    if (p.contains("figures") && p["figures"].contains(figure)) {
      const double v = p["figures"][figure]["mean"].get<double>();
      cell[{p["settings"].value(k0, std::string()), p["settings"].value(k1, std::string())}] = v;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  std::string out = fmt::format(
      "<h3>{} over the grid</h3><p>Mean over seeds; the greener, the higher.</p>\n"
      "<table class=\"heat\" id=\"sweep-heat-map\"><thead><tr><th>{} \\ {}</th>",
      escape(figure), escape(k0), escape(k1));
  for (const auto& v1 : g[1]["values"]) out += fmt::format("<th>{}</th>", escape(v1.get<std::string>()));
  out += "</tr></thead><tbody>\n";
  for (const auto& v0 : g[0]["values"]) {
    out += fmt::format("<tr><th>{}</th>", escape(v0.get<std::string>()));
    for (const auto& v1 : g[1]["values"]) {
      const auto it = cell.find({v0.get<std::string>(), v1.get<std::string>()});
      if (it == cell.end()) {
        out += "<td>diverged</td>";
        continue;
      }
      const double t = hi > lo ? (it->second - lo) / (hi - lo) : 0.5;
      out += fmt::format("<td style=\"background:rgb({0},{1},{0})\">{2}</td>", std::lround(255 - 150 * t),
                         std::lround(255 - 60 * t), num(it->second));
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table>\n";
}

/// report.js's lines: each point's settings as numbers and every figure's mean and ci95.
json sweep_data(const json& sweep, const std::vector<std::string>& figures) {
  json d;
  d["axes"] = json::array();
  for (const auto& a : sweep["grid"]) {
    std::vector<double> v;
    for (const auto& s : a["values"]) v.push_back(as_number(s.get<std::string>()));
    const bool numeric = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    const bool log = numeric && !v.empty() && *std::min_element(v.begin(), v.end()) > 0 &&
                     *std::max_element(v.begin(), v.end()) >= 100 * *std::min_element(v.begin(), v.end());
    if (numeric) d["axes"].push_back({{"key", a["key"]}, {"log", log}});
  }
  if (d["axes"].size() != sweep["grid"].size()) d["axes"] = json::array();  // (a text axis: the table only)
  d["points"] = json::array();
  for (const auto& p : sweep["points"]) {
    json q{{"setting", json::object()}};
    for (const auto& [k, v] : p["settings"].items()) q["setting"][k] = as_number(v.get<std::string>());
    for (const auto& f : figures)
      if (p.contains("figures") && p["figures"].contains(f)) {
        q[f] = p["figures"][f]["mean"];
        q[f + "_ci95"] = p["figures"][f]["ci95"];
      }
    d["points"].push_back(q);
  }
  return d;
}

}  // namespace

std::string sweep_page(const std::filesystem::path& dir) {
  const auto sweep = json::parse(read_file(dir / "sweep.json"), nullptr, false);
  if (!sweep.is_object() || !sweep.contains("grid") || !sweep.contains("points"))
    throw Error(fmt::format("{}: no grid or points: not a sweep's", (dir / "sweep.json").string()));
  const auto figures = figure_names(sweep["points"]);
  const auto main_figure = std::find(figures.begin(), figures.end(), kMeanReward) != figures.end()
                               ? std::string(kMeanReward)
                           : figures.empty() ? std::string()
                                             : figures.front();
  html::Page page;
  page.kind = "sweep";
  page.title = fmt::format("{} — mdp sweep",
                           std::filesystem::path(sweep.value("problem", std::string("problem"))).stem().string());
  page.sections = {{"grid", "grid"}, {"points", "points"}, {"plots", "plots"}, {"run", "run"}};
  page.data = sweep_data(sweep, figures);
  std::string pick;
  for (const auto& f : figures)
    pick += fmt::format("<option value=\"{0}\"{1}>{0}</option>", escape(f), f == main_figure ? " selected" : "");
  page.body = fmt::format("<h2 id=\"grid\">Grid</h2>\n<p>{} seeds per point; problem {}.</p>\n",
                          sweep.value("seeds", 0), escape(sweep.value("problem", std::string())));
  if (!page.data["axes"].empty() && html::have_charts())
    page.body += fmt::format(
        "<p class=\"controls\"><label>figure <select id=\"sweep-figure\">{}</select></label></p>\n"
        "<div class=\"chart-box\"><canvas id=\"sweep-chart\"></canvas></div>\n",
        pick);
  page.body += heat_map(sweep, main_figure);
  page.body += "<h2 id=\"points\">Points</h2>\n" + points_table(sweep, figures);
  page.body += "<h2 id=\"plots\">Plots</h2>\n" + html::plot_figures(dir);
  page.body += "<h2 id=\"run\">Run</h2>\n" + html::run_section(dir / "run.json");
  return html::render(page);
}

}  // namespace mdp::app
