// The page of a tuning's parameter file (`mdp tune --out FILE.yaml`): the chosen setting and, for a
// learner's successive halving (--solver), every rung's scores, the chosen setting's line drawn
// bold; for a controller, its parameters against the declared ones. It reads FILE.yaml and what
// tune writes beside it (FILE.cost.json, FILE.parameters.json, FILE.run.json) only.
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mdp/error.hpp"
#include "mdp/io.hpp"
#include "report_html.hpp"

namespace mdp::app {
namespace {

using html::escape;
using html::num;
using nlohmann::json;

std::filesystem::path beside(const std::filesystem::path& file, const std::string& suffix) {
  return std::filesystem::path(file).replace_extension(suffix);
}

std::string header_comments(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string l; std::getline(in, l);)
    if (l.rfind('#', 0) == 0) out += escape(l.substr(std::min(l.size(), l.find_first_not_of("# ")))) + "<br>";
  return out.empty() ? "" : "<p>" + out + "</p>\n";
}

std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.as<std::string>();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

/// Successive halving: the trials as report.js's data and a table of settings by rung.
std::string learner_sections(const YAML::Node& y, const std::string& text, json& data) {
  std::smatch m;
  const std::regex best_re("Best: setting ([0-9]+)");
  data["best"] = std::regex_search(text, m, best_re) ? std::stoi(m[1]) : -1;
  data["trials"] = json::array();
  std::map<int, std::map<long, std::string>> by_setting;
  std::set<long> rungs;
  for (const auto& t : y["trials"]) {
    const auto score = t["score"].as<std::string>();
    const int s = t["setting"].as<int>();
    const long e = t["episodes"].as<long>();
    json trial{{"rung", t["rung"].as<int>()}, {"episodes", e}, {"setting", s}, {"score", nullptr}};
    if (score != "diverged") trial["score"] = std::stod(score);
    data["trials"].push_back(trial);
    by_setting[s][e] = score == "diverged" ? "diverged" : num(std::stod(score), 5);
    rungs.insert(e);
  }
  std::string out =
      "<h2 id=\"rungs\">Rungs</h2>\n<p>Each setting's score at each rung (training episodes); the chosen "
      "setting is drawn bold.</p>\n";
  if (html::have_charts()) out += "<div class=\"chart-box\"><canvas id=\"tune-chart\"></canvas></div>\n";
  out += "<div class=\"scroll\"><table id=\"tune-table\" class=\"sortable\"><thead><tr><th>setting</th>";
  for (long e : rungs) out += fmt::format("<th>{} episodes</th>", e);
  out += "<th data-type=\"text\">values</th></tr></thead><tbody>\n";
  const auto settings = y["settings"];
  for (const auto& [s, scores] : by_setting) {
    out += fmt::format("<tr{}><td data-v=\"{}\">{}{}</td>", s == data["best"].get<int>() ? " class=\"objective\"" : "",
                       s, s, s == data["best"].get<int>() ? " (chosen)" : "");
    for (long e : rungs) {
      const auto it = scores.find(e);
      out += it == scores.end() ? "<td data-v=\"\"></td>"
                                : fmt::format("<td data-v=\"{}\">{}</td>", it->second == "diverged" ? "" : it->second,
                                              escape(it->second));
    }
    out += fmt::format("<td>{}</td></tr>\n",
                       settings && static_cast<std::size_t>(s) < settings.size() ? escape(text_of(settings[s])) : "");
  }
  return out + "</tbody></table></div>\n";
}

/// The chosen values against `declared`: {name: [declared value, range]} as text.
std::string chosen_table(const YAML::Node& chosen,
                         const std::map<std::string, std::pair<std::string, std::string>>& declared,
                         const std::string& prefix) {
  std::string out =
      "<table "
      "class=\"params\"><thead><tr><th>parameter</th><th>declared</th><th>chosen</th><th>range</th></tr></"
      "thead><tbody>\n";
  for (const auto& kv : chosen) {
    const auto name = kv.first.as<std::string>();
    const auto it = declared.find(name);
    out += fmt::format("<tr><td>{}{}</td><td>{}</td><td><b>{}</b></td><td>{}</td></tr>\n", prefix, escape(name),
                       it == declared.end() ? "—" : escape(it->second.first), escape(text_of(kv.second)),
                       it == declared.end() ? "—" : escape(it->second.second));
  }
  return out + "</tbody></table>\n";
}

/// A controller's declared parameters from FILE.parameters.json (written by mdp tune beside FILE).
std::map<std::string, std::pair<std::string, std::string>> declared_parameters(const std::filesystem::path& file,
                                                                               const std::string& controller) {
  std::map<std::string, std::pair<std::string, std::string>> out;
  if (!std::filesystem::exists(file)) return out;
  const auto j = json::parse(read_file(file), nullptr, false);
  if (!j.is_object()) return out;
  for (const auto& p : j.value(controller, json::array()))
    out[p.value("name", std::string())] = {
        num(p.value("value", std::nan("")), 6),
        fmt::format("[{}, {}]", num(p.value("min", std::nan("")), 6), num(p.value("max", std::nan("")), 6))};
  return out;
}

}  // namespace

std::string tune_page(const std::filesystem::path& file) {
  const auto text = read_file(file);
  YAML::Node y;
  try {
    y = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}:{}: {}", file.string(), e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  const bool learner = y.IsMap() && y["solver"] && y["trials"];
  if (!learner && !(y.IsMap() && y["controller"] && y["parameters"]))
    throw Error(
        fmt::format("{}: neither a controller's tuned parameters (controller, parameters) nor a learner's "
                    "search (solver, trials): not written by mdp tune",
                    file.string()));
  html::Page page;
  page.kind = "tune";
  page.title = fmt::format("{} — mdp tune", learner ? "solver.tune" : y["controller"].as<std::string>());
  page.sections = {{"chosen", "chosen"}, {"rungs", "rungs"}, {"run", "run"}};
  if (!learner) page.sections.erase(page.sections.begin() + 1);
  page.body = "<h2 id=\"chosen\">Chosen setting</h2>\n" + header_comments(text);
  page.data = json::object();
  if (learner) {
    std::map<std::string, std::pair<std::string, std::string>> own;  // setting 0: the file's own
    if (y["settings"] && y["settings"].size())
      for (const auto& kv : y["settings"][0]) own[kv.first.as<std::string>()] = {text_of(kv.second), "solver.tune"};
    page.body += chosen_table(y["solver"], own, "solver.") + learner_sections(y, text, page.data);
    if (const auto c = beside(file, ".cost.json"); std::filesystem::exists(c))
      page.body += fmt::format("<p>Cost ({}): <code>{}</code></p>\n", escape(c.filename().string()),
                               escape(json::parse(read_file(c), nullptr, false).dump()));
  } else {
    const auto controller = y["controller"].as<std::string>();
    page.body += chosen_table(y["parameters"], declared_parameters(beside(file, ".parameters.json"), controller), "");
  }
  page.body += "<h2 id=\"run\">Run</h2>\n" + html::run_section(beside(file, ".run.json"));
  return html::render(page);
}

}  // namespace mdp::app
