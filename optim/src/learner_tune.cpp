// Successive halving over a learning solver's search space (learner_tune.hpp).
#include "mdp/optim/learner_tune.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mdp/error.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/parallel.hpp"

namespace mdp::optim {
namespace {

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The value the problem file gives KEY of its solver section, as resolved (defaults included): a
/// scalar as written, a map or list as flow YAML (which a --set reads back as the same node).
std::string current_value(const Problem& p, const std::string& key) {
  YAML::Node n = YAML::Clone(p.config().resolved["solver"]);
  std::size_t from = 0;
  while (n && from <= key.size()) {
    const auto dot = std::min(key.find('.', from), key.size());
    const auto seg = key.substr(from, dot - from);
    n = n.IsSequence() ? n[std::stoul(seg)] : n[seg];
    from = dot + 1;
  }
  if (!n) throw Error(fmt::format("solver.tune.{}: the solver section has no value for it", key));
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter flow;  // a map or list (e.g. a tiling group's variables, a choice among layouts), as one line
  flow << YAML::Flow << n;
  return flow.c_str();
}

std::vector<SearchPoint> draw_settings(const Problem& base, const LearnerTuneOptions& o) {
  const auto& dims = base.solver_search_space();
  std::vector<SearchPoint> s(1);
  for (const auto& d : dims) s[0].emplace_back(d.key, current_value(base, d.key));
  Rng rng(derive_seed(o.seed, 0x5e7));
  while (static_cast<int>(s.size()) < o.first_rung) s.push_back(sample_point(dims, rng));
  return s;
}

struct TrialContext {
  const ProblemLoader& load;
  const std::vector<std::vector<double>>& scenarios;
  const LearnerTuneOptions& options;
};

LearnerTrial run_trial(const TrialContext& c, const SearchPoint& point, std::size_t setting, int rung, long episodes) {
  LearnerTrial t;
  t.setting = setting;
  t.rung = rung;
  t.episodes = episodes;
  auto extra = point_overrides("solver", point);
  extra.push_back(parse_override(fmt::format("solver.episodes={}", episodes)));
  const auto problem = c.load(extra);
  auto solver = problem->make_solver();
  SolveOptions so;
  so.seed = trial_seed(c.options, setting);
  so.eval_every = episodes;  // the solver measures itself once, at the end, on the same scenarios
  so.eval_scenarios = &c.scenarios;
  SolveHooks hooks;
  hooks.stop = c.options.stop;
  const double cpu0 = thread_cpu();
  try {
    auto res = solver->solve(*problem, so, hooks);
    if (is_interrupted(res.status)) throw Error("interrupted");
    const auto s = evaluate(*problem, *res.policy, "trial", c.scenarios, 1);
    const auto& objective = problem->objective();
    t.score = objective.score(s.at(objective.figure).mean);
    const double steps = s.at("steps").mean * static_cast<double>(c.scenarios.size());
    t.env_steps = res.env_steps + 2 * std::llround(steps);  // the solver's own measurement and ours
  } catch (const NumericError& e) {
    t.diverged = true;
    t.error = e.what();
    t.score = -std::numeric_limits<double>::infinity();
  }
  t.cpu_seconds = thread_cpu() - cpu0;
  return t;
}

/// The settings of the best `keep` trials of a rung (ties: the lower setting). A diverged setting
/// goes on only when every one diverged (then the first, so the search still ends with a result).
std::vector<std::size_t> promote(const std::vector<LearnerTrial>& rung, std::size_t keep) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < rung.size(); ++i)
    if (!rung[i].diverged) order.push_back(i);
  if (order.empty()) order.push_back(0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rung[a].score > rung[b].score; });
  std::vector<std::size_t> next;
  for (std::size_t i = 0; i < std::min(keep, order.size()); ++i) next.push_back(rung[order[i]].setting);
  std::sort(next.begin(), next.end());
  return next;
}

}  // namespace

std::vector<long> rung_episodes(long max_episodes, const LearnerTuneOptions& o) {
  if (o.first_rung < 1 || o.eta < 2 || o.rungs < 1)
    throw Error(
        fmt::format("tuning: first rung {} (>= 1), eta {} (>= 2), rungs {} (>= 1)", o.first_rung, o.eta, o.rungs));
  std::vector<long> b;
  for (int r = 0; r < o.rungs; ++r) {
    const long e = std::llround(static_cast<double>(max_episodes) / std::pow(o.eta, o.rungs - 1 - r));
    if (e < 1)
      throw Error(fmt::format("tuning: {} episodes are too few for {} rungs of eta {}", max_episodes, o.rungs, o.eta));
    b.push_back(e);
  }
  return b;
}

std::uint64_t trial_seed(const LearnerTuneOptions& o, std::size_t setting) {
  return derive_seed(o.seed, 1000 + setting);
}

long planned_trainings(const LearnerTuneOptions& o) {
  long total = 0;
  for (long k = o.first_rung, r = 0; r < o.rungs; ++r, k = (k + o.eta - 1) / o.eta) total += k;
  return total;
}

LearnerTuneResult tune_learner(const Problem& base, const ProblemLoader& load, const LearnerTuneOptions& o) {
  if (base.solver_search_space().empty())
    throw Error(fmt::format("{}: no solver.tune section: nothing to tune (docs/tuning.md)", base.config().file));
  const auto t0 = std::chrono::steady_clock::now();
  LearnerTuneResult r;
  r.solver = base.solver_type();
  r.score_figure = base.objective().figure;
  r.settings = draw_settings(base, o);
  const long max_episodes = o.max_episodes > 0 ? o.max_episodes : std::stol(current_value(base, "episodes"));
  const auto budgets = rung_episodes(max_episodes, o);
  const auto& train = base.train_scenarios();
  const std::size_t n = o.train_scenarios > 0 ? std::min<std::size_t>(o.train_scenarios, train.size()) : train.size();
  const std::vector<std::vector<double>> scenarios(train.begin(), train.begin() + static_cast<long>(n));
  r.train_scenarios = static_cast<long>(n);
  const TrialContext ctx{load, scenarios, o};
  std::vector<std::size_t> alive(r.settings.size());
  std::iota(alive.begin(), alive.end(), 0);
  const long total = planned_trainings(o);
  long done = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (int rung = 0; rung < static_cast<int>(budgets.size()); ++rung) {
    const auto trial = [&](std::size_t i) {
      return run_trial(ctx, r.settings[alive[i]], alive[i], rung, budgets[static_cast<std::size_t>(rung)]);
    };
    std::vector<LearnerTrial> trials(alive.size());
    if (o.run_trials)
      trials = o.run_trials(alive.size(), trial);
    else
      parallel_for(alive.size(), o.threads, [&](std::size_t i, int) { trials[i] = trial(i); });
    if (trials.size() != alive.size()) throw Error("tuning: the trial runner returned the wrong number of trials");
    for (const auto& t : trials) {
      r.env_steps += t.env_steps;
      r.cpu_seconds += t.cpu_seconds;
      best = std::max(best, t.score);
      if (o.progress) o.progress(++done, total, best);
    }
    r.trials.insert(r.trials.end(), trials.begin(), trials.end());
    if (o.stop()) {
      r.status = o.stop.status();
      break;
    }
    const auto keep = static_cast<std::size_t>((alive.size() + static_cast<std::size_t>(o.eta) - 1) /
                                               static_cast<std::size_t>(o.eta));
    alive = rung + 1 < static_cast<int>(budgets.size()) ? promote(trials, std::max<std::size_t>(1, keep))
                                                        : promote(trials, 1);
  }
  r.trainings = static_cast<long>(r.trials.size());
  r.best = alive.front();
  for (const auto& t : r.trials)
    if (t.setting == r.best) r.best_score = t.score;  // (its last, longest training)
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void write_tuned_solver(const std::filesystem::path& file, const LearnerTuneResult& r, const LearnerTuneOptions& o) {
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "solver" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : r.settings[r.best]) y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap << YAML::Key << "trials" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : r.trials) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "rung" << YAML::Value << t.rung << YAML::Key << "episodes"
      << YAML::Value << t.episodes << YAML::Key << "setting" << YAML::Value << t.setting << YAML::Key << "score";
    if (t.diverged)
      y << YAML::Value << "diverged";
    else
      y << YAML::Value << fmt::format("{}", t.score);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::Key << "settings" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : r.settings) {
    y << YAML::Flow << YAML::BeginMap;
    for (const auto& [k, v] : s) y << YAML::Key << k << YAML::Value << v;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
  std::string budgets;
  for (long e : rung_episodes(r.trials.empty() ? 1 : r.trials.back().episodes, o)) budgets += fmt::format(" {}", e);
  const auto head = fmt::format(
      "# mdp tune --solver {}: successive halving over solver.tune, {} settings (setting 0: the file's own), eta {}, "
      "rungs of{} episodes, seed {};\n# score: the greedy policy's {}, averaged over {} training scenarios. Best: "
      "setting {}, score {}{}.\n# Apply with `mdp train PROBLEM --tuned THIS_FILE` (or --set solver.KEY=VALUE).\n",
      r.solver, r.settings.size(), o.eta, budgets, o.seed, r.score_figure, r.train_scenarios, r.best, r.best_score,
      r.status == SolveStatus::completed ? "" : fmt::format(" (stopped: {})", to_string(r.status)));
  write_atomic(file, head + y.c_str() + "\n");
}

void write_learner_tune_cost(const std::filesystem::path& file, const LearnerTuneResult& r) {
  write_atomic(file, fmt::format("{{\n  \"env_steps\": {},\n  \"trainings\": {},\n  \"cpu_seconds\": {},\n"
                                 "  \"wall_seconds\": {}\n}}\n",
                                 r.env_steps, r.trainings, r.cpu_seconds, r.wall_seconds));
}

std::vector<Override> read_tuned_solver(const std::filesystem::path& file) {
  const auto root = ConfigNode::load_file(file);
  const auto solver = root.child("solver");
  std::vector<Override> out;
  for (const auto& k : solver.keys()) out.push_back(parse_override(fmt::format("solver.{}={}", k, solver.string(k))));
  return out;
}

}  // namespace mdp::optim
