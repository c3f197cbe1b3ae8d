#pragma once
// report.html (issue 30): the page a person opens for a run folder of `mdp compare`, `mdp sweep`,
// `mdp tune` or `mdp fit`, built from that folder's files only, so `mdp report DIR` rebuilds it byte for byte.
// Charts are gnuplot's SVGs (as images) and Chart.js, vendored into `mdp` at build time
// (cmake/MdpChartJs.cmake); the data are embedded once, as JSON, for the page's small script.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace mdp::app {

/// Writes the report page of run folder `dir` (a compare's or a sweep's), or of a tuning's
/// parameter file (FILE.yaml: FILE.html beside it); returns the page's path. Throws mdp::Error
/// naming what is missing when `dir` is no run's.
std::filesystem::path write_report(const std::filesystem::path& dir);

namespace html {

/// `s` with &, <, >, " and ' escaped (text and attribute values alike).
std::string escape(std::string_view s);
/// A file's bytes as a data: URI (no file is referenced, so the page opens alone).
std::string data_uri(std::string_view mime, std::string_view bytes);
/// Every gnuplot SVG under `dir`/plots and `dir`/*/plots (PNG where there is no SVG), in path
/// order, as <figure>s with the file's path as caption; but those in `shown` (paths relative to
/// `dir`, e.g. "plots/profiles.svg", already on the page).
std::string plot_figures(const std::filesystem::path& dir, const std::vector<std::string>& shown = {});
/// A <pre> of a text file (e.g. resolved.yaml) under a heading, or a note that it is missing.
std::string file_block(const std::filesystem::path& dir, const std::string& file, const std::string& title);
/// A run.json's command line, commit and timings as a section (a note for runs written before it).
std::string run_section(const std::filesystem::path& run_json);

/// The page: title, a navigation bar of `sections` (id, heading), the body, the data as JSON for
/// report.js, the vendored Chart.js with its licence, the page's script and style.
struct Page {
  std::string title;
  std::string kind;  ///< "compare", "sweep", "tune": report.js's entry point
  std::vector<std::pair<std::string, std::string>> sections;
  std::string body;
  nlohmann::json data;
};
std::string render(const Page& page);
/// Whether this build carries Chart.js (cmake/MdpChartJs.cmake; pages say so when not).
bool have_charts();

/// A number for a table cell: `digits` significant digits, "—" for NaN.
std::string num(double v, int digits = 4);
/// A JSON file of the folder (mdp::Error naming it when it is not valid JSON).
nlohmann::json read_json(const std::filesystem::path& file);
/// A value in [0, 1] as a heat-map colour: blue below ½, white at ½, red above; grey for NaN.
std::string heat_colour(double p);

}  // namespace html

/// The pages of each kind of run (report_html_compare.cpp, report_html_sweep.cpp, report_html_tune.cpp).
std::string compare_page(const std::filesystem::path& dir);
std::string sweep_page(const std::filesystem::path& dir);
std::string tune_page(const std::filesystem::path& parameter_file);
/// The page of an `mdp fit` folder (fit.json's; report_html_fit.cpp).
std::string fit_page(const std::filesystem::path& dir);
/// Two sections of the compare page (report_html_compare_views.cpp): the per-scenario view (its
/// data for report.js into `data`) and the tuned rows' parameters and costs.
std::string per_scenario_section(const std::filesystem::path& dir, const nlohmann::json& results, nlohmann::json& data);
std::string tuning_section(const std::filesystem::path& dir, const nlohmann::json& results);

}  // namespace mdp::app
