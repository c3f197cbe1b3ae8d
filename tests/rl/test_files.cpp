// Policy and checkpoint files: every truncation and random bit flips are rejected with a message.
#include <gtest/gtest.h>

#include "common.hpp"
#include "mdp/io.hpp"
#include "mdp/rl/checkpoint.hpp"
#include "mdp/rl/q_function.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::rl {
namespace {

struct Files {
  std::shared_ptr<const Problem> p;
  std::string policy, checkpoint;
};

const Files& files() {
  static const Files f = [] {
    Files x;
    // A small coder (2 tilings of 4 x 4 x 3 = 150 weights) keeps "every truncation" cheap.
    x.p = test::mountain_car(
        {"solver.episodes=30",
         "solver.tiles=[{tilings: 2, variables: {position: {intervals: 4}, velocity: {intervals: 4}, "
         "throttle: {intervals: 2}}}]"});
    const auto d = test::temp_dir("files");
    TrainOptions o;
    o.threads = 1;
    o.checkpoint_every = 20;
    train_to_dir(*x.p, d, o);
    x.policy = read_file(d / "policy.bin");
    x.checkpoint = read_file(d / "checkpoint.bin");
    return x;
  }();
  return f;
}

TEST(PolicyFile, ParsesWhenIntact) {
  const auto& f = files();
  const auto q = parse_policy(*f.p, f.policy, "policy.bin");
  EXPECT_EQ(q.weights.size(), q.coder.size());
  EXPECT_EQ(parse_checkpoint(f.checkpoint, "ck", q.coder.size()).episodes, 20);
}

TEST(PolicyFile, EveryTruncationIsRejected) {
  const auto& f = files();
  for (std::size_t n = 0; n < f.policy.size(); ++n) {
    try {
      parse_policy(*f.p, std::string_view(f.policy).substr(0, n), "policy.bin");
      FAIL() << "accepted a policy truncated to " << n << " bytes";
    } catch (const Error& e) {
      ASSERT_NE(std::string(e.what()).find("policy.bin"), std::string::npos);
    }
  }
}

TEST(PolicyFile, BitFlipsAreRejected) {
  const auto& f = files();
  Rng rng(12345);
  for (int i = 0; i < 10000; ++i) {
    std::string b = f.policy;
    const auto bit = rng.below(b.size() * 8);
    b[bit / 8] = static_cast<char>(b[bit / 8] ^ (1 << (bit % 8)));
    EXPECT_THROW(parse_policy(*f.p, b, "policy.bin"), Error)
        << "flip of bit " << bit << " (seed 12345, draw " << i << ")";
  }
  // An appended byte too.
  EXPECT_THROW(parse_policy(*f.p, f.policy + "x", "policy.bin"), Error);
}

TEST(CheckpointFile, TruncationsAndFlipsAreRejected) {
  const auto& f = files();
  const std::size_t n = parse_policy(*f.p, f.policy, "p").coder.size();
  for (std::size_t k = 0; k < f.checkpoint.size(); ++k)
    ASSERT_THROW(parse_checkpoint(std::string_view(f.checkpoint).substr(0, k), "ck", n), Error) << k;
  Rng rng(777);
  for (int i = 0; i < 10000; ++i) {
    std::string b = f.checkpoint;
    const auto bit = rng.below(b.size() * 8);
    b[bit / 8] = static_cast<char>(b[bit / 8] ^ (1 << (bit % 8)));
    ASSERT_THROW(parse_checkpoint(b, "ck", n), Error) << "bit " << bit;
  }
}

TEST(PolicyFile, LoaderMessagesNameTheFile) {
  const auto& f = files();
  const auto d = test::temp_dir("loader");
  write_atomic(d / "cut.bin", f.policy.substr(0, f.policy.size() / 2));
  try {
    f.p->registry().load_policy(*f.p, d / "cut.bin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.bin: corrupt policy file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mdp::rl
