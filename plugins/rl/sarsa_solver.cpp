// The `sarsa-lambda` solver: configuration, the training loop with its epsilon schedule, learning
// curve, checkpoints and resume, and the policy file it writes.
#include <chrono>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/plugins/rl/checkpoint.hpp"
#include "mdp/plugins/rl/sarsa.hpp"
#include "mdp/registry.hpp"

namespace mdp::rl {

SarsaConfig SarsaConfig::read(const Problem& p, const ConfigNode& n) {
  SarsaConfig c;
  c.tiles = read_tiling_groups(n, "tiles", p.state_space(), p.actions());
  c.episodes = static_cast<long>(n.integer("episodes", 1000, Range{1, 1e12}));
  c.alpha_raw = n.number("alpha", 0.1, Range::positive());
  c.alpha_per_tiling = n.boolean("alpha_per_tiling", false);
  c.settings.lambda = n.number("lambda", 0.9, Range::unit());
  c.settings.gamma = n.number("gamma", p.discount(), Range::unit());
  c.traces = n.choice("traces", {"replacing", "accumulating"}, "replacing");
  c.settings.accumulating = c.traces == "accumulating";
  c.epsilon = n.number("epsilon", 0.1, Range::unit());
  if (n.has("epsilon_until_episode")) {
    if (n.has("epsilon_until")) n.fail("epsilon_until_episode", "give either epsilon_until (a fraction) or epsilon_until_episode, not both");
    c.epsilon_until_episode = static_cast<long>(n.integer("epsilon_until_episode", Range{0, 1e12}));
  } else {
    c.epsilon_until = n.number("epsilon_until", 0.95, Range::unit());
  }
  c.epsilon_after = n.number("epsilon_after", 0.0, Range::unit());
  c.eval_every = static_cast<long>(n.integer("eval_every", 0, Range{0, 1e12}));
  c.settings.max_abs = n.number("divergence_bound", 1e9, Range::positive());
  c.settings.init = n.number("initial_weight", 0.0);
  std::size_t tilings = 0;
  for (const auto& g : c.tiles) tilings += g.tilings;
  c.settings.alpha = c.alpha_per_tiling ? c.alpha_raw / static_cast<double>(tilings) : c.alpha_raw;
  return c;
}

long SarsaConfig::epsilon_switch() const {
  if (epsilon_until_episode >= 0) return epsilon_until_episode;
  return std::lround(epsilon_until * static_cast<double>(episodes));
}

std::string SarsaConfig::describe() const {
  std::size_t tilings = 0;
  for (const auto& g : tiles) tilings += g.tilings;
  return fmt::format("sarsa-lambda: {} tilings in {} groups, alpha {:g}{} (per weight {:g}), gamma {:g}, lambda {:g}, "
                     "{} traces, epsilon {:g} for episodes < {} then {:g}, {} episodes",
                     tilings, tiles.size(), alpha_raw, alpha_per_tiling ? "/tilings" : "", settings.alpha,
                     settings.gamma, settings.lambda, traces, epsilon, epsilon_switch(), epsilon_after, episodes);
}

// --- checkpoints ----------------------------------------------------------------------------------

std::string checkpoint_bytes(const Checkpoint& c) {
  BinaryWriter w;
  w.bytes().append(checkpoint_magic, 8);
  w.put<std::uint32_t>(1);
  w.put<std::uint64_t>(c.space_hash);
  w.put<std::uint64_t>(c.fingerprint);
  w.put<std::int64_t>(c.episodes);
  w.put<std::int64_t>(c.stats.steps);
  w.put<std::int64_t>(c.stats.greedy);
  w.put<std::int64_t>(c.stats.rebases);
  for (const auto& r : c.rngs)
    for (auto v : r) w.put<std::uint64_t>(v);
  w.put<double>(c.return_sum);
  w.put<std::int64_t>(c.return_count);
  w.put_string(c.curve);
  w.put_array<double>(c.weights);
  std::string bytes = std::move(w.bytes());
  append_crc(bytes);
  return bytes;
}

Checkpoint parse_checkpoint(std::string_view bytes, const std::string& file, std::size_t expected_weights) {
  if (bytes.size() < 8 || bytes.compare(0, 8, std::string_view(checkpoint_magic, 8)) != 0)
    throw Error(fmt::format("{}: not a training checkpoint (bad magic bytes)", file));
  std::string_view body;
  if (!check_crc(bytes, body))
    throw Error(fmt::format("{}: corrupt checkpoint (checksum mismatch: truncated or modified)", file));
  BinaryReader r(body.substr(8), file);
  Checkpoint c;
  if (r.get<std::uint32_t>("version") != 1) r.fail("version", "unsupported checkpoint version");
  c.space_hash = r.get<std::uint64_t>("space hash");
  c.fingerprint = r.get<std::uint64_t>("fingerprint");
  c.episodes = r.get<std::int64_t>("episodes");
  c.stats.steps = r.get<std::int64_t>("steps");
  c.stats.greedy = r.get<std::int64_t>("greedy steps");
  c.stats.rebases = r.get<std::int64_t>("rebases");
  if (c.episodes < 0 || c.stats.steps < 0) r.fail("episodes", "negative count");
  for (auto& g : c.rngs)
    for (auto& v : g) v = r.get<std::uint64_t>("generator state");
  c.return_sum = r.get<double>("return sum");
  c.return_count = r.get<std::int64_t>("return count");
  c.curve = r.get_string("learning curve", std::size_t{1} << 30);
  c.weights = r.get_array<double>("weights", TileCoder::max_features);
  if (c.weights.size() != expected_weights)
    r.fail("weights", fmt::format("{} weights, this configuration needs {}", c.weights.size(), expected_weights));
  if (r.remaining() != 0) r.fail("end", "unexpected bytes after the weights");
  for (double v : c.weights)
    if (!std::isfinite(v)) r.fail("weights", "non-finite weight");
  return c;
}

// --- the solver -----------------------------------------------------------------------------------

SarsaLambdaSolver::SarsaLambdaSolver(const Problem& p, const ConfigNode& n)
    : cfg_(SarsaConfig::read(p, n)), fingerprint_(fnv1a(resolved_yaml(p.config()))) {
  TileCoder check(cfg_.tiles, p.state_space(), p.actions());  // fail at load time, not at train time
}

ParameterSet SarsaLambdaSolver::parameters() const {
  ParameterSet s;
  s.add({"alpha", cfg_.alpha_raw, 0.0, 10.0, false, "step size (see alpha_per_tiling)"});
  s.add({"lambda", cfg_.settings.lambda, 0.0, 1.0, false, "trace decay"});
  s.add({"gamma", cfg_.settings.gamma, 0.0, 1.0, false, "discount"});
  s.add({"epsilon", cfg_.epsilon, 0.0, 1.0, false, "exploration rate until the switch"});
  s.add({"episodes", static_cast<double>(cfg_.episodes), 1.0, 1e12, true, "training episodes"});
  return s;
}

namespace {

std::string curve_header(const Problem& p) {
  std::string h = "episode,epsilon,train_return";
  for (const auto& f : figure_names(p)) h += fmt::format(",{}_mean,{}_ci95", f, f);
  return h + "\n";
}

}  // namespace

SolveResult SarsaLambdaSolver::solve(const Problem& p, const SolveOptions& o, const SolveHooks& hooks) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t base = derive_seed(p.solver_seed(), o.seed);
  Rng starts(derive_seed(base, 1)), explore(derive_seed(base, 2));
  Episode ep = p.make_episode(derive_seed(base, 3));
  SarsaLearner learner(p, TileCoder(cfg_.tiles, p.state_space(), p.actions()), cfg_.settings);
  const std::uint64_t fingerprint = fingerprint_ ^ derive_seed(o.seed, 0x5eed);
  const long total = cfg_.episodes;
  const long eval_every = o.eval_every > 0 ? o.eval_every : cfg_.eval_every > 0 ? cfg_.eval_every : std::max(1L, total / 50);
  const bool write = !o.out_dir.empty();
  const auto ckpt_file = o.out_dir / "checkpoint.bin", curve_file = o.out_dir / "learning_curve.csv";

  long done = 0;
  double ret_sum = 0.0;
  long ret_count = 0;
  std::string curve = curve_header(p);
  std::error_code ec;
  if (o.resume && write && std::filesystem::exists(ckpt_file, ec)) {
    const auto c = parse_checkpoint(read_file(ckpt_file), ckpt_file.string(), learner.coder().size());
    if (c.space_hash != p.space_hash())
      throw Error(fmt::format("{}: this checkpoint belongs to a problem with other state and action spaces", ckpt_file.string()));
    if (c.fingerprint != fingerprint)
      throw Error(fmt::format("{}: this checkpoint was written with another configuration or seed (resolved settings "
                              "differ); resume with the same problem file, --set values and --seed, or use another --out",
                              ckpt_file.string()));
    if (c.episodes > total) throw Error(fmt::format("{}: checkpoint is past the end of this run", ckpt_file.string()));
    learner.set_weights(c.weights);
    learner.set_stats(c.stats);
    starts.set_state(c.rngs[0]);
    explore.set_state(c.rngs[1]);
    ep.rng.set_state(c.rngs[2]);
    done = c.episodes;
    ret_sum = c.return_sum;
    ret_count = c.return_count;
    curve = c.curve;
  }

  auto save_checkpoint = [&] {
    if (!write) return;
    Checkpoint c;
    c.space_hash = p.space_hash();
    c.fingerprint = fingerprint;
    c.episodes = done;
    c.stats = learner.stats();
    c.rngs = {starts.state(), explore.state(), ep.rng.state()};
    c.return_sum = ret_sum;
    c.return_count = ret_count;
    c.curve = curve;
    c.weights = learner.weights();
    write_atomic(ckpt_file, checkpoint_bytes(c));
  };
  auto snapshot = [&] { return std::make_shared<const QFunction>(QFunction{learner.coder(), learner.weights()}); };

  std::string status;
  std::vector<double> x0(p.state_space().size());
  SolveResult result;
  const long first = done;
  while (done < total) {
    if (hooks.stop && hooks.stop->load()) {
      save_checkpoint();
      result.interrupted = true;
      break;
    }
    const double eps = cfg_.epsilon_at(done);
    p.sample_start(starts, x0);
    ret_sum += learner.run_episode(ep, x0, eps, explore);
    ++ret_count;
    ++done;
    if (done % eval_every == 0 || done == total) {
      GreedyPolicy pol(snapshot());
      const auto s = evaluate(p, pol, "sarsa-lambda", p.test_scenarios(), o.threads);
      std::string row = fmt::format("{},{},{}", done, eps, ret_sum / static_cast<double>(ret_count));
      for (const auto& a : s.aggregates) row += fmt::format(",{},{}", a.mean, a.ci95);
      curve += row + "\n";
      ret_sum = 0.0;
      ret_count = 0;
      const auto &mr = s.at("mean_reward"), &rt = s.at("return");
      status = fmt::format("eval@{}: mean_reward {:.4g} ±{:.2g}, return {:.4g} ±{:.2g}", done, mr.mean, mr.ci95,
                           rt.mean, rt.ci95);
      if (write) write_atomic(curve_file, curve);
    }
    if (o.checkpoint_every > 0 && done % o.checkpoint_every == 0 && done < total) save_checkpoint();
    if (hooks.progress) hooks.progress(done, total, status);
  }
  result.episodes = done;
  result.env_steps = learner.stats().steps;
  auto q = snapshot();
  if (write && !result.interrupted) {
    result.policy_file = o.out_dir / "policy.bin";
    save_policy(result.policy_file, p, *q, cfg_.describe() + fmt::format(", seed {}", o.seed));
  }
  result.policy = std::make_unique<GreedyPolicy>(std::move(q));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  (void)first;
  return result;
}

void register_sarsa(Registry& r) {
  r.add_solver("sarsa-lambda",
               "Sarsa(lambda) with tile coding over state and action, exact lazy replacing/accumulating traces",
               [](const Problem& p, const ConfigNode& n) { return std::make_unique<SarsaLambdaSolver>(p, n); });
  r.add_policy_loader(std::string(policy_magic, 8), "tile-coded Q-function (sarsa-lambda), greedy policy",
                      [](const Problem& p, const std::filesystem::path& f) {
                        return std::make_unique<GreedyPolicy>(load_policy_file(p, f));
                      });
}

}  // namespace mdp::rl
