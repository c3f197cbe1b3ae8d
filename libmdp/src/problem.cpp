#include "mdp/problem.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/resolved_value.hpp"

namespace mdp {
namespace {

StateSpace read_state(const ConfigNode& root) {
  std::vector<Dimension> dims;
  for (const auto& n : root.list("state")) {
    Dimension d;
    d.name = n.string("name");
    d.min = n.number("min");
    d.max = n.number("max");
    d.unit = n.string("unit", "");
    if (!(d.min < d.max)) n.fail("max", fmt::format("max {} must be greater than min {}", d.max, d.min));
    for (const auto& e : dims)
      if (e.name == d.name) n.fail("name", fmt::format("duplicate state variable '{}'", d.name));
    n.finish();
    dims.push_back(d);
  }
  return StateSpace(std::move(dims));
}

constexpr double kMaxActions = 1e6;    // actions in the enumerated set
constexpr double kMaxScenarios = 1e6;  // start states in one scenario set (drawn at load)

ActionSet read_actions(const ConfigNode& root) {
  std::vector<ActionDimension> dims;
  std::size_t count = 1;
  for (const auto& n : root.list("actions")) {
    ActionDimension d;
    d.name = n.string("name");
    d.unit = n.string("unit", "");
    const bool has_values = n.has("values"), has_lin = n.has("linspace");
    if (has_values == has_lin) n.fail("values", "give exactly one of 'values' or 'linspace: [min, max, count]'");
    if (has_values) {
      d.values = n.numbers("values");
    } else {
      auto l = n.numbers("linspace");
      if (l.size() != 3 || l[2] < 1 || l[2] != std::floor(l[2]) || l[2] > 1e6 || (l[2] > 1 && !(l[0] < l[1])))
        n.fail("linspace", "expected [min, max, count] with min < max and a positive integer count");
      const auto c = static_cast<std::size_t>(l[2]);
      for (std::size_t i = 0; i < c; ++i)
        d.values.push_back(c == 1 ? l[0] : l[0] + (l[1] - l[0]) * static_cast<double>(i) / static_cast<double>(c - 1));
    }
    if (d.values.empty()) n.fail(has_values ? "values" : "linspace", "an action dimension needs at least one value");
    std::vector<double> sorted = d.values;  // sorted copy: duplicates in O(n log n), not O(n^2)
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i] == sorted[i - 1]) n.fail("values", fmt::format("value {} appears twice", sorted[i]));
    for (const auto& e : dims)
      if (e.name == d.name) n.fail("name", fmt::format("duplicate action dimension '{}'", d.name));
    n.finish();
    // The set is enumerated into a table (count x dimensions doubles): bound it before it is built.
    if (static_cast<double>(count) * static_cast<double>(d.values.size()) > kMaxActions)
      root.fail("actions", fmt::format("the action set would have more than {} actions", kMaxActions));
    count *= d.values.size();
    dims.push_back(d);
  }
  return ActionSet(std::move(dims));
}

MetricSpec::Kind metric_kind(const std::string& s) {
  using K = MetricSpec::Kind;
  if (s == "mean") return K::mean;
  if (s == "sum") return K::sum;
  if (s == "integral") return K::integral;
  if (s == "first_time") return K::first_time;
  if (s == "never") return K::never;
  if (s == "final") return K::final;
  if (s == "max") return K::max;
  return K::min;
}

}  // namespace

std::shared_ptr<const Problem> Problem::load(const std::filesystem::path& file, Registry& registry,
                                             std::vector<Override> overrides, const std::string& solver_type) {
  auto root = ConfigNode::load_file(file, std::move(overrides));
  auto p = build(root, registry, solver_type);
  const_cast<Problem&>(*p).source_file_ = file;
  return p;
}

std::shared_ptr<const Problem> Problem::load_string(const std::string& text, const std::string& display_name,
                                                    Registry& registry, std::vector<Override> overrides,
                                                    std::filesystem::path base_dir, const std::string& solver_type) {
  return build(ConfigNode::load_string(text, display_name, std::move(overrides), std::move(base_dir)), registry,
               solver_type);
}

std::shared_ptr<const Problem> Problem::build(ConfigNode root, Registry& registry, const std::string& solver_type) {
  std::shared_ptr<Problem> p(new Problem());
  p->doc_ = root.shared_document();
  p->registry_ = &registry;
  p->name_ = root.string("name");
  root.string("description", "");
  for (const auto& lib : root.strings("plugins", {})) {
    std::filesystem::path f(lib);
    if (f.is_relative()) f = root.document().base_dir / f;
    try {
      registry.load_library(f);
    } catch (const Error& e) {
      root.fail("plugins", e.what());
    }
  }
  p->state_ = read_state(root);
  p->actions_ = read_actions(root);
  p->dt_ = root.number("dt", 1.0, Range::positive());
  p->horizon_ = static_cast<int>(root.integer("horizon", Range{1, 1e8}));
  p->discount_ = root.number("discount", 1.0, Range::unit());
  p->space_hash_ = mdp::space_hash(p->state_, p->actions_);

  // Initial action: what sensors see as "the last action" before the first step.
  p->initial_action_.resize(p->actions_.dim_count());
  auto ia = root.optional_child("initial_action");
  for (std::size_t d = 0; d < p->actions_.dim_count(); ++d) {
    const auto& dim = p->actions_.dim(d);
    p->initial_action_[d] = ia.number(dim.name, dim.values.front());
    const double one[1] = {p->initial_action_[d]};
    if (!ActionSet({dim}).find(one))
      ia.fail(dim.name, fmt::format("{} is not one of the values of '{}' ({})", p->initial_action_[d], dim.name,
                                    fmt::join(dim.values, ", ")));
  }
  ia.finish();
  auto ia_idx = p->actions_.find(p->initial_action_);
  if (!ia_idx) root.fail("initial_action", "is not in the action set");
  p->initial_action_index_ = *ia_idx;

  if (root.has("signals")) p->signals_ = SignalSet::read(root.child("signals"));
  for (const auto& name : p->signals_.names())
    if (p->state_.find(name) || p->actions_.find_dim(name))
      root.child("signals").fail(name, fmt::format("'{}' is also a state variable or action dimension", name));
  BuildContext mctx{p->state_, p->actions_, p->dt_, {}, nullptr, p->signals_.names(), &p->signals_};
  p->transition_ = registry.make_transition(mctx, root.child("transition"));
  p->info_names_ = p->transition_->info_names();
  BuildContext rctx{p->state_,           p->actions_, p->dt_, p->info_names_, p->transition_.get(),
                    p->signals_.names(), &p->signals_};
  p->reward_ = registry.make_reward(rctx, root.child("reward"));
  p->term_names_ = p->reward_->term_names();
  p->reward_info_names_ = p->reward_->info_names();
  p->start_ = registry.make_start(mctx, root.child("start"));
  p->read_plant_variation_section(root);

  if (root.has("out_of_bounds")) {
    auto oob = root.child("out_of_bounds");
    for (const auto& v : oob.strings("variables")) {
      auto i = p->state_.find(v);
      if (!i)
        oob.fail("variables", fmt::format("'{}' is not a state variable{}", v, did_you_mean(v, p->state_.names())));
      p->oob_dims_.push_back(*i);
    }
    if (p->oob_dims_.empty()) oob.fail("variables", "name at least one state variable");
    const std::string pen = oob.string("penalty", "worst");
    p->oob_penalty_ = pen == "worst" ? p->reward_->worst() : oob.number("penalty");
    if (!std::isfinite(p->oob_penalty_))
      oob.fail("penalty",
               fmt::format("the reward's worst step value is {} (not finite); give a number", p->oob_penalty_));
    oob.finish();
    p->term_names_.push_back("out_of_bounds");
  }

  auto sensors = root.optional_child("sensors");
  for (const auto& k : sensors.keys()) {
    p->sensor_names_.push_back(k);
    p->sensors_.push_back(registry.make_sensor(rctx, sensors.child(k)));
  }
  sensors.finish();
  // Read only when present, so a file without it resolves exactly as before.
  auto& scope = p->observation_.scope;
  scope = {p->state_.names(), p->sensor_names_, p->actions_.names(), p->signals_.names(), {}, {}, p->horizon_, p->dt_};
  for (std::size_t k = 0; k < p->signals_.size(); ++k) {
    scope.signal_min.push_back(p->signals_.min(k));
    scope.signal_max.push_back(p->signals_.max(k));
  }
  if (root.has("observation"))
    p->observation_ = read_observation(root.child("observation"), p->state_, p->actions_, p->observation_.scope);

  // Metrics reduce per-step signals: state (end of step), action, info, reward info, terms, reward.
  auto metrics = root.optional_child("metrics");
  for (const auto& k : metrics.keys()) {
    auto m = metrics.child(k);
    MetricSpec s;
    s.name = k;
    s.kind = metric_kind(m.choice("type", {"mean", "sum", "integral", "first_time", "never", "final", "max", "min"}));
    s.signal = m.string("signal");
    s.scale = m.number("scale", 1.0);
    s.unit = m.string("unit", "");
    using Src = MetricSpec::Source;
    auto find_in = [&](const std::vector<std::string>& names, Src src) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == s.signal) {
          s.source = src;
          s.index = i;
          return true;
        }
      return false;
    };
    std::vector<std::string> terms;
    for (const auto& t : p->term_names_) terms.push_back("r_" + t);
    if (!(s.signal == "reward"
              ? (s.source = Src::reward, true)
              : find_in(p->state_.names(), Src::state) || find_in(p->actions_.names(), Src::action) ||
                    find_in(p->info_names_, Src::info) || find_in(p->reward_info_names_, Src::reward_info) ||
                    find_in(terms, Src::term) || find_in(p->signals_.names(), Src::signal)))
      m.fail("signal",
             fmt::format("unknown signal '{}' (state, action, info, reward info, r_<term>, reward or an exogenous "
                         "signal)",
                         s.signal));
    m.finish();
    p->metrics_.push_back(s);
  }
  metrics.finish();
  p->read_objective_and_report(root);

  auto sc = root.optional_child("scenarios");
  auto read_set = [&](const char* key, std::uint64_t seed) {
    auto n = sc.optional_child(key);
    ScenarioSetSpec s;
    s.count = static_cast<std::size_t>(n.integer("count", 200, Range{1, kMaxScenarios}));
    s.seed = static_cast<std::uint64_t>(n.integer("seed", static_cast<std::int64_t>(seed), Range{0, 9.0e15}));
    n.finish();
    return s;
  };
  const auto test = read_set("test", 1001), train = read_set("train", 2002);
  p->solver_seed_ = static_cast<std::uint64_t>(sc.integer("solver_seed", 3003, Range{0, 9.0e15}));
  sc.finish();
  if (test.seed == train.seed) sc.fail("train", "the training and test sets must use different seeds");
  p->test_seed_ = test.seed;
  p->draw_scenarios(p->test_, test);
  p->draw_scenarios(p->train_, train);

  // Named controllers and the solver are built once here so that `validate` checks them all.
  auto ctrls = root.optional_child("controllers");
  for (const auto& k : ctrls.keys()) p->controller_nodes_.emplace_back(k, ctrls.child(k));
  ctrls.finish();
  for (const auto& [k, n] : p->controller_nodes_) registry.make_controller(*p, n);
  p->read_solver(root, solver_type);
  if (root.has("fit")) {
    p->fit_ = read_fit_spec(root.child("fit"), p->state_, p->sensor_names_);
    p->check_fit_keys();
  }
  // `experiment:` is mdp compare's (mdp/experiment.hpp, read from the file by read_experiment).
  if (root.has("experiment")) (void)root.child("experiment");
  root.finish();
  p->root_ = root;
  p->solver_type_requested_ = solver_type;
  // Everything is recorded now; from here on the problem is shared read-only (see ConfigDocument).
  p->doc_->frozen = true;
  return p;
}

/// `objective:` then `report:` (whose rank_by defaults to the objective's figure). A file from
/// before the objective section ranks by `report.rank_by`: that figure, maximised, is its objective;
/// given both, they must agree.
void Problem::read_objective_and_report(const ConfigNode& root) {
  const bool declared = root.has("objective");
  objective_ = read_objective(root.optional_child("objective"), *this);
  const auto report = root.optional_child("report");
  const bool ranked = report.has("rank_by");
  report_ = read_report_spec(report, *this);
  if (ranked && !declared) objective_.figure = report_.rank_by;
  if (ranked && declared && report_.rank_by != objective_.figure)
    report.fail("rank_by", fmt::format("'{}' differs from objective.figure '{}' (rows are ranked by the objective: "
                                       "drop report.rank_by)",
                                       report_.rank_by, objective_.figure));
}

void Problem::read_solver(const ConfigNode& root, const std::string& type_override) {
  const bool has_section = root.has("solver");
  const auto file_type = has_section ? root.child("solver").peek("type") : std::nullopt;
  if (!type_override.empty() && type_override != file_type) {
    // Another solver than the file's: it reads its keys from --set solver.* overrides only.
    YAML::Node section(YAML::NodeType::Map);
    section["type"] = type_override;
    solver_node_ = ConfigNode(section, "solver", doc_);
  } else if (has_section) {
    solver_node_ = root.child("solver");
  } else {
    return;
  }
  if (solver_node_->has("tune")) solver_search_ = read_search_space(solver_node_->child("tune"));
  registry_->make_solver(*this, *solver_node_);
  solver_type_ = solver_node_->string("type");
  check_search_keys();
}

void Problem::check_search_keys() const {
  std::vector<std::string> read;  // the solver's settings, as read when it was built
  for (const auto& k : doc_->consumed)
    if (k.rfind("solver.", 0) == 0 && k.rfind("solver.tune", 0) != 0) read.push_back(k.substr(7));
  for (const auto& d : solver_search_)
    if (std::find(read.begin(), read.end(), d.key) == read.end())
      throw ConfigError(fmt::format("{}: solver.tune.{}: the {} solver has no setting '{}'{}", d.where, d.key,
                                    solver_node_->string("type"), d.key, did_you_mean(d.key, read)));
}

std::optional<double> resolved_number(const ConfigDocument& doc, const std::string& path) {
  YAML::Node cur = doc.resolved;
  std::size_t start = 0;
  while (start <= path.size()) {
    const auto dot = path.find('.', start);
    const auto seg = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    YAML::Node next;  // (read through const nodes: a lookup never adds to the recorded tree)
    if (cur.IsSequence()) {
      if (seg.empty() || seg.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
      const auto i = std::stoul(seg);
      if (i >= cur.size()) return std::nullopt;
      next = std::as_const(cur)[i];
    } else if (cur.IsMap()) {
      next = std::as_const(cur)[seg];
    }
    if (!next.IsDefined()) return std::nullopt;
    cur.reset(next);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!cur.IsScalar()) return std::nullopt;
  try {
    return cur.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

/// Each key must be a number the transition read (its nominal value, overrides applied).
void Problem::read_plant_variation_section(const ConfigNode& root) {
  if (!root.has("plant_variation")) return;
  const auto section = root.child("plant_variation");
  plant_variation_ = read_plant_variation(section);
  if (plant_variation_.empty()) section.fail("list at least one transition key");
  std::vector<std::string> read;
  for (const auto& k : doc_->consumed)
    if (k.rfind("transition.", 0) == 0) read.push_back(k.substr(11));
  for (auto& v : plant_variation_) {
    const bool was_read = std::find(read.begin(), read.end(), v.key) != read.end();
    const auto value = was_read ? resolved_number(*doc_, "transition." + v.key) : std::nullopt;
    if (!value)
      throw ConfigError(fmt::format("{}: plant_variation.{}: the transition has no numeric setting '{}'{}", v.where,
                                    v.key, v.key, did_you_mean(v.key, read)));
    if (*value == 0 && v.family != PlantVariation::Family::fitted)
      throw ConfigError(fmt::format("{}: plant_variation.{}: its value is 0, which a relative variation leaves at 0",
                                    v.where, v.key));
    v.nominal = *value;
  }
}

/// Each fitted key must be a number the problem read (its value, overrides applied).
void Problem::check_fit_keys() const {
  for (const auto& d : fit_->parameters) {
    if (doc_->consumed.count(d.key) && resolved_number(*doc_, d.key)) continue;
    std::vector<std::string> read;
    for (const auto& k : doc_->consumed)
      if (k.rfind("fit", 0) != 0 && resolved_number(*doc_, k)) read.push_back(k);
    throw ConfigError(fmt::format("{}: fit.parameters.{}: the problem reads no number at '{}'{}", d.where, d.key, d.key,
                                  did_you_mean(d.key, read)));
  }
}

namespace {

/// Without a transition's own replay: its step, for action-set values over dt (check_replayable).
class StepReplay final : public Replay {
 public:
  StepReplay(const Transition& t, std::size_t info) : t_(t), info_(info) {}
  void advance(std::span<const double> x, std::span<const double> inputs, double, std::span<double> x_next) override {
    t_.step(x, inputs, x_next, info_, rng_);
  }
  void advance_with_signals(std::span<const double> x, std::span<const double> inputs, std::span<const double> signals,
                            double, std::span<double> x_next) override {
    t_.step_with_signals(x, inputs, signals, x_next, info_, rng_);  // (as Problem::step drives it)
  }

 private:
  const Transition& t_;
  std::vector<double> info_;
  Rng rng_{0};
};

}  // namespace

std::unique_ptr<Replay> Problem::make_replay() const { return make_replay(*transition_); }

std::unique_ptr<Replay> Problem::make_replay(const Transition& transition) const {
  if (auto r = transition.make_replay()) return r;
  return std::make_unique<StepReplay>(transition, info_names_.size());
}

std::unique_ptr<Transition> Problem::make_transition(const std::vector<Override>& overrides) const {
  auto root = root_->detached();
  auto& mine = root.shared_document()->overrides;
  for (const auto& o : overrides) {
    auto same = std::find_if(mine.begin(), mine.end(), [&](const Override& m) { return m.path == o.path; });
    if (same != mine.end())
      *same = o;
    else
      mine.push_back(o);
  }
  BuildContext ctx{state_, actions_, dt_, {}, nullptr, signals_.names(), &signals_};  // (as build() does)
  return registry_->make_transition(ctx, root.child("transition"));
}

std::shared_ptr<const Problem> Problem::with_overrides(const std::vector<Override>& overrides) const {
  auto root = root_->detached();
  auto& mine = root.shared_document()->overrides;
  for (const auto& o : overrides) {
    auto same = std::find_if(mine.begin(), mine.end(), [&](const Override& m) { return m.path == o.path; });
    if (same != mine.end())
      *same = o;
    else
      mine.push_back(o);
  }
  auto p = build(root, *registry_, solver_type_requested_);
  const_cast<Problem&>(*p).source_file_ = source_file_;
  return p;
}

void Problem::draw_scenarios(std::vector<std::vector<double>>& out, const ScenarioSetSpec& spec) const {
  Rng rng(derive_seed(spec.seed, 0));
  out.assign(spec.count, std::vector<double>(scenario_size()));
  for (auto& x : out) start_->sample(rng, std::span<double>(x.data(), state_.size()));
  // The signal draws from their own stream: declaring signals leaves the start states as they were.
  Rng draws(derive_seed(spec.seed, 1));
  if (!signals_.empty())
    for (auto& x : out) signals_.draw(draws, std::span<double>(x.data() + state_.size(), signals_.draw_count()));
}

void Problem::sample_start(Rng& rng, std::span<double> x) const {
  if (x.size() == state_.size() || x.size() != scenario_size()) return start_->sample(rng, x);
  start_->sample(rng, x.first(state_.size()));
  signals_.draw(rng, x.subspan(state_.size()));
}

std::vector<std::string> Problem::sensor_names() const { return sensor_names_; }

std::optional<std::size_t> Problem::find_sensor(std::string_view name) const {
  for (std::size_t i = 0; i < sensor_names_.size(); ++i)
    if (sensor_names_[i] == name) return i;
  return std::nullopt;
}

std::vector<std::string> Problem::controller_names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : controller_nodes_) n.push_back(k);
  return n;
}

std::unique_ptr<Controller> Problem::make_named_controller(const std::string& name) const {
  for (const auto& [k, n] : controller_nodes_)
    if (k == name) return registry_->make_controller(*this, n.detached());
  throw Error(fmt::format("unknown controller '{}' (this problem declares: {}; or use constant:..., policy:FILE)", name,
                          fmt::join(controller_names(), ", ")));
}

std::string Problem::controller_type(const std::string& name) const {
  for (const auto& [k, n] : controller_nodes_)
    if (k == name) return n.peek("type").value_or("");
  throw Error(
      fmt::format("unknown controller '{}' (this problem declares: {})", name, fmt::join(controller_names(), ", ")));
}

std::string Problem::controller_family(const std::string& name) const {
  for (const auto& [k, n] : controller_nodes_)
    if (k == name) {
      if (auto f = n.peek("family")) return *f;
      return n.peek("sensor") ? n.peek("type").value_or(k) : k;
    }
  throw Error(
      fmt::format("unknown controller '{}' (this problem declares: {})", name, fmt::join(controller_names(), ", ")));
}

std::unique_ptr<Solver> Problem::make_solver() const {
  if (!solver_node_) throw Error(fmt::format("{}: the problem has no 'solver' section", doc_->file));
  return registry_->make_solver(*this, solver_node_->detached());
}

std::unique_ptr<Solver> Problem::make_solver(const std::string& type) const {
  if (type.empty() || type == solver_type_) return make_solver();
  YAML::Node section(YAML::NodeType::Map);
  section["type"] = type;
  return registry_->make_solver(*this, ConfigNode(section, "solver", doc_).detached());
}

std::string Problem::resolved_yaml() const { return mdp::resolved_yaml(*doc_); }

Episode Problem::make_episode(std::uint64_t seed) const {
  Episode ep;
  ep.x.assign(state_.size(), 0.0);
  ep.prev.assign(state_.size(), 0.0);
  ep.action.assign(initial_action_.begin(), initial_action_.end());
  ep.info.assign(info_names_.size(), 0.0);
  ep.reward_info.assign(reward_info_names_.size(), 0.0);
  ep.terms.assign(term_names_.size(), 0.0);
  ep.sensors.assign(sensors_.size(), 0.0);
  ep.draws.assign(signals_.draw_count(), 0.0);
  ep.signals.assign(signals_.size(), 0.0);
  ep.step_signals.assign(signals_.size(), 0.0);
  ep.rng.reseed(seed);
  return ep;
}

void Problem::reset(Episode& ep, std::span<const double> x0_in) const {
  if (x0_in.size() != state_.size() && x0_in.size() != scenario_size())
    throw Error(fmt::format("start state has {} values, the state space has {}{}", x0_in.size(), state_.size(),
                            signals_.empty() ? "" : fmt::format(" (with the signal draws {})", scenario_size())));
  const auto x0 = x0_in.first(state_.size());
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto& d = state_[i];
    if (!std::isfinite(x0[i])) throw NumericError(fmt::format("start state: {} is {} (not finite)", d.name, x0[i]));
    if (x0[i] < d.min || x0[i] > d.max)
      throw Error(fmt::format("start state: {} = {} is outside [{}, {}]", d.name, x0[i], d.min, d.max));
  }
  std::copy(x0.begin(), x0.end(), ep.x.begin());
  std::copy(x0.begin(), x0.end(), ep.prev.begin());
  if (!signals_.empty()) {
    if (x0_in.size() == scenario_size()) {
      signals_.check_draws(x0_in.subspan(state_.size()));
      std::copy(x0_in.begin() + static_cast<std::ptrdiff_t>(state_.size()), x0_in.end(), ep.draws.begin());
    } else {
      signals_.default_draws(ep.draws);
    }
    signals_.sample(ep.draws, 0.0, ep.signals);
    ep.step_signals = ep.signals;  // same size: no allocation
  }
  std::copy(initial_action_.begin(), initial_action_.end(), ep.action.begin());
  std::fill(ep.info.begin(), ep.info.end(), 0.0);
  std::fill(ep.reward_info.begin(), ep.reward_info.end(), 0.0);
  std::fill(ep.terms.begin(), ep.terms.end(), 0.0);
  ep.reward = 0.0;
  ep.last_action = initial_action_index_;
  ep.t = 0;
  ep.absorbed = false;
  ep.terminated = transition_->is_terminal(ep.x);
}

void Problem::reset_at(Episode& ep, std::span<const double> x0, int t) const {
  if (t < 0 || t > horizon_) throw Error(fmt::format("reset at step {}: outside the episode [0, {}]", t, horizon_));
  reset(ep, x0);
  ep.t = t;
  if (!signals_.empty()) {
    signals_.sample(ep.draws, dt_ * t, ep.signals);
    ep.step_signals = ep.signals;  // same size: no allocation
  }
}

void Problem::non_finite(const Episode& ep, const char* what, const std::string& name, double v) const {
  std::string act;
  for (std::size_t d = 0; d < actions_.dim_count(); ++d)
    act += fmt::format("{}{}={}", d ? "," : "", actions_.dim(d).name, ep.action[d]);
  throw NumericError(fmt::format("step {}: {} '{}' became {} (action {}) — non-finite values are never used", ep.t,
                                 what, name, v, act));
}

StepOutcome Problem::step(Episode& ep, std::size_t a) const {
  if (a >= actions_.size())
    throw Error(fmt::format("action index {} is outside the action set (size {})", a, actions_.size()));
  if (ep.terminated) throw Error(fmt::format("step {}: the episode has terminated; reset it first", ep.t));
  const auto av = actions_.values(a);
  std::copy(av.begin(), av.end(), ep.action.begin());
  ep.last_action = a;
  std::swap(ep.x, ep.prev);                // pointer swap: ep.prev is now the state at the start of this step
  std::swap(ep.signals, ep.step_signals);  // step_signals: the samples at this step's start (held)
  StepOutcome out;
  if (ep.absorbed) {
    std::copy(ep.prev.begin(), ep.prev.end(), ep.x.begin());
    std::fill(ep.info.begin(), ep.info.end(), 0.0);
    std::fill(ep.reward_info.begin(), ep.reward_info.end(), 0.0);
    std::fill(ep.terms.begin(), ep.terms.end(), 0.0);
    ep.terms.back() = oob_penalty_;
    out.reward = oob_penalty_;
    out.absorbed = true;
  } else {
    if (signals_.empty())
      transition_->step(ep.prev, av, ep.x, ep.info, ep.rng);
    else
      transition_->step_with_signals(ep.prev, av, ep.step_signals, ep.x, ep.info, ep.rng);
    for (std::size_t i = 0; i < ep.x.size(); ++i)
      if (!std::isfinite(ep.x[i])) non_finite(ep, "state", state_[i].name, ep.x[i]);
    for (std::size_t i = 0; i < ep.info.size(); ++i)
      if (!std::isfinite(ep.info[i])) non_finite(ep, "info", info_names_[i], ep.info[i]);
    bool left = false;
    for (auto i : oob_dims_)
      if (ep.x[i] < state_[i].min || ep.x[i] > state_[i].max) left = true;
    if (left) {
      ep.absorbed = true;
      std::fill(ep.info.begin(), ep.info.end(), 0.0);
      std::fill(ep.reward_info.begin(), ep.reward_info.end(), 0.0);
      std::fill(ep.terms.begin(), ep.terms.end(), 0.0);
      ep.terms.back() = oob_penalty_;
      out.reward = oob_penalty_;
      out.absorbed = true;
    } else {
      const std::size_t nterms = term_names_.size() - (oob_dims_.empty() ? 0 : 1);  // no allocation per step
      const std::span<double> terms(ep.terms.data(), nterms);
      out.reward = signals_.empty() ? reward_->evaluate(ep.prev, av, ep.x, ep.info, terms, ep.reward_info)
                                    : reward_->evaluate_with_signals(ep.prev, av, ep.x, ep.info, ep.step_signals, terms,
                                                                     ep.reward_info);
      if (!oob_dims_.empty()) ep.terms.back() = 0.0;
      if (!std::isfinite(out.reward)) non_finite(ep, "reward", "reward", out.reward);
      for (std::size_t i = 0; i < nterms; ++i)
        if (!std::isfinite(ep.terms[i])) non_finite(ep, "reward term", term_names_[i], ep.terms[i]);
      for (std::size_t i = 0; i < ep.reward_info.size(); ++i)
        if (!std::isfinite(ep.reward_info[i])) non_finite(ep, "reward info", reward_info_names_[i], ep.reward_info[i]);
    }
  }
  ++ep.t;
  if (!signals_.empty()) {
    if (ep.hold_signals)
      std::copy(ep.step_signals.begin(), ep.step_signals.end(), ep.signals.begin());
    else
      signals_.sample(ep.draws, dt_ * ep.t, ep.signals);
  }
  ep.reward = out.reward;
  out.terminated = !ep.absorbed && transition_->is_terminal(ep.x);
  ep.terminated = out.terminated;
  out.truncated = !out.terminated && ep.t >= horizon_;
  return out;
}

Observation Problem::observe(Episode& ep) const {
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    ep.sensors[i] = signals_.empty() ? sensors_[i]->read(ep.x, ep.action)
                                     : sensors_[i]->read_with_signals(ep.x, ep.action, ep.signals);
    if (!std::isfinite(ep.sensors[i]))
      throw NumericError(fmt::format("step {}: sensor '{}' read {} — non-finite values are never used", ep.t,
                                     sensor_names_[i], ep.sensors[i]));
  }
  return Observation{ep.x, ep.sensors, ep.action, ep.t, ep.signals, ep.draws};
}

double Problem::signal(const Episode& ep, const MetricSpec& m) const {
  using Src = MetricSpec::Source;
  switch (m.source) {
    case Src::state:
      return ep.x[m.index];
    case Src::action:
      return ep.action[m.index];
    case Src::info:
      return ep.info[m.index];
    case Src::reward_info:
      return ep.reward_info[m.index];
    case Src::term:
      return ep.terms[m.index];
    case Src::reward:
      return ep.reward;
    case Src::signal:
      return ep.step_signals[m.index];
  }
  return ep.reward;
}

}  // namespace mdp
