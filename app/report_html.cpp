// The parts every report page shares: escaping, embedded images, the run's record, the skeleton
// with its vendored script and style; and which page a folder gets.
#include "report_html.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <boost/archive/iterators/base64_from_binary.hpp>
#include <boost/archive/iterators/transform_width.hpp>

#include "mdp/error.hpp"
#include "mdp/io.hpp"

namespace mdp::app {

namespace assets {  // compiled in by cmake/embed_files.cmake (app/CMakeLists.txt)
extern const std::string_view chartjs, chartjs_licence, report_js, report_css;
}

namespace html {

std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  return out;
}

std::string data_uri(std::string_view mime, std::string_view bytes) {
  using namespace boost::archive::iterators;
  using Base64 = base64_from_binary<transform_width<const char*, 6, 8>>;
  std::string b64(Base64(bytes.data()), Base64(bytes.data() + bytes.size()));
  b64.append((3 - bytes.size() % 3) % 3, '=');
  return fmt::format("data:{};base64,{}", mime, b64);
}

nlohmann::json read_json(const std::filesystem::path& file) {
  auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (j.is_discarded()) throw Error(fmt::format("{}: not valid JSON", file.string()));
  return j;
}

std::string heat_colour(double p) {
  if (!std::isfinite(p)) return "#eee";
  const double t = std::clamp(2 * (p - 0.5), -1.0, 1.0);
  const auto mix = [](double from, double to, double w) {
    return static_cast<int>(std::lround(from + (to - from) * w));
  };
  return t >= 0 ? fmt::format("rgb(255,{},{})", mix(255, 120, t), mix(255, 100, t))
                : fmt::format("rgb({},{},255)", mix(255, 100, -t), mix(255, 150, -t));
}

std::string num(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : "—"; }

namespace {

/// The plot images of one plots/ folder: SVG where gnuplot wrote one, else PNG.
std::vector<std::filesystem::path> plot_files(const std::filesystem::path& plots) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(plots, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(plots)) {
    const auto& p = e.path();
    const bool svg = p.extension() == ".svg";
    const bool lone_png =
        p.extension() == ".png" && !std::filesystem::exists(std::filesystem::path(p).replace_extension(".svg"));
    if (e.is_regular_file() && (svg || lone_png)) out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::string plot_figures(const std::filesystem::path& dir, const std::vector<std::string>& shown) {
  std::vector<std::filesystem::path> files = plot_files(dir / "plots");
  std::vector<std::filesystem::path> subdirs;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory()) subdirs.push_back(e.path());
  std::sort(subdirs.begin(), subdirs.end());
  for (const auto& d : subdirs)
    for (auto& f : plot_files(d / "plots")) files.push_back(std::move(f));
  if (files.empty()) return "<p class=\"note\">This run made no plot images (gnuplot missing when it ran?).</p>\n";
  std::string out = "<div class=\"plots\">\n";
  for (const auto& f : files) {
    const auto rel = std::filesystem::relative(f, dir).generic_string();
    if (std::find(shown.begin(), shown.end(), rel) != shown.end()) continue;
    const auto mime = f.extension() == ".svg" ? "image/svg+xml" : "image/png";
    out += fmt::format("<figure><img alt=\"{0}\" src=\"{1}\"><figcaption>{0}</figcaption></figure>\n", escape(rel),
                       data_uri(mime, read_file(f)));
  }
  return out + "</div>\n";
}

std::string file_block(const std::filesystem::path& dir, const std::string& file, const std::string& title) {
  if (!std::filesystem::exists(dir / file))
    return fmt::format("<p class=\"note\">No {} in this folder.</p>\n", escape(file));
  return fmt::format("<details><summary>{} ({})</summary>\n<pre>{}</pre>\n</details>\n", escape(title), escape(file),
                     escape(read_file(dir / file)));
}

std::string run_section(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file))
    return "<p class=\"note\">No run.json: this run was written before commands recorded it (no command line, "
           "version or wall time).</p>\n";
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (!j.is_object()) return "<p class=\"note\">run.json is not a JSON object.</p>\n";
  std::string out = "<table class=\"kv\">\n";
  const auto row = [&](const char* key, const std::string& label) {
    if (j.contains(key)) {
      const auto& v = j[key];
      out += fmt::format("<tr><th>{}</th><td><code>{}</code></td></tr>\n", label,
                         escape(v.is_string() ? v.get<std::string>() : v.dump()));
    }
  };
  row("command_line", "command");
  row("working_directory", "working directory");
  row("git_commit", "version (git commit)");
  row("started_utc", "started (UTC)");
  row("wall_seconds", "wall time (s)");
  row("cpu_seconds", "CPU time (s)");
  row("threads", "hardware threads");
  out += "</table>\n";
  if (j.contains("timing_seconds"))
    out += fmt::format("<details><summary>every timing (s)</summary><pre>{}</pre></details>\n",
                       escape(j["timing_seconds"].dump(2)));
  return out;
}

bool have_charts() { return !assets::chartjs.empty(); }

namespace {

/// JSON inside <script>: "</" would end the element early.
std::string script_json(const nlohmann::json& j) {
  const auto s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/')
      out += "<\\";
    else
      out += s[i];
  }
  return out;
}

}  // namespace

std::string render(const Page& page) {
  std::string out = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n"
      "<style>\n{}</style>\n</head>\n<body data-kind=\"{}\">\n<header><h1>{}</h1>\n<nav>",
      escape(page.title), assets::report_css, escape(page.kind), escape(page.title));
  for (const auto& [id, heading] : page.sections)
    out += fmt::format("<a href=\"#{}\">{}</a> ", escape(id), escape(heading));
  out += "</nav></header>\n<main>\n";
  if (!have_charts())
    out +=
        "<p class=\"note\" id=\"no-charts\">This mdp was built without Chart.js (cmake/MdpChartJs.cmake: npm "
        "unreachable at build time): the interactive charts are left out, every table and plot image is here.</p>\n";
  out += page.body;
  out += "</main>\n<script type=\"application/json\" id=\"mdp-data\">" + script_json(page.data) + "</script>\n";
  if (have_charts())
    out += fmt::format("<script>\n/* Chart.js, vendored at build time; its licence:\n{}*/\n{}\n</script>\n",
                       assets::chartjs_licence, assets::chartjs);
  out += fmt::format("<script>\n{}</script>\n</body>\n</html>\n", assets::report_js);
  return out;
}

}  // namespace html

std::filesystem::path write_report(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(dir, ec)) {
    auto page = std::filesystem::path(dir).replace_extension(".html");
    write_atomic(page, tune_page(dir));
    return page;
  }
  const auto page = dir / "report.html";
  if (std::filesystem::exists(dir / "results.json"))
    write_atomic(page, compare_page(dir));
  else if (std::filesystem::exists(dir / "sweep.json"))
    write_atomic(page, sweep_page(dir));
  else if (std::filesystem::exists(dir / "fit.json"))
    write_atomic(page, fit_page(dir));
  else
    throw Error(
        fmt::format("{}: neither a compare run (results.json), a sweep (sweep.json) nor a fit (fit.json), nor a "
                    "tuning's parameter file",
                    dir.string()));
  return page;
}

}  // namespace mdp::app
