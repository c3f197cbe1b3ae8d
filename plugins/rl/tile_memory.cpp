// Tiles3's index hash table for `memory:` groups (see tile_memory.hpp).
#include "mdp/rl/tile_memory.hpp"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/rng.hpp"

namespace mdp::rl {

TileMemory::TileMemory(const TileCoder& coder) {
  for (const auto& l : coder.memory_layout()) {
    Table t;
    t.layout = l;
    t.group = coder.groups()[l.group].name;
    t.memory = coder.groups()[l.group].memory;
    // At most half full, so a probe sequence stays short however the keys cluster.
    const std::uint64_t slots = std::bit_ceil(2 * l.rows);
    t.mask = slots - 1;
    t.slot.assign(slots, 0);
    t.row_key.assign(l.rows, 0);
    t.row_tiling.assign(l.rows, 0);
    t.by_tiling.assign(l.rows, 0);
    t.by_tiling_begin.assign(l.count + 1, 0);
    t.salt = derive_seed(0x1417'7ab1eULL, l.group);
    tables_.push_back(std::move(t));
  }
}

std::uint64_t TileMemory::probe(const Table& t, std::uint64_t key, bool& found) noexcept {
  std::uint64_t s = TileCoder::mix(key ^ t.salt) & t.mask;
  for (;;) {
    const std::uint32_t r = t.slot[s];
    if (r == 0 || t.row_key[r - 1] == key) {
      found = r != 0;
      return s;
    }
    s = (s + 1) & t.mask;
  }
}

void TileMemory::insert(Table& t, std::uint64_t key, std::uint64_t row, std::size_t tiling) noexcept {
  bool found = false;
  t.slot[probe(t, key, found)] = static_cast<std::uint32_t>(row + 1);
  t.row_key[row] = key;
  t.row_tiling[row] = static_cast<std::uint16_t>(tiling);
}

void TileMemory::group_rows(Table& t) noexcept {
  // A counting sort of the rows by tiling, into the buffers allocated at construction.
  auto& b = t.by_tiling_begin;
  std::fill(b.begin(), b.end(), 0);
  for (std::uint64_t r = 0; r < t.layout.rows; ++r) ++b[t.row_tiling[r] + 1];
  for (std::size_t j = 1; j < b.size(); ++j) b[j] += b[j - 1];
  for (std::uint64_t r = 0; r < t.layout.rows; ++r) t.by_tiling[b[t.row_tiling[r]]++] = static_cast<std::uint32_t>(r);
  for (std::size_t j = b.size() - 1; j > 0; --j) b[j] = b[j - 1];  // back to the begins
  b[0] = 0;
}

std::uint64_t TileMemory::shared_row(const Table& t, std::size_t tiling, std::uint64_t key) noexcept {
  // One of the rows this tiling stored (every tiling stored one with the first state), picked by a
  // second mixer (another salt), so the row does not follow the slot the key would have had.
  const std::uint64_t begin = t.by_tiling_begin[tiling], n = t.by_tiling_begin[tiling + 1] - begin;
  return t.by_tiling[begin + TileCoder::reduce(TileCoder::mix(key ^ ~t.salt), n)];
}

void TileMemory::assign(std::uint64_t* sp) noexcept {
  for (Table& t : tables_) {
    const auto& l = t.layout;
    for (std::size_t k = l.first; k < l.first + l.count; ++k) {
      const std::uint64_t key = sp[k];
      ++t.lookups;
      bool found = false;
      const std::uint64_t s = probe(t, key, found);
      std::uint64_t row;
      if (found) {
        row = t.slot[s] - 1;
      } else if (t.stored < l.rows) {
        row = t.stored++;
        t.slot[s] = static_cast<std::uint32_t>(row + 1);
        t.row_key[row] = key;
        t.row_tiling[row] = static_cast<std::uint16_t>(k - l.first);
        if (t.stored == l.rows) group_rows(t);
      } else {
        ++t.collisions;
        row = shared_row(t, k - l.first, key);
      }
      sp[k] = l.base + row * l.row;
    }
  }
}

void TileMemory::find(std::uint64_t* sp) const noexcept {
  for (const Table& t : tables_) {
    const auto& l = t.layout;
    for (std::size_t k = l.first; k < l.first + l.count; ++k) {
      bool found = false;
      const std::uint64_t s = probe(t, sp[k], found);
      const std::uint64_t row = found               ? t.slot[s] - 1
                                : t.stored < l.rows ? t.stored
                                                    : shared_row(t, k - l.first, sp[k]);
      sp[k] = l.base + row * l.row;
    }
  }
}

std::vector<TileMemory::Counts> TileMemory::counts() const {
  std::vector<Counts> out;
  for (const auto& t : tables_) out.push_back({t.group, t.memory, t.layout.rows, t.stored, t.lookups, t.collisions});
  return out;
}

bool TileMemory::fits(const TileCoder& coder) const {
  const auto& m = coder.memory_layout();
  if (m.size() != tables_.size()) return false;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto &a = m[i], &b = tables_[i].layout;
    if (a.group != b.group || a.first != b.first || a.count != b.count || a.base != b.base || a.row != b.row ||
        a.rows != b.rows)
      return false;
  }
  return true;
}

void TileMemory::write(BinaryWriter& w) const {
  w.put<std::uint32_t>(static_cast<std::uint32_t>(tables_.size()));
  for (const auto& t : tables_) {
    w.put<std::uint64_t>(t.layout.rows);
    w.put<std::uint64_t>(t.lookups);
    w.put<std::uint64_t>(t.collisions);
    w.put_array<std::uint64_t>(std::span<const std::uint64_t>(t.row_key.data(), t.stored));
    w.put_array<std::uint16_t>(std::span<const std::uint16_t>(t.row_tiling.data(), t.stored));
  }
}

TileMemory TileMemory::read(BinaryReader& r, const TileCoder& coder) {
  TileMemory m(coder);
  const auto n = r.get<std::uint32_t>("tile memory count");
  if (n != m.tables_.size())
    r.fail("tile memory count", fmt::format("{} tables, the tile coder has {} memory groups", n, m.tables_.size()));
  for (auto& t : m.tables_) {
    if (r.get<std::uint64_t>("tile memory rows") != t.layout.rows)
      r.fail("tile memory rows", "does not match the tile coder's memory");
    t.lookups = r.get<std::uint64_t>("tile memory lookups");
    t.collisions = r.get<std::uint64_t>("tile memory collisions");
    const auto keys = r.get_array<std::uint64_t>("tile memory keys", t.layout.rows);
    const auto tilings = r.get_array<std::uint16_t>("tile memory tilings", t.layout.rows);
    if (tilings.size() != keys.size()) r.fail("tile memory tilings", "not one per stored key");
    for (std::size_t row = 0; row < keys.size(); ++row) {
      bool found = false;
      probe(t, keys[row], found);
      if (found) r.fail("tile memory keys", "a key is stored twice");
      if (tilings[row] >= t.layout.count) r.fail("tile memory tilings", "out of range");
      insert(t, keys[row], row, tilings[row]);
    }
    t.stored = keys.size();
    if (t.stored == t.layout.rows) {
      group_rows(t);
      for (std::size_t j = 0; j < t.layout.count; ++j)
        if (t.by_tiling_begin[j + 1] == t.by_tiling_begin[j]) r.fail("tile memory tilings", "a tiling has no row");
    }
    if (t.collisions > t.lookups) r.fail("tile memory collisions", "more collisions than lookups");
  }
  return m;
}

}  // namespace mdp::rl
