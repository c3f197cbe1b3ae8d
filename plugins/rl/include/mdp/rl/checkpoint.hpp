#pragma once
// Training checkpoints: everything needed to continue a run so that it ends byte-identical to an
// uninterrupted one. Written at episode boundaries (traces are zero there), atomically.
//
//   "MDPCK001", u32 version (2), u64 space hash, u64 run fingerprint (configuration, algorithm
//   and seed), i64 episodes done, i64 env steps, i64 greedy steps, i64 rebases,
//   3 x 4 u64 generator states (start states, exploration, episode dynamics),
//   f64 training-return sum and i64 count since the last curve row,
//   string learning-curve text so far,
//   [version 2 only: string timing.csv text so far, f64 training-thread CPU seconds, f64 wall seconds],
//   u64 weight count + float64 weights,
//   [version 3 only: string tile memory (TileMemory::write; empty when the coder has no memory groups)],
//   u32 CRC-32.
// Version 1 files (no timing) are still read: their times are 0 and their timing text empty; version 2
// files (no tile memory) resume coders without memory groups.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mdp/rl/td_learner.hpp"

namespace mdp::rl {

inline constexpr char checkpoint_magic[] = "MDPCK001";
inline constexpr std::uint32_t checkpoint_version = 2;         ///< written without a tile memory
inline constexpr std::uint32_t checkpoint_memory_version = 3;  ///< written with one

struct Checkpoint {
  std::uint64_t space_hash = 0;
  std::uint64_t fingerprint = 0;
  long episodes = 0;
  LearnerStats stats;
  std::array<std::array<std::uint64_t, 4>, 3> rngs{};
  double return_sum = 0.0;
  long return_count = 0;
  std::string curve;
  std::string timing;                          ///< timing.csv text so far (empty from a version-1 file)
  double cpu_seconds = 0.0;                    ///< training-thread CPU time of all run segments up to this checkpoint
  double wall_seconds = 0.0;                   ///< wall time, likewise
  std::uint32_t version = checkpoint_version;  ///< as read (checkpoint_bytes writes the current one)
  std::vector<double> weights;
  std::string memory;  ///< the learner's TileMemory as bytes (empty: none, or a version 1-2 file)
};

/// The file bytes; `version` 0: the current one for the content (3 with a tile memory, else 2); 1 (no
/// timing) only for tests of the reader.
std::string checkpoint_bytes(const Checkpoint& c, std::uint32_t version = 0);
/// Checks magic, CRC and structure; throws Error naming `file` (never crashes on any input).
Checkpoint parse_checkpoint(std::string_view bytes, const std::string& file, std::size_t expected_weights);

}  // namespace mdp::rl
