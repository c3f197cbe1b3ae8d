// The shared training loop of the tile-coded learning solvers (see training.hpp) and the checkpoint
// file.
#include "mdp/rl/training.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"

namespace mdp::rl {

double thread_cpu_seconds() noexcept {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// --- checkpoints ----------------------------------------------------------------------------------

std::string checkpoint_bytes(const Checkpoint& c, std::uint32_t version) {
  if (version == 0) version = c.memory.empty() ? checkpoint_version : checkpoint_memory_version;
  if (version < 1 || version > 3 || (version < 3 && !c.memory.empty()))
    throw Error(fmt::format("checkpoint version {} cannot be written", version));
  BinaryWriter w;
  w.bytes().append(checkpoint_magic, 8);
  w.put<std::uint32_t>(version);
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
  if (version >= 2) {
    w.put_string(c.timing);
    w.put<double>(c.cpu_seconds);
    w.put<double>(c.wall_seconds);
  }
  w.put_array<double>(c.weights);
  if (version >= 3) w.put_string(c.memory);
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
  c.version = r.get<std::uint32_t>("version");
  if (c.version < 1 || c.version > 3) r.fail("version", "unsupported checkpoint version");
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
  if (c.version >= 2) {
    c.timing = r.get_string("timing", std::size_t{1} << 30);
    c.cpu_seconds = r.get<double>("cpu seconds");
    c.wall_seconds = r.get<double>("wall seconds");
    if (!(c.cpu_seconds >= 0 && c.wall_seconds >= 0 && std::isfinite(c.cpu_seconds) && std::isfinite(c.wall_seconds)))
      r.fail("cpu seconds", "negative or non-finite time");
  }
  c.weights = r.get_array<double>("weights", TileCoder::max_features);
  if (c.weights.size() != expected_weights)
    r.fail("weights", fmt::format("{} weights, this configuration needs {}", c.weights.size(), expected_weights));
  if (c.version >= 3) c.memory = r.get_string("tile memory", std::size_t{1} << 36);
  if (r.remaining() != 0) r.fail("end", "unexpected bytes after the weights");
  for (double v : c.weights)
    if (!std::isfinite(v)) r.fail("weights", "non-finite weight");
  return c;
}

// --- the loop -------------------------------------------------------------------------------------

namespace {

/// The training plants of solver.plant_variation (none without it). Trainings run side by side
/// (compare's pool) and Problem::with_overrides is one build at a time, so the builds take turns.
std::vector<std::shared_ptr<const Problem>> randomised_plants(const Problem& p, const LearningConfig& cfg,
                                                              std::uint64_t seed) {
  if (cfg.plant_count <= 0) return {};
  static std::mutex one_build_at_a_time;
  std::lock_guard lock(one_build_at_a_time);
  return perturbed_plants(p, cfg.plant_level, static_cast<std::size_t>(cfg.plant_count), seed);
}

constexpr const char* memory_header = "episode,env_steps,group,memory,rows,stored,lookups,collisions\n";

// The rows of tile_memory.csv for the learner's `memory:` groups at this point of the run.
std::string memory_rows(long episode, const TdLearner& l) {
  std::string out;
  for (const auto& c : l.memory().counts())
    out += fmt::format("{},{},{},{},{},{},{},{}\n", episode, l.stats().steps, c.group, c.memory, c.rows, c.stored,
                       c.lookups, c.collisions);
  return out;
}

// The header and the rows of a CSV text whose first column (the episode) is at most `episode`: a
// resumed run keeps the rows up to its checkpoint, as the learning curve does.
std::string rows_up_to(const std::string& csv, long episode) {
  std::string out;
  std::size_t at = 0;
  for (bool header = true; at < csv.size(); header = false) {
    const auto end = std::min(csv.find('\n', at), csv.size());
    const std::string line = csv.substr(at, end - at);
    if (header || std::atol(line.c_str()) <= episode) out += line + "\n";
    at = end + 1;
  }
  return out;
}

std::string memory_bytes(const TileMemory& m) {
  if (m.empty()) return {};
  BinaryWriter w;
  m.write(w);
  return std::move(w.bytes());
}

}  // namespace

SolveResult train_learner(const Problem& p, const SolveOptions& o, const SolveHooks& hooks, const TrainingSpec& spec,
                          TdLearner& learner) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  const LearningConfig& cfg = *spec.config;
  const std::uint64_t base = derive_seed(p.solver_seed(), o.seed);
  Rng starts(derive_seed(base, 1)), explore(derive_seed(base, 2));
  Episode ep = p.make_episode(derive_seed(base, 3));
  const std::uint64_t fingerprint = spec.fingerprint ^ derive_seed(o.seed, 0x5eed);
  const long total = cfg.episodes;
  const long eval_every = o.eval_every > 0     ? o.eval_every
                          : cfg.eval_every > 0 ? cfg.eval_every
                                               : std::max(1L, total / 50);
  const bool write = !o.out_dir.empty();
  // (tile_memory.csv: the learner's own diagnostics of its index tables, beside its checkpoint)
  const auto ckpt_file = o.out_dir / "checkpoint.bin", memory_file = o.out_dir / "tile_memory.csv";

  long done = 0;
  double ret_sum = 0.0;
  long ret_count = 0;
  // The curve and timings are data (SolveResult::log, reported through hooks.on_evaluation): the
  // front ends write their files. The checkpoint keeps them in their CSV form.
  TrainingLog log{LearningCurve({"epsilon", "train_return"}, p), {}};
  std::string memory_csv = memory_header;
  double cpu_before = 0.0, wall_before = 0.0;  // recorded by the resumed checkpoint
  std::error_code ec;
  if (o.resume && write && std::filesystem::exists(ckpt_file, ec)) {
    const auto c = parse_checkpoint(read_file(ckpt_file), ckpt_file.string(), learner.coder().size());
    if (c.space_hash != p.space_hash())
      throw Error(fmt::format("{}: this checkpoint belongs to a problem with other state and action spaces",
                              ckpt_file.string()));
    if (c.fingerprint != fingerprint)
      throw Error(
          fmt::format("{}: this checkpoint was written with another configuration or seed (or another solver: "
                      "resolved settings differ); resume with the same problem file, --solver, --set values and "
                      "--seed, or use another --out",
                      ckpt_file.string()));
    if (c.episodes > total) throw Error(fmt::format("{}: checkpoint is past the end of this run", ckpt_file.string()));
    learner.set_weights(c.weights);
    if (!learner.memory().empty()) {
      if (c.memory.empty())
        throw Error(fmt::format("{}: this checkpoint has no tile memory (an older file?); use another --out",
                                ckpt_file.string()));
      BinaryReader mr(c.memory, ckpt_file.string());
      learner.set_memory(TileMemory::read(mr, learner.coder()));
      if (std::filesystem::exists(memory_file, ec)) memory_csv = rows_up_to(read_file(memory_file), c.episodes);
    }
    learner.set_stats(c.stats);
    starts.set_state(c.rngs[0]);
    explore.set_state(c.rngs[1]);
    ep.rng.set_state(c.rngs[2]);
    done = c.episodes;
    ret_sum = c.return_sum;
    ret_count = c.return_count;
    log.curve = LearningCurve::parse(c.curve, ckpt_file.string() + " (its learning curve)");
    if (!c.timing.empty())  // a version-1 checkpoint: the earlier rows are unknown
      log.timing = parse_timing_csv(c.timing, ckpt_file.string() + " (its timings)");
    cpu_before = c.cpu_seconds;
    wall_before = c.wall_seconds;
  }
  auto cpu_now = [&] { return cpu_before + (thread_cpu_seconds() - cpu0); };
  auto wall_now = [&] {
    return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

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
    c.curve = log.curve.csv();
    c.timing = timing_csv(log.timing);
    c.cpu_seconds = cpu_now();
    c.wall_seconds = wall_now();
    c.weights = learner.weights();
    c.memory = memory_bytes(learner.memory());
    write_atomic(ckpt_file, checkpoint_bytes(c));
  };
  auto snapshot = [&] {
    return std::make_shared<const QFunction>(
        QFunction{learner.coder(), learner.weights(), learner.features(), FeatureScope::of(p), learner.memory()});
  };

  std::string status;
  std::vector<double> x0(p.scenario_size());  // with the signal draws, when the problem has signals
  SolveResult result;
  // Domain randomisation: the plants are drawn from the run's seed; an episode's plant from its
  // index alone, so a resumed run meets the same plants.
  const auto plants = randomised_plants(p, cfg, derive_seed(base, 4));
  const std::uint64_t plant_pick = derive_seed(base, 5);
  while (done < total) {
    if (hooks.stop()) {
      save_checkpoint();
      result.status = hooks.stop.status();
      break;
    }
    const double eps = cfg.epsilon_at(done);
    // Both per episode, at its start; a constant alpha stays the learner's own settings.alpha.
    if (cfg.alpha.kind != Schedule::Kind::constant) learner.set_alpha(cfg.alpha_at(done));
    p.sample_start(starts, x0);
    if (!plants.empty())
      learner.set_plant(*plants[derive_seed(plant_pick, static_cast<std::uint64_t>(done)) % plants.size()]);
    ret_sum += learner.run_episode(ep, x0, eps, explore);
    ++ret_count;
    ++done;
    if (done % eval_every == 0 || done == total) {
      GreedyPolicy pol(snapshot());
      const auto s = evaluate(p, pol, spec.name, o.eval_scenarios ? *o.eval_scenarios : p.test_scenarios(), o.threads);
      const double own[] = {eps, ret_sum / static_cast<double>(ret_count)};
      log.curve.add(done, own, s);
      ret_sum = 0.0;
      ret_count = 0;
      // The time of a row includes its evaluation (on this thread with threads = 1).
      log.timing.push_back({done, learner.stats().steps, cpu_now(), wall_now()});
      const auto &mr = s.at("mean_reward"), &rt = s.at("return");
      status = fmt::format("eval@{}: mean_reward {:.4g} ±{:.2g}, return {:.4g} ±{:.2g}", done, mr.mean, mr.ci95,
                           rt.mean, rt.ci95);
      if (!learner.memory().empty()) {
        memory_csv += memory_rows(done, learner);
        if (write) write_atomic(memory_file, memory_csv);
      }
      if (hooks.on_evaluation) hooks.on_evaluation(log);
    }
    if (o.checkpoint_every > 0 && done % o.checkpoint_every == 0 && done < total) save_checkpoint();
    if (hooks.progress) hooks.progress(done, total, status);
  }
  learner.set_plant(p);  // (the plants go out of scope here)
  result.episodes = done;
  result.env_steps = learner.stats().steps;
  auto q = snapshot();
  if (write && result.status == SolveStatus::completed) {
    result.policy_file = o.out_dir / "policy.bin";
    save_policy(result.policy_file, p, *q, spec.description + fmt::format(", seed {}", o.seed));
  }
  result.policy = std::make_unique<GreedyPolicy>(std::move(q));
  result.log = std::move(log);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace mdp::rl
