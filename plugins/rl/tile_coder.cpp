#include "mdp/rl/tile_coder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/rng.hpp"

namespace mdp::rl {
namespace {

constexpr std::size_t max_group_variables = 16;

// Finds a tile variable's input: a state variable, an action dimension or a derived feature (index
// past the state variables); returns false when the name is none of them.
bool resolve(const std::string& name, const StateSpace& state, const ActionSet& actions,
             const std::vector<std::string>& features, TileVariable& v, std::size_t& index) {
  const auto s = state.find(name);
  const auto a = actions.find_dim(name);
  const auto f = std::find(features.begin(), features.end(), name);
  if (s && a) throw Error(fmt::format("tile variable '{}' names both a state variable and an action dimension", name));
  if ((s || a) && f != features.end())
    throw Error(fmt::format("tile variable '{}' names both a derived feature and a state or action name", name));
  v.action = a.has_value();
  v.feature = f != features.end();
  if (s) index = *s;
  if (a) index = *a;
  if (v.feature) index = state.size() + static_cast<std::size_t>(f - features.begin());
  return s || a || v.feature;
}

std::string known_names(const StateSpace& state, const ActionSet& actions, const std::vector<std::string>& features) {
  return fmt::format("state: {}; actions: {}{}", fmt::join(state.names(), ", "), fmt::join(actions.names(), ", "),
                     features.empty() ? "" : fmt::format("; features: {}", fmt::join(features, ", ")));
}

// A tile variable's default range: the state variable's bounds or the action dimension's values;
// a derived feature has none (min and max are required).
void default_range(const TileVariable& v, std::size_t index, const StateSpace& state, const ActionSet& actions,
                   const ConfigNode& spec, double& lo, double& hi) {
  if (v.feature) {
    if (!spec.has("min") || !spec.has("max"))
      spec.fail(fmt::format("the derived feature '{}' has no bounds of its own: give min and max", v.name));
    return;
  }
  if (v.action) {
    const auto& vals = actions.dim(index).values;
    lo = *std::min_element(vals.begin(), vals.end());
    hi = *std::max_element(vals.begin(), vals.end());
  } else {
    lo = state[index].min;
    hi = state[index].max;
  }
}

}  // namespace

std::uint32_t tile_coordinate(double v, double min, double max, std::uint32_t intervals, double offset) noexcept {
  const double u = (std::clamp(v, min, max) - min) * (static_cast<double>(intervals) / (max - min));
  const auto c = static_cast<std::uint32_t>(u + offset);  // u + offset >= 0: truncation is floor
  return std::min(c, intervals);
}

double tiling_offset(Offsets o, std::uint32_t k, std::uint32_t n, std::size_t i) noexcept {
  const std::uint64_t d = o == Offsets::uniform ? 1 : 2 * i + 1;
  return static_cast<double>((static_cast<std::uint64_t>(k) * d) % n) / static_cast<double>(n);
}

std::vector<TilingGroup> read_tiling_groups(const ConfigNode& node, std::string_view key, const StateSpace& state,
                                            const ActionSet& actions, const std::vector<std::string>& features) {
  std::vector<TilingGroup> out;
  std::uint64_t total = 0;
  const auto list = node.list(key);
  for (std::size_t gi = 0; gi < list.size(); ++gi) {
    const auto& g = list[gi];
    TilingGroup t;
    t.name = g.string("name", fmt::format("group{}", gi));
    t.tilings = static_cast<std::uint32_t>(g.integer("tilings", Range{1, 4096}));
    t.offsets = g.choice("offsets", {"uniform", "asymmetric"}, "asymmetric") == "uniform" ? Offsets::uniform
                                                                                          : Offsets::asymmetric;
    t.hash = static_cast<std::uint64_t>(g.integer("hash", 0, Range{0, static_cast<double>(TileCoder::max_features)}));
    // Read only when present, so files without it resolve (and fingerprint their checkpoints) as before.
    if (g.has("memory")) {
      if (t.hash) g.fail("memory", "give either hash: (a fixed mixer) or memory: (an index table), not both");
      t.memory =
          static_cast<std::uint64_t>(g.integer("memory", Range{1, static_cast<double>(TileCoder::max_features)}));
    }
    // Read only when present, so files without it resolve (and fingerprint their checkpoints) as before.
    if (g.has("alpha_scale")) t.alpha_scale = g.number("alpha_scale", Range::positive());
    const auto vars = g.child("variables");
    const auto names = vars.keys();
    if (names.empty()) g.fail("variables", "a tiling group needs at least one variable");
    if (names.size() > max_group_variables)
      g.fail("variables", fmt::format("at most {} variables per group", max_group_variables));
    std::uint64_t cells = 1;
    for (const auto& name : names) {
      TileVariable v;
      v.name = name;
      std::size_t index = 0;
      try {
        if (!resolve(name, state, actions, features, v, index))
          vars.fail(name, fmt::format("'{}' is neither a state variable, an action dimension nor a feature ({})", name,
                                      known_names(state, actions, features)));
      } catch (const ConfigError&) {
        throw;
      } catch (const Error& e) {
        vars.fail(name, e.what());
      }
      const auto spec = vars.child(name);
      double lo = 0, hi = 1;
      default_range(v, index, state, actions, spec, lo, hi);
      v.min = spec.number("min", lo);
      v.max = spec.number("max", hi);
      if (!(v.min < v.max)) spec.fail("max", fmt::format("max {} must be greater than min {}", v.max, v.min));
      v.intervals = static_cast<std::uint32_t>(spec.integer("intervals", Range{1, 1e6}));
      spec.finish();
      cells *= v.intervals + 1;
      if (cells > TileCoder::max_features && t.hash == 0 && t.memory == 0)
        g.fail("variables", fmt::format("group '{}' has more than {} cells per tiling: give it 'hash: N'", t.name,
                                        TileCoder::max_features));
      if (cells > (std::uint64_t{1} << 40)) g.fail("variables", "too many cells per tiling even for hashing");
      t.variables.push_back(v);
    }
    vars.finish();
    if (t.hash == 0 && t.memory == 0 && cells * t.tilings > TileCoder::max_features)
      g.fail("tilings", fmt::format("group '{}' needs {} weights (more than {}): give it 'hash: N'", t.name,
                                    cells * t.tilings, TileCoder::max_features));
    if (t.hash == 1) g.fail("hash", "hash into at least 2 cells (0 means dense)");
    const std::uint64_t row = action_cells(t);
    const std::uint64_t least = std::max<std::uint64_t>(2, t.tilings) * row;  // a row per tiling
    if (t.memory && t.memory < least)
      g.fail("memory", fmt::format("group '{}' needs a memory of at least {} weights ({} rows of {} action cells)",
                                   t.name, least, least / row, row));
    total += t.hash ? t.hash : t.memory ? t.memory / row * row : cells * t.tilings;
    if (total > TileCoder::max_features)
      g.fail("tilings", fmt::format("the tile coder needs more than {} weights in all", TileCoder::max_features));
    for (const auto& o : out)
      if (o.name == t.name) g.fail("name", fmt::format("duplicate tiling group name '{}'", t.name));
    g.finish();
    out.push_back(std::move(t));
  }
  return out;
}

TileCoder::TileCoder(std::vector<TilingGroup> groups, const StateSpace& state, const ActionSet& actions,
                     std::vector<std::string> features)
    : groups_(std::move(groups)),
      features_(std::move(features)),
      inputs_(state.size() + features_.size()),
      n_actions_(actions.size()) {
  if (groups_.empty()) throw Error("a tile coder needs at least one tiling group");
  std::uint64_t base = 0;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const auto& g = groups_[gi];
    if (g.tilings < 1 || g.tilings > 4096) throw Error(fmt::format("tiling group '{}': bad tiling count", g.name));
    if (g.variables.empty() || g.variables.size() > max_group_variables)
      throw Error(fmt::format("tiling group '{}': bad variable count", g.name));
    if (!(g.alpha_scale > 0) || !std::isfinite(g.alpha_scale))
      throw Error(fmt::format("tiling group '{}': alpha_scale must be positive", g.name));
    // Strides: action dimensions innermost, each block in group order with the last fastest.
    std::vector<std::uint64_t> stride(g.variables.size());
    std::vector<std::size_t> index(g.variables.size());
    std::uint64_t cells = 1;
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t i = g.variables.size(); i-- > 0;) {
        const auto& v = g.variables[i];
        if (v.action != (pass == 0)) continue;
        TileVariable r;
        if (!resolve(v.name, state, actions, features_, r, index[i]) || r.action != v.action || r.feature != v.feature)
          throw Error(fmt::format("tiling group '{}': variable '{}' is not a{} of this problem ({})", g.name, v.name,
                                  v.action    ? "n action dimension"
                                  : v.feature ? " derived feature"
                                              : " state variable",
                                  known_names(state, actions, features_)));
        if (!(v.min < v.max) || !std::isfinite(v.min) || !std::isfinite(v.max) || v.intervals < 1 ||
            v.intervals > 1'000'000)
          throw Error(
              fmt::format("tiling group '{}': variable '{}' has a bad range or interval count", g.name, v.name));
        stride[i] = cells;
        cells *= v.intervals + 1;
        if (cells > (std::uint64_t{1} << 40)) throw Error(fmt::format("tiling group '{}': too many cells", g.name));
      }
    const bool hashed = g.hash != 0;
    const bool memory = g.memory != 0;
    if (hashed && memory) throw Error(fmt::format("tiling group '{}': hash and memory both given", g.name));
    const std::uint64_t row = action_cells(g);
    if (memory && (g.memory < std::max<std::uint64_t>(2, g.tilings) * row || g.memory > max_features))
      throw Error(fmt::format("tiling group '{}': bad memory size", g.name));
    if (!hashed && !memory && cells * g.tilings > max_features)
      throw Error(fmt::format("tiling group '{}' is too large to store densely", g.name));
    if (hashed && (g.hash < 2 || g.hash > max_features))
      throw Error(fmt::format("tiling group '{}': bad hash size", g.name));
    Group G{n_, g.tilings, {}, {}};
    for (std::size_t i = 0; i < g.variables.size(); ++i) {
      const auto& v = g.variables[i];
      if (v.action) continue;
      G.vars.push_back(
          StateVar{index[i], v.min, v.max, static_cast<double>(v.intervals) / (v.max - v.min), v.intervals, stride[i]});
      for (std::uint32_t k = 0; k < g.tilings; ++k) G.offsets.push_back(tiling_offset(g.offsets, k, g.tilings, i));
    }
    g_.push_back(std::move(G));
    if (memory) memory_.push_back(MemoryLayout{gi, n_, g.tilings, base, row, g.memory / row});
    for (std::uint32_t k = 0; k < g.tilings; ++k) {
      ++n_;
      sbase_.push_back(hashed || memory ? k * cells : base + k * cells);
      hash_mod_.push_back(hashed ? g.hash : 0);
      hash_base_.push_back(hashed ? base : 0);
      hash_salt_.push_back(hashed ? derive_seed(0x7469'6c65ULL, gi) : 0);
      for (std::size_t a = 0; a < n_actions_; ++a) {
        std::uint64_t off = 0;
        for (std::size_t i = 0; i < g.variables.size(); ++i) {
          const auto& v = g.variables[i];
          if (!v.action) continue;
          off += tile_coordinate(actions.value(a, index[i]), v.min, v.max, v.intervals,
                                 tiling_offset(g.offsets, k, g.tilings, i)) *
                 stride[i];
        }
        aoff_.push_back(off);
      }
    }
    base += hashed ? g.hash : memory ? g.memory / row * row : cells * g.tilings;
    if (hashed) any_hashed_ = true;
  }
  if (base > max_features) throw Error(fmt::format("the tile coder needs {} weights (at most {})", base, max_features));
  size_ = base;
}

std::uint64_t action_cells(const TilingGroup& g) {
  std::uint64_t row = 1;
  for (const auto& v : g.variables)
    if (v.action) row *= v.intervals + 1;
  return row;
}

void TileCoder::state_part(std::span<const double> x, std::uint64_t* sp) const noexcept {
  for (const Group& g : g_) {
    // Scaled once per group; per tiling only the offset, floor and clamp to the top tile, one
    // variable at a time across the group's tilings (independent lanes, so the compiler vectorises).
    std::uint64_t* const out = sp + g.first;
    const std::uint64_t* const base = sbase_.data() + g.first;
    const std::size_t m = g.count;
    for (std::size_t k = 0; k < m; ++k) out[k] = base[k];
    for (std::size_t j = 0; j < g.vars.size(); ++j) {
      const StateVar& v = g.vars[j];
      const double u = (std::clamp(x[v.index], v.min, v.max) - v.min) * v.scale;
      const double* const o = g.offsets.data() + j * m;
      // 0 <= u + o < intervals + 1 <= 1e6 + 1: the int32 truncation is the floor.
      const auto top = static_cast<std::int32_t>(v.top);
      const std::uint64_t stride = v.stride;
      for (std::size_t k = 0; k < m; ++k) {
        const std::int32_t c = std::min(static_cast<std::int32_t>(u + o[k]), top);
        out[k] += static_cast<std::uint64_t>(c) * stride;
      }
    }
  }
}

void TileCoder::write(BinaryWriter& w) const {
  w.put<std::uint32_t>(static_cast<std::uint32_t>(groups_.size()));
  for (const auto& g : groups_) {
    w.put_string(g.name);
    w.put<std::uint32_t>(g.tilings);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(g.offsets));
    w.put<std::uint64_t>(g.hash);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(g.variables.size()));
    for (const auto& v : g.variables) {
      w.put_string(v.name);
      w.put<std::uint8_t>(v.action ? 1 : v.feature ? 2 : 0);
      w.put<double>(v.min);
      w.put<double>(v.max);
      w.put<std::uint32_t>(v.intervals);
    }
  }
}

std::vector<TilingGroup> TileCoder::read(BinaryReader& r) {
  std::vector<TilingGroup> groups;
  const auto n = r.get<std::uint32_t>("tiling group count");
  if (n < 1 || n > 256) r.fail("tiling group count", "out of range");
  for (std::uint32_t i = 0; i < n; ++i) {
    TilingGroup g;
    g.name = r.get_string("tiling group name", 256);
    g.tilings = r.get<std::uint32_t>("tilings");
    const auto o = r.get<std::uint8_t>("offsets");
    if (o > 1) r.fail("offsets", "unknown offset kind");
    g.offsets = static_cast<Offsets>(o);
    g.hash = r.get<std::uint64_t>("hash size");
    const auto nv = r.get<std::uint32_t>("variable count");
    if (nv < 1 || nv > max_group_variables) r.fail("variable count", "out of range");
    for (std::uint32_t j = 0; j < nv; ++j) {
      TileVariable v;
      v.name = r.get_string("variable name", 256);
      const auto a = r.get<std::uint8_t>("variable kind");
      if (a > 2) r.fail("variable kind", "unknown");
      v.action = a == 1;
      v.feature = a == 2;
      v.min = r.get<double>("variable min");
      v.max = r.get<double>("variable max");
      v.intervals = r.get<std::uint32_t>("intervals");
      g.variables.push_back(std::move(v));
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

}  // namespace mdp::rl
