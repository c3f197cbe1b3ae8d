#pragma once
// A tile-coded action-value function Q(s, a) = sum over tilings of w[feature], the greedy policy
// that reads it (separate from the learner), and the policy file format.
//
// Policy file (little-endian, as written by this program):
//   "MDPTQ001"                       8 magic bytes (format and version)
//   u32 header version (1; 2 when the coder tiles derived features; 3 when it has `memory:` groups)
//   u64 space hash of the problem (mdp::space_hash of its state and action spaces)
//   string problem name, string solver description (informational)
//   tile coder configuration (TileCoder::write)
//   version 2 and 3: u32 feature count (version 3: may be 0), then per feature: string name, u8 kind
//                   (0 expression, 1 sensor), string text (the expression or the sensor's name)
//   version 3 only:  u32 group count, u64 memory per group (0: none), then the tile memory
//                    (TileMemory::write: per memory group u64 rows, lookups, collisions, stored keys)
//   u64 weight count, then that many float64 weights
//   u32 CRC-32 (IEEE) of every byte before it
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/plugin.hpp"
#include "mdp/problem.hpp"
#include "mdp/rl/features.hpp"
#include "mdp/rl/tile_coder.hpp"
#include "mdp/rl/tile_memory.hpp"

namespace mdp::rl {

inline constexpr char policy_magic[] = "MDPTQ001";

/// Q values of every action at a state whose per-tiling state parts are `sp` (memory tilings' rows, as
/// TileMemory gives them): q[a] = sum_t w[f_t(a)],
/// summed over tilings in order (the order every caller uses, so results are reproducible).
void action_values(const TileCoder& coder, const std::uint64_t* sp, const double* w, double* q) noexcept;
/// Lowest index of the largest value (the deterministic greedy rule of policies).
std::size_t argmax_first(const double* q, std::size_t n) noexcept;

struct QFunction {
  TileCoder coder;
  std::vector<double> weights;        ///< coder.size() values
  std::vector<FeatureSpec> features;  ///< the derived features the coder tiles (coder.feature_names())
  FeatureScope scope;                 ///< the names their expressions use (the problem's)
  TileMemory memory;                  ///< the rows of the coder's `memory:` groups (empty without them)
};

/// The greedy policy of a Q-function: argmax_a Q(x, a), ties to the lowest action index. Reads the
/// true state (obs.state; with derived features also obs.sensors and obs.last_action, computed by
/// the instance's own evaluator). Clones share the (immutable) Q-function. Each instance caches, per
/// tiling, the weights of all actions around the last state and regathers a tiling's block only
/// when its state part changes; values are identical to action_values().
class GreedyPolicy final : public Controller {
 public:
  explicit GreedyPolicy(std::shared_ptr<const QFunction> q);
  std::size_t act(const Observation& obs) override;
  std::unique_ptr<Controller> clone() const override { return std::make_unique<GreedyPolicy>(q_); }
  /// The greedy action at state x (a Q-function without derived features only: throws Error otherwise).
  std::size_t act_state(std::span<const double> x);
  const QFunction& q() const { return *q_; }

 private:
  std::size_t act_inputs(std::span<const double> x);  // x: coder.inputs() values
  std::shared_ptr<const QFunction> q_;
  FeatureEvaluator features_;
  std::vector<double> xa_;
  std::vector<std::uint64_t> sp_, cached_sp_;
  std::size_t stride_;
  std::vector<double> block_, values_;
};

/// Serialises a Q-function for `problem` (format above).
std::string policy_bytes(const Problem& problem, const QFunction& q, const std::string& solver_description);
/// Parses and checks policy bytes: magic, CRC, header, the problem's space hash, the coder against
/// the problem's spaces, finite weights. Throws Error with `file` and the reason; never crashes.
QFunction parse_policy(const Problem& problem, std::string_view bytes, const std::string& file);
void save_policy(const std::filesystem::path& file, const Problem& problem, const QFunction& q,
                 const std::string& solver_description);
std::shared_ptr<const QFunction> load_policy_file(const Problem& problem, const std::filesystem::path& file);

/// Appends the CRC-32 of `bytes` to it; checks and strips it (false when absent or wrong).
void append_crc(std::string& bytes);
bool check_crc(std::string_view bytes, std::string_view& body);

}  // namespace mdp::rl
