#pragma once
// Shared helpers of the rl tests.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "../common/temp_dir.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/td_solver.hpp"
#include "mdp/rl/train.hpp"

namespace mdp::rl::test {

inline Registry& registry() {
  static Registry r = [] {
    Registry x;
    register_all_plugins(x);
    return x;
  }();
  return r;
}

inline std::shared_ptr<const Problem> mountain_car(std::vector<std::string> sets = {}) {
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  return Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/mountaincar/mountaincar.yaml", registry(), ov);
}

/// The sarsa-lambda settings of a problem loaded from a file (its solver section, read again).
inline LearningConfig solver_config(const Problem& p) {
  return LearningConfig::read(p, ConfigNode::load_file(p.source_file()).child("solver"));
}

/// Training options of the rl tests: the seed, a learning-curve row every 10 episodes, one thread.
inline TrainOptions train_options(std::uint64_t seed = 1) {
  TrainOptions t;
  t.seed = seed;
  t.eval_every = 10;
  t.threads = 1;
  return t;
}

/// A fresh, empty temporary folder for one test, removed when the test program exits (each test
/// runs as its own program under ctest).
inline std::filesystem::path temp_dir(const std::string& name) {
  static std::vector<std::unique_ptr<mdp::test::TempDir>> dirs;
  return dirs.emplace_back(std::make_unique<mdp::test::TempDir>("rl-" + name))->path();
}

/// Runs `mdp train ARGS --out DIR` (stderr to DIR/err.txt) in the background, sends it one SIGINT
/// once training has begun (DIR/resolved.yaml exists; the handler is installed before it is
/// written) and returns std::system's status. The signal goes to mdp itself: `timeout` would pass
/// it on twice (to mdp and to its process group), and a second Ctrl-C ends the program at once,
/// before the checkpoint. A watchdog kills mdp after 300 s.
inline int interrupt_training(const std::string& args, const std::filesystem::path& dir) {
  const std::string resolved = (dir / "resolved.yaml").string();
  const std::string cmd = std::string("( '") + MDP_BINARY + "' train " + args + " --out '" + dir.string() + "' 2> '" +
                          (dir / "err.txt").string() +
                          "' & pid=$!; (sleep 300; kill -KILL $pid) >/dev/null 2>&1 & w=$!; " + "while [ ! -f '" +
                          resolved + "' ] && kill -0 $pid 2>/dev/null; do sleep 0.05; done; " +
                          "sleep 0.3; kill -INT $pid; wait $pid; rc=$?; kill $w 2>/dev/null; exit $rc )";
  return std::system(cmd.c_str());
}

}  // namespace mdp::rl::test
