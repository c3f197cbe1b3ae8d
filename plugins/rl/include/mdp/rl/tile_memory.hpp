#pragma once
// Tiles3's index hash table (Sutton's tiles3, "IHT") for the tile coder's `memory: N` groups: each
// tiling's state cell (its key, TileCoder::state_part) gets the next free row of the group's memory
// the first time the learner visits it, a row being the cells of all actions' tiles for that state
// cell in the dense layout. So while the memory has rows left, the learner sees exactly the dense
// coder's features up to a permutation of the rows, with memory only for the cells it visited. Once
// every row is taken, a new key is hashed onto one of them (as tiles3 does when its table is full):
// such a lookup is a collision, and counted. The row is one its own tiling stored, so a row still
// belongs to one tiling and the features of one (state, action) stay distinct, as the lazy traces
// of dense tilings need (trace_store.hpp); a group's memory holds at least one row per tiling.
//
// The keys live in an open-addressing table (linear probing, at most half full) allocated at
// construction: assign() and find() allocate nothing. assign() is the learner's (it inserts), find()
// the policies' (const, safe to share between threads): it returns the row assign() would, without
// inserting (an unvisited key: the next free row, whose weights no update has touched yet).
#include <cstdint>
#include <string>
#include <vector>

#include "mdp/io.hpp"
#include "mdp/rl/tile_coder.hpp"

namespace mdp::rl {

class TileMemory {
 public:
  /// One `memory:` group's use of its table.
  struct Counts {
    std::string group;
    std::uint64_t memory = 0;      ///< declared weights
    std::uint64_t rows = 0;        ///< rows of its action cells that fit the memory
    std::uint64_t stored = 0;      ///< state cells with a row of their own
    std::uint64_t lookups = 0;     ///< assign() lookups (one per tiling and encoded state)
    std::uint64_t collisions = 0;  ///< lookups of a cell without a row of its own, served a shared row
  };

  TileMemory() = default;  ///< for coders without `memory:` groups
  explicit TileMemory(const TileCoder& coder);

  bool empty() const noexcept { return tables_.empty(); }
  /// Training: turns the memory tilings' keys in sp (TileCoder::state_part) into row starts, storing new keys.
  void assign(std::uint64_t* sp) noexcept;
  /// Policies: the same rows without storing anything.
  void find(std::uint64_t* sp) const noexcept;

  std::vector<Counts> counts() const;
  /// True when this memory was made for a coder with `coder`'s memory layout.
  bool fits(const TileCoder& coder) const;

  /// The stored keys and counters (policy files, checkpoints) and back, checked against the coder.
  void write(BinaryWriter& w) const;
  static TileMemory read(BinaryReader& r, const TileCoder& coder);

 private:
  struct Table {
    TileCoder::MemoryLayout layout;
    std::string group;
    std::uint64_t memory = 0;
    std::uint64_t mask = 0;                 // slots - 1 (a power of two)
    std::vector<std::uint32_t> slot;        // row + 1 of the key in this slot; 0: empty
    std::vector<std::uint64_t> row_key;     // the key of each stored row
    std::vector<std::uint16_t> row_tiling;  // the tiling (within the group) that stored each row
    // Once full: the rows grouped by tiling, tiling j's in [by_tiling_begin[j], by_tiling_begin[j + 1]).
    std::vector<std::uint32_t> by_tiling;
    std::vector<std::uint64_t> by_tiling_begin;
    std::uint64_t stored = 0, lookups = 0, collisions = 0;
    std::uint64_t salt = 0;
  };
  static std::uint64_t probe(const Table& t, std::uint64_t key, bool& found) noexcept;  // the key's slot
  static void insert(Table& t, std::uint64_t key, std::uint64_t row, std::size_t tiling) noexcept;
  static std::uint64_t shared_row(const Table& t, std::size_t tiling, std::uint64_t key) noexcept;
  static void group_rows(Table& t) noexcept;  // fills by_tiling once every row is stored
  std::vector<Table> tables_;
};

}  // namespace mdp::rl
