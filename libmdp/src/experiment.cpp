// The `experiment:` section (mdp/experiment.hpp): read strictly, every key with its default.
#include "mdp/experiment.hpp"

#include <cmath>

#include <fmt/format.h>

namespace mdp {
namespace {

/// `{VAR: POINTS, ...}` in file order.
std::vector<std::pair<std::string, int>> read_grid(const ConfigNode& node) {
  std::vector<std::pair<std::string, int>> out;
  for (const auto& k : node.keys()) out.emplace_back(k, static_cast<int>(node.integer(k, Range{2, 1e6})));
  node.finish();
  if (out.empty()) node.fail("name the state variables to grid and their points, e.g. {T_c: 51, T_m: 51}");
  return out;
}

/// A list of points, each a map {PARAMETER: VALUE, ...}.
std::vector<ExperimentGridPoint> read_points(const ConfigNode& node, std::string_view key) {
  std::vector<ExperimentGridPoint> out;
  for (const auto& item : node.list(key)) {
    ExperimentGridPoint point;
    for (const auto& k : item.keys()) point.emplace_back(k, item.number(k));
    item.finish();
    if (point.empty()) item.fail("a point names at least one parameter, e.g. {horizon: 20, block: 10}");
    out.push_back(std::move(point));
  }
  return out;
}

ExperimentControllers read_controllers(const ConfigNode& n) {
  ExperimentControllers c;
  if (n.has("rows")) {
    c.rows_where = n.where("rows");
    c.rows = n.strings("rows");
  }
  c.tune_where = n.where("tune");
  if (n.peek("tune")) {
    const auto mode = n.choice("tune", {"all", "none"});
    c.tune = mode == "all" ? ExperimentControllers::Tune::all : ExperimentControllers::Tune::none;
  } else if (n.has("tune")) {
    c.tune = ExperimentControllers::Tune::listed;
    c.tune_listed = n.strings("tune");
  }
  c.evaluations = n.integer("evaluations", 120, Range{1, 1e9});
  c.quick_evaluations = n.integer("quick_evaluations", std::max<long>(1, c.evaluations / 10), Range{1, 1e9});
  const auto grids = n.optional_child("grids");
  for (const auto& name : grids.keys()) {
    const auto g = grids.child(name);
    ExperimentGridTuning t;
    t.controller = name;
    t.where = grids.where(name);
    t.points = read_points(g, "points");
    if (g.has("quick_points")) t.quick_points = read_points(g, "quick_points");
    t.train_scenarios = g.integer("train_scenarios", 20, Range{1, 1e9});
    g.finish();
    c.grids.push_back(std::move(t));
  }
  grids.finish();
  n.finish();
  return c;
}

ExperimentLearners read_learners(const ConfigNode& n) {
  ExperimentLearners l;
  l.seeds = static_cast<int>(n.integer("seeds", 3, Range{1, 100}));
  l.tune = n.boolean("tune", true);
  const auto t = n.optional_child("tuning");
  l.max_episodes = t.integer("max_episodes", 0, Range{0, 1e12});
  l.rungs = static_cast<int>(t.integer("rungs", 4, Range{1, 20}));
  l.quick_rungs = static_cast<int>(t.integer("quick_rungs", 3, Range{1, 20}));
  l.first_rung = static_cast<int>(t.integer("first_rung", 27, Range{1, 100000}));
  l.quick_first_rung = static_cast<int>(t.integer("quick_first_rung", 9, Range{1, 100000}));
  t.finish();
  n.finish();
  return l;
}

ExperimentParity read_parity(const ConfigNode& n) {
  ExperimentParity p;
  p.rows = static_cast<int>(n.integer("rows", 3, Range{0, 100}));
  p.budget = n.choice("budget", {"steps", "cpu"}, std::string("steps"));
  n.finish();
  return p;
}

ExperimentReference read_reference(const ConfigNode& n) {
  ExperimentReference r;
  r.where = n.where();
  if (n.has("controller")) {
    r.controller = n.string("controller");
    n.finish();
    return r;
  }
  r.type = n.string("type");
  r.hold = n.integer("hold", 0, Range{0, 1e8});
  r.grid_where = n.where("grid");
  r.grid = read_grid(n.child("grid"));
  r.quick_grid_where = n.where("quick_grid");
  if (n.has("quick_grid")) r.quick_grid = read_grid(n.child("quick_grid"));
  r.constant = n.strings("constant", {});
  r.limit_where = n.where("limit");
  const auto limit = n.optional_child("limit");
  r.point_actions_limit = limit.number("point_actions", 2e6, Range::positive());
  r.quick_point_actions_limit = limit.number("quick_point_actions", r.point_actions_limit / 10, Range::positive());
  r.memory_gib = limit.number("memory_gib", 0.0, Range{0, 1e6});
  limit.finish();
  n.finish();
  return r;
}

ExperimentStudy read_study(const ConfigNode& n) {
  ExperimentStudy s;
  s.where = n.where();
  s.name = n.string("name");
  if (s.name.empty() || s.name.find_first_of("/\\ .") != std::string::npos)
    n.fail("name", "a study's name names its files (NAME.json, plots/NAME): no '/', '\\', '.' or space");
  s.key_where = n.where("key");
  s.key = n.string("key");
  s.values = n.strings("values");
  if (s.values.empty()) n.fail("values", "give at least one value");
  s.episodes = n.integer("episodes", 2000, Range{1, 1e12});
  s.quick_episodes = n.integer("quick_episodes", std::max<long>(1, s.episodes / 5), Range{1, 1e12});
  s.label = n.string("label", s.key);
  s.title = n.string("title", fmt::format("{} study", s.name));
  s.log_x = n.boolean("log_x", false);
  n.finish();
  return s;
}

ExperimentFront read_front(const ConfigNode& n) {
  ExperimentFront f;
  f.where = n.where();
  f.key = n.string("key");
  f.values = n.numbers("values");
  if (f.values.empty()) n.fail("values", "give at least one value");
  n.finish();
  return f;
}

}  // namespace

std::vector<std::pair<std::string, int>> ExperimentReference::grid_for(bool quick) const {
  if (!quick) return grid;
  if (!quick_grid.empty()) return quick_grid;
  auto halved = grid;
  for (auto& axis : halved) axis.second = (axis.second + 1) / 2;
  return halved;
}

std::string ExperimentReference::section(bool quick) const {
  std::string grid_text;
  for (const auto& [v, points] : grid_for(quick))
    grid_text += fmt::format("{}{}: {}", grid_text.empty() ? "" : ", ", v, points);
  const auto hold_text = hold > 0 ? fmt::format(", hold: {}", hold) : std::string();
  const auto memory_text = memory_gib > 0 ? fmt::format(", max_memory_gib: {}", memory_gib) : std::string();
  return fmt::format("{{type: {}{}{}, grid: {{{}}}}}", type, hold_text, memory_text, grid_text);
}

double ExperimentReference::point_actions(bool quick, std::size_t actions) const {
  double cells = static_cast<double>(actions);
  for (const auto& [v, points] : grid_for(quick)) cells *= points;
  return cells;
}

std::string default_reference_type() { return "dynamic-programming"; }

ExperimentSpec read_experiment(const ConfigNode& root) {
  ExperimentSpec e;
  if (!root.has("experiment")) return e;
  const auto n = root.child("experiment");
  e.declared = true;
  e.where = n.where();
  e.controllers = read_controllers(n.optional_child("controllers"));
  e.learners = read_learners(n.optional_child("learners"));
  e.parity = read_parity(n.optional_child("parity"));
  if (n.has("references")) {
    e.references.emplace();
    for (const auto& r : n.list("references", true)) e.references->push_back(read_reference(r));
  }
  if (n.has("studies"))
    for (const auto& s : n.list("studies", true)) {
      e.studies.push_back(read_study(s));
      for (std::size_t i = 0; i + 1 < e.studies.size(); ++i)
        if (e.studies[i].name == e.studies.back().name)
          s.fail("name", fmt::format("'{}' names another study already", e.studies.back().name));
    }
  if (n.has("front")) e.front = read_front(n.child("front"));
  if (n.has("mismatch")) e.mismatch = n.numbers("mismatch", Range::positive());
  n.finish();
  return e;
}

ExperimentSpec load_experiment(const std::filesystem::path& file, const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets)
    if (s.rfind("experiment.", 0) == 0) ov.push_back(parse_override(s));
  const auto root = ConfigNode::load_file(file, std::move(ov));
  auto e = read_experiment(root);
  ConfigNode::check_overrides_used(root.document());
  return e;
}

}  // namespace mdp
