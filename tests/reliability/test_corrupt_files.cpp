// Issue 7, item 5: every truncation and 10^4 random bit flips of a Mountain Car checkpoint and
// policy, and a sample of truncations and flips of a cabin policy, are rejected with a message
// naming the file, never loaded, never a crash; a policy for another problem is refused. The
// bulk runs in-process (the parsers `mdp` uses); a sample goes through `mdp simulate` and
// `mdp train --resume` as a user would hit it.
#include <gtest/gtest.h>

#include "mdp/controller_spec.hpp"
#include "mdp/io.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rng.hpp"
#include "process.hpp"

using namespace mdp;
using namespace mdp::reliability;

namespace {

Registry& registry() {
  static Registry r = [] {
    Registry x;
    register_all_plugins(x);
    return x;
  }();
  return r;
}

std::shared_ptr<const Problem> load(const std::filesystem::path& file, const std::vector<std::string>& sets) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return Problem::load(file, registry(), ov);
}

std::vector<std::string> with_sets(std::vector<std::string> args, const std::vector<std::string>& sets) {
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

const std::vector<std::string> kMcSets = {"solver.episodes=12", "horizon=300", "scenarios.test.count=3"};
const std::vector<std::string> kCabinSets = {"solver.episodes=2", "horizon=20", "scenarios.test.count=2"};

struct Trained {
  std::unique_ptr<TempDir> dir;
  std::shared_ptr<const Problem> problem;
  std::string policy, checkpoint;
};

// One small training per problem, shared by the tests of this file.
const Trained& trained_mc() {
  static const Trained t = [] {
    Trained x;
    x.dir = std::make_unique<TempDir>("corrupt-mc");
    const auto d = *x.dir / "run";
    const int rc = run_mdp(with_sets({"train", mountaincar().string(), "--out", d.string(), "--checkpoint-every", "5",
                                      "--seed", "3", "--threads", "1", "--quiet"},
                                     kMcSets),
                           *x.dir / "train.log");
    if (rc != 0) throw std::runtime_error("training failed: " + slurp(*x.dir / "train.log"));
    x.problem = load(mountaincar(), kMcSets);
    x.policy = read_file(d / "policy.bin");
    x.checkpoint = read_file(d / "checkpoint.bin");
    return x;
  }();
  return t;
}

const Trained& trained_cabin() {
  static const Trained t = [] {
    Trained x;
    x.dir = std::make_unique<TempDir>("corrupt-cabin");
    const auto d = *x.dir / "run";
    const int rc =
        run_mdp(with_sets({"train", cabin().string(), "--out", d.string(), "--seed", "3", "--threads", "1", "--quiet"},
                          kCabinSets),
                *x.dir / "train.log");
    if (rc != 0) throw std::runtime_error("training failed: " + slurp(*x.dir / "train.log"));
    x.problem = load(cabin(), kCabinSets);
    x.policy = read_file(d / "policy.bin");
    return x;
  }();
  return t;
}

std::string flip(std::string b, std::uint64_t bit) {
  b[bit / 8] = static_cast<char>(b[bit / 8] ^ (1 << (bit % 8)));
  return b;
}

// The error of loading `bytes` as a policy of `p` ("" when it loads).
std::string policy_error(const Problem& p, std::string_view bytes, const std::string& name) {
  try {
    rl::parse_policy(p, bytes, name);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

std::string checkpoint_error(std::string_view bytes, std::size_t weights) {
  try {
    rl::parse_checkpoint(bytes, "checkpoint.bin", weights);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(CorruptFiles, IntactFilesLoad) {
  const auto& t = trained_mc();
  const auto q = rl::parse_policy(*t.problem, t.policy, "policy.bin");
  EXPECT_EQ(rl::parse_checkpoint(t.checkpoint, "checkpoint.bin", q.weights.size()).episodes, 10);
  EXPECT_FALSE(trained_cabin().policy.empty());
}

TEST(CorruptFiles, MountainCarPolicyEveryTruncationAndTenThousandFlips) {
  const auto& t = trained_mc();
  for (std::size_t n = 0; n < t.policy.size(); ++n) {
    const auto e = policy_error(*t.problem, std::string_view(t.policy).substr(0, n), "policy.bin");
    ASSERT_NE(e.find("policy.bin"), std::string::npos)
        << "truncated to " << n << " bytes: " << (e.empty() ? "loaded" : e);
  }
  const std::uint64_t seed = 4242;
  Rng rng(seed);
  for (int i = 0; i < 10000; ++i) {
    const auto bit = rng.below(t.policy.size() * 8);
    const auto e = policy_error(*t.problem, flip(t.policy, bit), "policy.bin");
    ASSERT_NE(e.find("policy.bin"), std::string::npos) << "bit " << bit << " (seed " << seed << ", draw " << i << ")";
  }
  EXPECT_NE(policy_error(*t.problem, t.policy + std::string(1, '\0'), "policy.bin"), "");  // trailing bytes
  std::printf("[ figure ] Mountain Car policy (%zu bytes): %zu truncations and 10000 bit flips, all rejected\n",
              t.policy.size(), t.policy.size());
}

TEST(CorruptFiles, MountainCarCheckpointEveryTruncationAndTenThousandFlips) {
  const auto& t = trained_mc();
  const std::size_t w = rl::parse_policy(*t.problem, t.policy, "p").weights.size();
  for (std::size_t n = 0; n < t.checkpoint.size(); ++n) {
    const auto e = checkpoint_error(std::string_view(t.checkpoint).substr(0, n), w);
    ASSERT_NE(e.find("checkpoint.bin"), std::string::npos) << "truncated to " << n << " bytes";
  }
  const std::uint64_t seed = 777;
  Rng rng(seed);
  for (int i = 0; i < 10000; ++i) {
    const auto bit = rng.below(t.checkpoint.size() * 8);
    ASSERT_NE(checkpoint_error(flip(t.checkpoint, bit), w), "")
        << "bit " << bit << " (seed " << seed << ", draw " << i << ")";
  }
  std::printf("[ figure ] Mountain Car checkpoint (%zu bytes): %zu truncations and 10000 bit flips, all rejected\n",
              t.checkpoint.size(), t.checkpoint.size());
}

TEST(CorruptFiles, CabinPolicySampleOfTruncationsAndFlips) {
  const auto& t = trained_cabin();
  const std::size_t n = t.policy.size();
  std::vector<std::size_t> cuts;
  // The cabin policy is megabytes (every parse checksums all of it): a sample, not every length.
  const std::size_t edge = sanitized() ? 16 : 64;
  for (std::size_t k = 0; k < std::min(n, edge); ++k) cuts.push_back(k);      // the header
  for (std::size_t k = 0; k < edge && k < n; ++k) cuts.push_back(n - 1 - k);  // the tail (checksum)
  Rng rng(99);
  for (std::size_t k = 0; k < edge; ++k) cuts.push_back(rng.below(n));  // the weights
  for (auto c : cuts) {
    const auto e = policy_error(*t.problem, std::string_view(t.policy).substr(0, c), "cabin.bin");
    ASSERT_NE(e.find("cabin.bin"), std::string::npos) << "truncated to " << c << " bytes";
  }
  const int flips = sanitized() ? 30 : 150;
  for (int i = 0; i < flips; ++i) {
    const auto bit = rng.below(n * 8);
    ASSERT_NE(policy_error(*t.problem, flip(t.policy, bit), "cabin.bin"), "") << "bit " << bit << " (seed 99)";
  }
  std::printf("[ figure ] cabin policy (%zu bytes): %zu truncations and %d bit flips sampled, all rejected\n", n,
              cuts.size(), flips);
}

TEST(CorruptFiles, TheProgramRejectsCorruptPoliciesWithAMessage) {
  const auto& t = trained_mc();
  TempDir tmp("corrupt-cli");
  Rng rng(5);
  const int samples = sanitized() ? 6 : 20;
  for (int i = 0; i < samples; ++i) {
    const bool truncate = i % 2 == 0;
    const std::string bytes =
        truncate ? t.policy.substr(0, rng.below(t.policy.size())) : flip(t.policy, rng.below(t.policy.size() * 8));
    const auto file = tmp / ("bad" + std::to_string(i) + ".bin");
    write_atomic(file, bytes);
    const auto log = tmp / ("bad" + std::to_string(i) + ".log");
    const int rc = run_mdp(
        with_sets({"simulate", mountaincar().string(), "--controller", "policy:" + file.string(), "--steps", "3"},
                  kMcSets),
        log);
    EXPECT_EQ(rc, 2) << slurp(log);
    const auto msg = slurp(log);
    EXPECT_EQ(msg.rfind("error: " + file.string() + ": ", 0), 0u) << msg;
  }
  // The intact policy loads and runs.
  const auto good = tmp / "good.bin";
  write_atomic(good, t.policy);
  EXPECT_EQ(
      run_mdp(with_sets({"simulate", mountaincar().string(), "--controller", "policy:" + good.string(), "--steps", "3"},
                        kMcSets),
              tmp / "good.log"),
      0)
      << slurp(tmp / "good.log");
}

TEST(CorruptFiles, ResumeFromACorruptCheckpointIsRefused) {
  const auto& t = trained_mc();
  TempDir tmp("corrupt-resume");
  const auto dir = tmp / "run";
  std::filesystem::create_directories(dir);
  for (const std::string& bad : {t.checkpoint.substr(0, t.checkpoint.size() / 2), flip(t.checkpoint, 8 * 40 + 3)}) {
    write_atomic(dir / "checkpoint.bin", bad);
    const int rc = run_mdp(with_sets({"train", mountaincar().string(), "--resume", dir.string(), "--checkpoint-every",
                                      "5", "--seed", "3", "--threads", "1", "--quiet"},
                                     kMcSets),
                           tmp / "resume.log");
    EXPECT_EQ(rc, 2) << slurp(tmp / "resume.log");
    EXPECT_NE(slurp(tmp / "resume.log").find("checkpoint.bin: "), std::string::npos) << slurp(tmp / "resume.log");
    EXPECT_EQ(read_file(dir / "checkpoint.bin"), bad);  // left as it was, for inspection
    std::error_code ec;
    EXPECT_FALSE(std::filesystem::exists(dir / "policy.bin", ec));
  }
}

TEST(CorruptFiles, APolicyForAnotherProblemIsRefused) {
  const auto& mc = trained_mc();
  const auto& cab = trained_cabin();
  EXPECT_NE(policy_error(*cab.problem, mc.policy, "mc.bin"), "");
  EXPECT_NE(policy_error(*mc.problem, cab.policy, "cabin.bin"), "");
  // The same problem with other bounds or actions is another problem.
  const auto wider =
      load(mountaincar(), {"solver.episodes=12", "horizon=300", "scenarios.test.count=3", "state.1.max=0.08"});
  EXPECT_NE(policy_error(*wider, mc.policy, "mc.bin"), "");
  const auto actions = load(mountaincar(), {"solver.episodes=12", "horizon=300", "actions.0.values=[-1, 1]",
                                            "initial_action.throttle=1", "controllers.coast.action.throttle=1"});
  EXPECT_NE(policy_error(*actions, mc.policy, "mc.bin"), "");
  // Through the program.
  TempDir tmp("other-problem");
  write_atomic(tmp / "mc.bin", mc.policy);
  const int rc = run_mdp(
      with_sets({"simulate", cabin().string(), "--controller", "policy:" + (tmp / "mc.bin").string(), "--steps", "2"},
                kCabinSets),
      tmp / "log");
  EXPECT_EQ(rc, 2) << slurp(tmp / "log");
  EXPECT_NE(slurp(tmp / "log").find((tmp / "mc.bin").string()), std::string::npos) << slurp(tmp / "log");
}
