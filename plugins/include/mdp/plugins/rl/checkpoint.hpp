#pragma once
// Training checkpoints: everything needed to continue a run so that it ends byte-identical to an
// uninterrupted one. Written at episode boundaries (traces are zero there), atomically.
//
//   "MDPCK001", u32 version (1), u64 space hash, u64 run fingerprint (configuration and seed),
//   i64 episodes done, i64 env steps, i64 greedy steps, i64 rebases,
//   3 x 4 u64 generator states (start states, exploration, episode dynamics),
//   f64 training-return sum and i64 count since the last curve row,
//   string learning-curve text so far, u64 weight count + float64 weights, u32 CRC-32.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mdp/plugins/rl/sarsa.hpp"

namespace mdp::rl {

inline constexpr char checkpoint_magic[] = "MDPCK001";

struct Checkpoint {
  std::uint64_t space_hash = 0;
  std::uint64_t fingerprint = 0;
  long episodes = 0;
  LearnerStats stats;
  std::array<std::array<std::uint64_t, 4>, 3> rngs{};
  double return_sum = 0.0;
  long return_count = 0;
  std::string curve;
  std::vector<double> weights;
};

std::string checkpoint_bytes(const Checkpoint& c);
/// Checks magic, CRC and structure; throws Error naming `file` (never crashes on any input).
Checkpoint parse_checkpoint(std::string_view bytes, const std::string& file, std::size_t expected_weights);

}  // namespace mdp::rl
