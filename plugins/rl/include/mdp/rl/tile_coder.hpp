#pragma once
// Tile coding over the combined state-action space (Sutton & Barto, 2nd ed., §9.5.4).
//
// A coder is a list of tiling groups. Each group spans some state variables and action dimensions
// (by name), each with [min, max] cut into `intervals` tiles, and has `tilings` copies displaced
// from each other. Tiling k of a group maps a variable with scaled coordinate u = (clamp(v) - min)
// * intervals / (max - min) in [0, intervals] to the tile floor(u + o_k), o_k = ((k * d) mod n) / n
// with n tilings and displacement d = 1 for every variable (`uniform`) or d = 1, 3, 5, ... for the
// group's 1st, 2nd, 3rd, ... variable (`asymmetric`, S&B's recommendation). Tile coordinates thus
// run 0..intervals (intervals + 1 tiles per variable). Values outside [min, max] are clamped.
//
// Layout: each tiling of a dense group is a block of prod(intervals + 1) cells, action dimensions
// innermost (so the weights of all actions for one state and tiling share a few cache lines), then
// state variables, both in the group's order with the last one fastest. A group with `hash: N`
// maps its virtual cell index (tiling * cells + cell) into N cells with a fixed 64-bit mixer.
// A group with `memory: N` is tiles3's index hash table (tile_memory.hpp): each tiling's state cell
// gets a row of the action cells on first visit; its state part is the virtual key until
// TileMemory turns it into the row's start, after which the tiling is addressed like a dense one.
//
// The feature index of tiling t is split as state part + action part; the action part is
// precomputed per (tiling, action), so greedy selection over all actions computes the state part
// of each tiling once per step.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mdp/config.hpp"
#include "mdp/io.hpp"
#include "mdp/rng.hpp"
#include "mdp/space.hpp"

namespace mdp::rl {

enum class Offsets : std::uint8_t { uniform = 0, asymmetric = 1 };

struct TileVariable {
  std::string name;
  bool action = false;  ///< an action dimension (else a state variable or a derived feature)
  double min = 0.0, max = 1.0;
  std::uint32_t intervals = 1;
  bool feature = false;  ///< a derived feature (features.hpp): an input past the state variables
  friend bool operator==(const TileVariable&, const TileVariable&) = default;
};

struct TilingGroup {
  std::string name;
  std::uint32_t tilings = 1;
  Offsets offsets = Offsets::asymmetric;
  std::uint64_t hash = 0;  ///< 0: dense; else the number of cells the group is hashed into
  std::vector<TileVariable> variables;
  double alpha_scale = 1.0;  ///< the learners' step for this group's weights is alpha * alpha_scale (not in policies)
  std::uint64_t memory = 0;  ///< 0: none; else the weights of the group's index table (tile_memory.hpp)
  friend bool operator==(const TilingGroup&, const TilingGroup&) = default;
};

/// Reads `node`'s list `key` of tiling groups (strict: positions and key names in errors). Variables
/// may name state variables, action dimensions and the derived `features` (which need min and max).
std::vector<TilingGroup> read_tiling_groups(const ConfigNode& node, std::string_view key, const StateSpace& state,
                                            const ActionSet& actions, const std::vector<std::string>& features = {});

class TileCoder {
 public:
  /// Feature index type: 32 bits keep index arrays small; size() is checked to fit.
  using Index = std::uint32_t;
  /// The largest number of weights a coder may have (use `hash:` for bigger groups).
  static constexpr std::uint64_t max_features = std::uint64_t{1} << 30;

  TileCoder() = default;
  /// Resolves variable names against the spaces and the derived features' names; throws Error on
  /// anything inconsistent. With features, state_part() reads the state followed by the features.
  TileCoder(std::vector<TilingGroup> groups, const StateSpace& state, const ActionSet& actions,
            std::vector<std::string> features = {});

  const std::vector<TilingGroup>& groups() const { return groups_; }
  std::size_t tilings() const { return n_; }  ///< active features per (state, action)
  std::size_t size() const { return size_; }  ///< number of weights
  std::size_t actions() const { return n_actions_; }
  bool hashed() const { return any_hashed_; }
  /// The derived features' names (state_part() reads the state variables, then these).
  const std::vector<std::string>& feature_names() const { return features_; }
  /// The length of the vector state_part() reads: state variables plus features.
  std::size_t inputs() const { return inputs_; }

  /// A `memory:` group's layout: tilings [first, first + count), rows of `row` cells (one per
  /// combination of the action tiles) from weight `base` on.
  struct MemoryLayout {
    std::size_t group = 0, first = 0, count = 0;
    std::uint64_t base = 0, row = 1, rows = 0;
  };
  const std::vector<MemoryLayout>& memory_layout() const { return memory_; }

  /// State part of every tiling's index (n = tilings() values). For the tilings of `memory:` groups
  /// it is a key that TileMemory::assign or find must turn into a row start before features() reads it.
  void state_part(std::span<const double> x, std::uint64_t* sp) const noexcept;
  /// Feature index of tiling t for action a, given that tiling's state part.
  Index feature(std::size_t t, std::uint64_t sp_t, std::size_t a) const noexcept {
    const std::uint64_t v = sp_t + aoff_[t * n_actions_ + a];
    if (!hash_mod_[t]) return static_cast<Index>(v);
    return static_cast<Index>(hash_base_[t] + reduce(mix(v ^ hash_salt_[t]), hash_mod_[t]));
  }
  /// All tilings' features of (state part, a).
  void features(const std::uint64_t* sp, std::size_t a, Index* out) const noexcept {
    if (!any_hashed_) {  // the common case, without the per-tiling hash test
      const std::uint64_t* off = aoff_.data() + a;
      for (std::size_t t = 0; t < n_; ++t) out[t] = static_cast<Index>(sp[t] + off[t * n_actions_]);
      return;
    }
    for (std::size_t t = 0; t < n_; ++t) out[t] = feature(t, sp[t], a);
  }
  /// Action part of tiling t, one value per action (for dense tilings: an offset from the state part).
  const std::uint64_t* action_offsets(std::size_t t) const noexcept { return aoff_.data() + t * n_actions_; }
  bool tiling_hashed(std::size_t t) const noexcept { return hash_mod_[t] != 0; }

  /// Configuration as bytes (policy headers) and back (checked against the spaces).
  void write(BinaryWriter& w) const;
  static std::vector<TilingGroup> read(BinaryReader& r);

  static std::uint64_t mix(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  static std::uint64_t reduce(std::uint64_t h, std::uint64_t n) noexcept {
    return static_cast<std::uint64_t>((static_cast<mdp::uint128>(h) * n) >> 64);
  }

 private:
  struct StateVar {          // one state variable of one group
    std::size_t index;       // into the state vector
    double min, max, scale;  // scale = intervals / (max - min)
    std::uint32_t top;       // intervals (largest tile coordinate)
    std::uint64_t stride;
  };
  struct Group {
    std::size_t first, count;  // its tilings: [first, first + count)
    std::vector<StateVar> vars;
    std::vector<double> offsets;  // [var * count + k]
  };
  std::vector<TilingGroup> groups_;
  std::vector<std::string> features_;
  std::size_t inputs_ = 0;
  std::size_t n_ = 0, n_actions_ = 0, size_ = 0;
  bool any_hashed_ = false;
  std::vector<Group> g_;
  std::vector<std::uint64_t> sbase_;                             // per tiling: constant part of the state part
  std::vector<std::uint64_t> aoff_;                              // [t * n_actions + a]
  std::vector<std::uint64_t> hash_mod_, hash_base_, hash_salt_;  // per tiling; mod 0 = dense
  std::vector<MemoryLayout> memory_;
};

/// The cells of one tiling of a group for one state: the product of (intervals + 1) over its action
/// dimensions (the row a `memory:` group gives each visited state cell).
std::uint64_t action_cells(const TilingGroup& g);

/// Tile coordinate of one variable (exposed for tests): floor(u + offset) clamped to [0, intervals].
std::uint32_t tile_coordinate(double v, double min, double max, std::uint32_t intervals, double offset) noexcept;
/// o_k for tiling k of n, variable position i in its group.
double tiling_offset(Offsets o, std::uint32_t k, std::uint32_t n, std::size_t i) noexcept;

}  // namespace mdp::rl
