#include "mdp/report_spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "mdp/config.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/problem.hpp"

namespace mdp {
namespace {

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string unit_of(const Problem& p, const std::string& figure) {
  for (const auto& m : p.metrics())
    if (m.name == figure) return m.unit;
  return {};
}

/// A figure name given at `key` of `node`, checked against what an evaluation of `p` reports.
std::string figure_at(const ConfigNode& node, const char* key, const Problem& p, const std::string& fallback = {}) {
  const auto name = fallback.empty() ? node.string(key) : node.string(key, fallback);
  const auto known = figure_names(p);
  if (!contains(known, name))
    node.fail(key, fmt::format("unknown figure '{}'{} (mean_reward, return, steps, r_<term> or a metric)", name,
                               did_you_mean(name, known)));
  return name;
}

ReportFigure read_figure(const ConfigNode& n, const Problem& p) {
  ReportFigure f;
  f.figure = figure_at(n, "figure", p);
  const auto unit = unit_of(p, f.figure);
  f.label = n.string("label", unit.empty() ? f.figure : fmt::format("{} ({})", f.figure, unit));
  f.scale = n.number("scale", 1.0);
  f.total = n.boolean("total", false);
  n.finish();
  return f;
}

std::vector<ReportFigure> read_figures(const ConfigNode& section, const char* key, const Problem& p) {
  std::vector<ReportFigure> out;
  if (section.has(key))
    for (const auto& n : section.list(key, true)) out.push_back(read_figure(n, p));
  return out;
}

/// Every name a trajectory can plot: what the problem's metrics may reduce.
std::vector<std::string> signal_names(const Problem& p) {
  std::vector<std::string> s = p.state_space().names();
  for (const auto& v : p.actions().names()) s.push_back(v);
  for (const auto& v : p.info_names()) s.push_back(v);
  for (const auto& v : p.reward_info_names()) s.push_back(v);
  for (const auto& v : p.term_names()) s.push_back("r_" + v);
  s.push_back("reward");
  return s;
}

/// The value an already-read key holds in the resolved configuration (defaults and --set included).
YAML::Node resolved_at(const ConfigDocument& doc, const std::string& path) {
  // Read through const views and reset(): a Node's operator= and non-const operator[] would write
  // into the (frozen) document.
  YAML::Node cur;
  cur.reset(doc.resolved);
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    const YAML::Node& view = cur;
    if (!view.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node next = view[part];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
  }
  return cur;
}

std::array<double, 2> band_of(const ConfigNode& n, const ConfigDocument& doc) {
  if (n.has("band") && n.has("band_from")) n.fail("band_from", "give band or band_from, not both");
  std::vector<double> v;
  if (n.has("band")) {
    v = n.numbers("band");
  } else {
    const auto key = n.string("band_from");
    const auto value = resolved_at(doc, key);
    if (!value.IsSequence())
      n.fail("band_from", fmt::format("'{}' is not a list of numbers that the problem read", key));
    for (const auto& e : value) v.push_back(e.as<double>());
  }
  if (v.size() != 2 || !(v[0] <= v[1]))
    n.fail(n.has("band") ? "band" : "band_from", "a band is two numbers [low, high] with low <= high");
  return {v[0], v[1]};
}

std::vector<double> start_of(const ConfigNode& n, const Problem& p) {
  const auto& S = p.state_space();
  std::vector<double> x(S.size());
  for (std::size_t i = 0; i < S.size(); ++i) x[i] = 0.5 * (S[i].min + S[i].max);  // unnamed: mid-range
  auto start = n.child("start");
  for (const auto& k : start.keys()) {
    const auto i = S.find(k);
    if (!i) start.fail(k, fmt::format("not a state variable{}", did_you_mean(k, S.names())));
    x[*i] = start.number(k, Range{S[*i].min, S[*i].max, false});
  }
  start.finish();
  return x;
}

TrajectoryPlot read_trajectory(const ConfigNode& n, const Problem& p) {
  TrajectoryPlot t;
  t.name = n.string("name");
  if (t.name.empty() || t.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
    n.fail("name", "a file name: lower-case letters, digits, '-' and '_'");
  if (n.has("start")) t.start = start_of(n, p);
  const auto signals = signal_names(p);
  t.signal = n.string("signal");
  if (!contains(signals, t.signal))
    n.fail("signal", fmt::format("unknown signal '{}'{} (state, action, info, reward info, r_<term> or reward)",
                                 t.signal, did_you_mean(t.signal, signals)));
  t.title = n.string("title", t.name);
  t.label = n.string("label", t.signal);
  const auto axis = n.choice("time", {"steps", "seconds", "minutes"}, "seconds");
  t.time = axis == "steps"     ? TrajectoryPlot::TimeAxis::steps
           : axis == "minutes" ? TrajectoryPlot::TimeAxis::minutes
                               : TrajectoryPlot::TimeAxis::seconds;
  // At most the horizon: a shorter horizon (--set horizon=...) shows the whole episode, not an error.
  t.steps = static_cast<int>(std::min<std::int64_t>(n.integer("steps", 0, Range{0, 1e8}), p.horizon()));
  if (n.has("band") || n.has("band_from")) t.band = band_of(n, n.document());
  n.finish();
  return t;
}

FrontSpec read_front(const ConfigNode& n, const Problem& p) {
  FrontSpec f;
  f.key = n.string("key");
  if (n.has("values") == n.has("logspace")) n.fail("values", "give values or logspace: [first, last, count]");
  if (n.has("values")) {
    f.values = n.numbers("values");
  } else {
    const auto l = n.numbers("logspace");
    if (l.size() != 3 || l[2] < 2 || l[2] != std::floor(l[2]) || l[2] > 1000)
      n.fail("logspace", "three numbers: first and last exponent (base 10) and a count of 2 to 1000");
    for (int i = 0; i < static_cast<int>(l[2]); ++i)
      f.values.push_back(std::pow(10.0, l[0] + (l[1] - l[0]) * i / (l[2] - 1)));
    f.log_labels = true;
  }
  if (f.values.empty()) n.fail("values", "at least one value");
  f.x = read_figure(n.child("x"), p);
  f.y = read_figure(n.child("y"), p);
  f.title = n.string("title", fmt::format("{} against {} on the test scenarios", f.y.label, f.x.label));
  f.points_title = n.string("points", fmt::format("learned, {} swept", f.key));
  n.finish();
  return f;
}

/// `groups: {by: NAME, bins: {BIN: [low, high], ...}}`: NAME a state variable or a signal draw.
ScenarioGroups read_groups(const ConfigNode& n, const Problem& p) {
  ScenarioGroups g;
  g.by = n.string("by");
  auto names = p.state_space().names();
  for (const auto& d : p.signals().draw_names()) names.push_back(d);
  const auto at = std::find(names.begin(), names.end(), g.by);
  if (at == names.end())
    n.fail("by", fmt::format("'{}' is neither a state variable nor a signal draw{}", g.by, did_you_mean(g.by, names)));
  g.index = static_cast<std::size_t>(at - names.begin());
  const auto bins = n.child("bins");
  for (const auto& name : bins.keys()) {
    const auto v = bins.numbers(name);
    if (v.size() != 2 || !(v[0] < v[1])) bins.fail(name, "a bin is two numbers [low, high] with low < high");
    for (const auto& b : g.bins)
      if (v[0] < b.high && b.low < v[1]) bins.fail(name, fmt::format("overlaps bin '{}'", b.name));
    g.bins.push_back({name, v[0], v[1]});
  }
  if (g.bins.empty()) n.fail("bins", "at least one bin");
  bins.finish();
  n.finish();
  return g;
}

}  // namespace

std::size_t ScenarioGroups::bin_of(double value) const {
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& b : bins) top = std::max(top, b.high);
  for (std::size_t i = 0; i < bins.size(); ++i)
    if (bins[i].low <= value && (value < bins[i].high || (value == top && bins[i].high == top))) return i;
  return bins.size();
}

ReportSpec read_report_spec(const ConfigNode& section, const Problem& problem) {
  ReportSpec r;
  r.rank_by = figure_at(section, "rank_by", problem, problem.objective().figure);
  r.table = read_figures(section, "table", problem);
  r.note = section.string("note", "");
  r.learning_curve = read_figures(section, "learning_curve", problem);
  if (r.learning_curve.empty()) {
    const auto unit = unit_of(problem, r.rank_by);
    r.learning_curve.push_back({r.rank_by, unit.empty() ? r.rank_by : fmt::format("{} ({})", r.rank_by, unit), 1.0});
  }
  if (section.has("trajectories")) {
    for (const auto& n : section.list("trajectories", true)) {
      r.trajectories.push_back(read_trajectory(n, problem));
      for (std::size_t i = 0; i + 1 < r.trajectories.size(); ++i)
        if (r.trajectories[i].name == r.trajectories.back().name) n.fail("name", "two plots of this name");
    }
  } else {
    TrajectoryPlot t;
    t.name = "trajectory";
    t.signal = t.label = problem.state_space()[0].name;
    t.title = fmt::format("{} from the first test scenario", t.signal);
    r.trajectories.push_back(std::move(t));
  }
  if (section.has("front")) r.front = read_front(section.child("front"), problem);
  if (section.has("groups")) r.groups = read_groups(section.child("groups"), problem);
  section.finish();
  return r;
}

}  // namespace mdp
