// Issue 7, item 4: SIGKILL `mdp train` at random moments; after every kill the checkpoint on disk
// is readable, at most one checkpoint interval of work is lost, and resuming ends byte-identical
// to the uninterrupted run.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <sstream>
#include <thread>

#include "mdp/io.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rng.hpp"
#include "process.hpp"

using namespace mdp;
using namespace mdp::reliability;

namespace {

constexpr long kEpisodes = 40;
constexpr long kCheckpointEvery = 5;
// Small and quick: a short horizon and test set; the curve is written after every episode, so it
// tells how far a killed run had got.
const std::vector<std::string> kSets = {"solver.episodes=40", "horizon=400", "scenarios.test.count=3"};

std::vector<std::string> train_args(const std::filesystem::path& dir, bool resume) {
  std::vector<std::string> a{"train", mountaincar().string()};
  for (const auto& s : kSets) {
    a.push_back("--set");
    a.push_back(s);
  }
  for (const char* x : {"--eval-every", "1", "--checkpoint-every", "5", "--seed", "7", "--threads", "1", "--quiet"})
    a.push_back(x);
  a.push_back(resume ? "--resume" : "--out");
  a.push_back(dir.string());
  return a;
}

// Episodes listed in the learning curve (the first column of every row after the header).
long curve_episodes(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return 0;
  std::stringstream ss(slurp(file));
  std::string line;
  long last = 0;
  std::getline(ss, line);
  while (std::getline(ss, line))
    if (!line.empty()) last = std::stol(line.substr(0, line.find(',')));
  return last;
}

}  // namespace

TEST(KillAndResume, RandomKillsEndByteIdenticalWithReadableCheckpoints) {
  Registry reg;
  register_all_plugins(reg);
  std::vector<Override> ov;
  for (const auto& s : kSets) ov.push_back(parse_override(s));
  const auto problem = Problem::load(mountaincar(), reg, ov);

  TempDir tmp("kill");
  const auto ref = tmp / "reference";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_mdp(train_args(ref, false), tmp / "reference.log"), 0) << slurp(tmp / "reference.log");
  const auto full = std::chrono::steady_clock::now() - t0;
  const std::string ref_policy = slurp(ref / "policy.bin"), ref_curve = slurp(ref / "learning_curve.csv");
  const std::size_t weights = rl::parse_policy(*problem, ref_policy, "reference").weights.size();
  ASSERT_EQ(curve_episodes(ref / "learning_curve.csv"), kEpisodes);

  const int kills = sanitized() ? 6 : 20;
  const std::uint64_t seed = 20241214;
  Rng rng(seed);
  // Each kill waits until the curve lists a random episode count (0: right at the start, before any
  // checkpoint), then a random part of one episode's time, so kills land anywhere in an episode.
  const double episode_us =
      static_cast<double>(std::chrono::duration_cast<std::chrono::microseconds>(full).count()) / kEpisodes;
  std::vector<long> after_episode(static_cast<std::size_t>(kills)), delays_us(static_cast<std::size_t>(kills));
  for (int k = 0; k < kills; ++k) {
    after_episode[static_cast<std::size_t>(k)] = static_cast<long>(rng.uniform(0.0, kEpisodes - 1.0));
    delays_us[static_cast<std::size_t>(k)] = static_cast<long>(rng.uniform(0.0, 1.0) * episode_us);
  }

  struct Outcome {
    int status = 0;
    long at_kill = 0, checkpointed = 0;
    bool checkpoint_ok = true;
    std::string checkpoint_error;
    int resume_status = 0;
    bool same_policy = false, same_curve = false;
  };
  std::vector<Outcome> out(static_cast<std::size_t>(kills));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k; (k = next.fetch_add(1)) < kills;) {
      auto& o = out[static_cast<std::size_t>(k)];
      const auto dir = tmp / ("kill" + std::to_string(k));
      const auto log = tmp / ("kill" + std::to_string(k) + ".log");
      const long target = after_episode[static_cast<std::size_t>(k)];
      o.status = run_and_kill_after(
          train_args(dir, false), log, [&] { return curve_episodes(dir / "learning_curve.csv") >= target; },
          std::chrono::microseconds(delays_us[static_cast<std::size_t>(k)]));
      o.at_kill = curve_episodes(dir / "learning_curve.csv");
      std::error_code ec;
      if (std::filesystem::exists(dir / "checkpoint.bin", ec)) {
        try {
          o.checkpointed = rl::parse_checkpoint(read_file(dir / "checkpoint.bin"), "checkpoint.bin", weights).episodes;
        } catch (const Error& e) {
          o.checkpoint_ok = false;
          o.checkpoint_error = e.what();
        }
      }
      o.resume_status = run_mdp(train_args(dir, true), log);
      o.same_policy = slurp(dir / "policy.bin") == ref_policy;
      o.same_curve = slurp(dir / "learning_curve.csv") == ref_curve;
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();

  int killed = 0;
  long max_redone = 0;
  for (int k = 0; k < kills; ++k) {
    const auto& o = out[static_cast<std::size_t>(k)];
    SCOPED_TRACE(::testing::Message() << "kill " << k << " at episode " << after_episode[static_cast<std::size_t>(k)]
                                      << " + " << delays_us[static_cast<std::size_t>(k)] << " us (seed " << seed
                                      << "); log " << (tmp / ("kill" + std::to_string(k) + ".log")));
    if (o.status == 128 + SIGKILL)
      ++killed;
    else
      EXPECT_EQ(o.status, 0);  // finished before the kill
    EXPECT_TRUE(o.checkpoint_ok) << o.checkpoint_error;
    // Work lost = episodes done at the kill (at least those in the curve) - episodes checkpointed.
    if (o.status == 128 + SIGKILL) {
      EXPECT_LE(o.at_kill - o.checkpointed, kCheckpointEvery)
          << "done " << o.at_kill << ", checkpoint at " << o.checkpointed;
      max_redone = std::max(max_redone, o.at_kill - o.checkpointed);
    }
    EXPECT_EQ(o.resume_status, 0);
    EXPECT_TRUE(o.same_policy) << "resumed policy.bin differs from the uninterrupted run";
    EXPECT_TRUE(o.same_curve) << "resumed learning_curve.csv differs from the uninterrupted run";
  }
  EXPECT_GE(killed, kills / 2) << "most runs must actually be killed mid-training";
  std::printf(
      "[ figure ] %d of %d runs killed mid-training (reference run %.2f s), all resumed byte-identical; "
      "at most %ld episodes redone (checkpoint every %ld)\n",
      killed, kills, std::chrono::duration<double>(full).count(), max_redone, kCheckpointEvery);
}
