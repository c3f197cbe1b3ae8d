#pragma once
// Shared helpers of the rl tests.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "mdp/plugins/all.hpp"
#include "mdp/plugins/rl/sarsa.hpp"
#include "mdp/plugins/rl/train.hpp"
#include "mdp/problem.hpp"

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
inline SarsaConfig solver_config(const Problem& p) {
  return SarsaConfig::read(p, ConfigNode::load_file(p.source_file()).child("solver"));
}

/// Training options of the rl tests: the seed, a learning-curve row every 10 episodes, one thread.
inline TrainOptions train_options(std::uint64_t seed = 1) {
  TrainOptions t;
  t.seed = seed;
  t.eval_every = 10;
  t.threads = 1;
  return t;
}

/// A fresh, empty temporary folder for one test.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("mdp_rl_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace mdp::rl::test
