// The page of an `mdp fit` folder: the estimates with their intervals and determined flags, the
// warnings, the correlation matrix as a heat map (|rho| > 0.95 marked), the errors per log and
// output, the cost history, the measured-against-fitted and residual plots, the validation and
// cross-validation results. It reads fit.json, run.json and plots/ only.
#include <cmath>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "report_html.hpp"

namespace mdp::app {
namespace {

using html::escape;
using html::num;
using nlohmann::json;

double number_or_nan(const json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

std::string interval_text(const json& i) {
  return i.is_array() && i.size() == 2
             ? fmt::format("[{}, {}]", num(number_or_nan(i[0]), 6), num(number_or_nan(i[1]), 6))
             : "—";
}

/// One table of parameters (the model's, or the logs' start states), one row per entry.
std::string parameters_table(const json& params, const std::string& id, bool with_log) {
  std::string out = fmt::format(
      "<div class=\"scroll\"><table id=\"{}\" class=\"sortable\"><thead><tr><th data-type=\"text\">key</th>{}"
      "<th>estimate</th><th data-type=\"text\">95 % (Gauss–Newton)</th><th data-type=\"text\">95 % (bootstrap)</th>"
      "<th>sd (its scale)</th><th data-type=\"text\">scale</th><th data-type=\"text\">bounds</th>"
      "<th data-type=\"text\">determined</th></tr></thead><tbody>\n",
      id, with_log ? "<th data-type=\"text\">log</th>" : "");
  for (const auto& p : params) {
    const bool det = p.value("determined", false), on_bound = p.value("at_bound", false);
    const double est = number_or_nan(p.value("estimate", json()));
    out += fmt::format("<tr{}><td>{}</td>", det ? "" : " class=\"undetermined\"", escape(p.value("key", "")));
    if (with_log) out += fmt::format("<td>{}</td>", escape(p.value("log", "")));
    out += fmt::format(
        "<td data-v=\"{}\">{}</td><td>{}</td><td>{}</td><td data-v=\"{}\">{}</td><td>{}</td><td>{}{}</td><td>{}</td>"
        "</tr>\n",
        est, num(est, 6), interval_text(p.value("ci95", json())), interval_text(p.value("ci95_bootstrap", json())),
        number_or_nan(p.value("sd", json())), num(number_or_nan(p.value("sd", json())), 3),
        escape(p.value("scale", "")), interval_text(p.value("bounds", json())),
        on_bound ? " (estimate on a bound)" : "", det ? "yes" : "<strong>no</strong>");
  }
  return out + "</tbody></table></div>\n";
}

/// The correlation matrix, coloured from −1 (blue) through 0 (white) to +1 (red); |rho| > 0.95 boxed.
std::string correlation_heat_map(const json& corr) {
  if (!corr.contains("keys") || !corr.contains("matrix")) return "<p class=\"note\">No correlation in fit.json.</p>\n";
  const auto& keys = corr["keys"];
  std::string out =
      "<div class=\"scroll\"><table class=\"heat\" id=\"fit-correlation\"><thead><tr><th>ρ (row, column)</th>";
  for (const auto& k : keys) out += fmt::format("<th class=\"col\">{}</th>", escape(k.get<std::string>()));
  out += "</tr></thead><tbody>\n";
  for (std::size_t a = 0; a < keys.size() && a < corr["matrix"].size(); ++a) {
    out += fmt::format("<tr><th>{}</th>", escape(keys[a].get<std::string>()));
    const auto& row = corr["matrix"][a];
    for (std::size_t b = 0; b < keys.size() && b < row.size(); ++b) {
      const double rho = number_or_nan(row[b]);
      const bool inseparable = a != b && std::fabs(rho) > 0.95;
      out += fmt::format("<td style=\"background:{}\"{} title=\"{} and {}: {}\">{}</td>",
                         html::heat_colour((rho + 1) / 2), inseparable ? " class=\"inseparable\"" : "",
                         escape(keys[a].get<std::string>()), escape(keys[b].get<std::string>()), num(rho, 3),
                         std::isfinite(rho) ? fmt::format("{:.2f}", rho) : "—");
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

std::string errors_table(const json& errors, const std::string& id) {
  std::string out = fmt::format(
      "<table id=\"{}\" class=\"sortable\"><thead><tr><th data-type=\"text\">log</th><th data-type=\"text\">output</th>"
      "<th>values</th><th>RMSE</th><th>max error</th></tr></thead><tbody>\n",
      id);
  for (const auto& e : errors) {
    const double rmse = number_or_nan(e.value("rmse", json())), mx = number_or_nan(e.value("max_error", json()));
    out += fmt::format(
        "<tr><td>{0}</td><td>{1}</td><td data-v=\"{2}\">{2}</td><td data-v=\"{3}\">{4}</td>"
        "<td data-v=\"{5}\">{6}</td></tr>\n",
        escape(e.value("log", "")), escape(e.value("output", "")), e.value("count", 0), rmse, num(rmse), mx, num(mx));
  }
  return out + "</tbody></table>\n";
}

std::string summary(const json& fit) {
  std::string out = "<table class=\"kv\" id=\"fit-summary\">\n";
  const auto row = [&](const char* key, const std::string& label) {
    if (fit.contains(key))
      out += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", label,
                         escape(fit[key].is_string() ? fit[key].get<std::string>() : fit[key].dump()));
  };
  row("problem", "problem");
  row("fitted", "fitted problem");
  row("cost", "cost (weighted sum of squares)");
  row("residuals", "values compared");
  row("residual_variance", "residual variance (≈ 1 when σ is right and the model fits)");
  row("evaluations", "evaluations");
  row("failed_evaluations", "failed evaluations");
  row("seconds", "seconds");
  row("status", "status");
  out += "</table>\n";
  if (fit.contains("logs") && fit["logs"].is_array()) {
    std::string logs;
    for (const auto& l : fit["logs"]) logs += (logs.empty() ? "" : ", ") + l.get<std::string>();
    out += fmt::format("<p>Logs: {}.</p>\n", escape(logs));
  }
  return out;
}

std::string bootstrap_note(const json& fit) {
  if (!fit.contains("bootstrap") || fit["bootstrap"].is_null())
    return "<p class=\"note\">No bootstrap (run with --bootstrap B for ci95_bootstrap).</p>\n";
  const auto& b = fit["bootstrap"];
  if (b["method"].is_null())
    return fmt::format("<p class=\"note\">No bootstrap: {}.</p>\n", escape(b.value("reason", "")));
  return fmt::format("<p>Bootstrap over {}: {} refits ({} failed), {}.</p>\n", escape(b.value("method", "")),
                     b.value("replicates", 0), b.value("failed", 0), escape(b.value("interval", "")));
}

std::string validation_sections(const json& fit) {
  std::string out = "<h2 id=\"validation\">Validation</h2>\n";
  if (fit.contains("validation")) {
    const auto& v = fit["validation"];
    out += "<h3>Held-out runs (the model at the estimates, their start states estimated)</h3>\n" +
           errors_table(v["errors"], "fit-validation");
  }
  if (fit.contains("cross_validation")) {
    out += "<h3>Cross-validation: each log left out, the fit on the others</h3>\n";
    for (const auto& fold : fit["cross_validation"]) {
      out += fmt::format("<h3>left out: {}</h3>\n", escape(fold.value("left_out", "")));
      out += errors_table(fold["errors"], "fit-fold");
      out += "<details><summary>the fold's estimates</summary>\n" +
             parameters_table(fold["parameters"], "fit-fold-parameters", false) + "</details>\n";
    }
  }
  if (!fit.contains("validation") && !fit.contains("cross_validation"))
    out += "<p class=\"note\">No validation (mdp fit --validate C.csv,… or --cross-validate).</p>\n";
  return out;
}

}  // namespace

std::string fit_page(const std::filesystem::path& dir) {
  const auto fit = html::read_json(dir / "fit.json");
  if (!fit.is_object() || !fit.contains("parameters") || !fit["parameters"].is_array())
    throw Error(fmt::format("{}: no parameters: not a fit's", (dir / "fit.json").string()));
  html::Page page;
  page.kind = "fit";
  page.title =
      fmt::format("{} — mdp fit", std::filesystem::path(fit.value("fitted", std::string("fit"))).stem().string());
  page.sections = {{"parameters", "parameters"}, {"correlation", "correlation"}, {"errors", "errors"}, {"cost", "cost"},
                   {"plots", "plots"},           {"validation", "validation"},   {"run", "run"}};
  page.data = {{"cost_history", fit.value("cost_history", json::array())}};
  std::string& b = page.body;
  b = "<h2 id=\"parameters\">Parameters</h2>\n<p>Estimates with their 95 % intervals: Gauss–Newton (the covariance "
      "at the optimum scaled by the residual variance) and, where run, the bootstrap's. A parameter the outputs do not "
      "determine has no interval.</p>\n";
  b += parameters_table(fit["parameters"], "fit-parameters", false);
  b += bootstrap_note(fit);
  if (fit.contains("start_states") && !fit["start_states"].empty())
    b += "<h3>Start states, per log</h3>\n" + parameters_table(fit["start_states"], "fit-start-states", true);
  b += "<h3>Warnings</h3>\n";
  if (fit.contains("warnings") && !fit["warnings"].empty()) {
    b += "<ul id=\"fit-warnings\">\n";
    for (const auto& w : fit["warnings"]) b += fmt::format("<li>{}</li>\n", escape(w.get<std::string>()));
    b += "</ul>\n";
  } else {
    b += "<p>None.</p>\n";
  }
  b += "<h2 id=\"correlation\">Correlation</h2>\n<p>Of the estimates (model parameters and start states); a boxed "
       "cell, |ρ| &gt; 0.95, is a pair these runs do not separate.</p>\n" +
       correlation_heat_map(fit.value("correlation", json::object()));
  b += "<h2 id=\"errors\">Errors at the estimate</h2>\n" +
       errors_table(fit.value("errors", json::array()), "fit-errors");
  b += "<h2 id=\"cost\">Cost</h2>\n" + summary(fit);
  if (html::have_charts()) b += "<div class=\"chart-box\"><canvas id=\"fit-cost-chart\"></canvas></div>\n";
  b += "<h2 id=\"plots\">Measured against fitted, and the residuals</h2>\n" + html::plot_figures(dir);
  b += validation_sections(fit);
  b += "<h2 id=\"run\">Run</h2>\n" + html::run_section(dir / "run.json");
  return html::render(page);
}

}  // namespace mdp::app
