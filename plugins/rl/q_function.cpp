#include "mdp/rl/q_function.hpp"

#include "row_kernels.hpp"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "mdp/error.hpp"
#include "mdp/io.hpp"

namespace mdp::rl {

void action_values(const TileCoder& coder, const std::uint64_t* sp, const double* w, double* q) noexcept {
  const std::size_t A = coder.actions(), n = coder.tilings();
  for (std::size_t a = 0; a < A; ++a) q[a] = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    if (coder.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) q[a] += w[coder.feature(t, sp[t], a)];
    } else {
      const double* base = w + sp[t];
      const std::uint64_t* off = coder.action_offsets(t);
      for (std::size_t a = 0; a < A; ++a) q[a] += base[off[a]];
    }
  }
}

std::size_t argmax_first(const double* q, std::size_t n) noexcept {
  std::size_t best = 0;
  for (std::size_t a = 1; a < n; ++a)
    if (q[a] > q[best]) best = a;
  return best;
}

GreedyPolicy::GreedyPolicy(std::shared_ptr<const QFunction> q)
    : q_(std::move(q)),
      features_(q_->features, q_->scope),
      xa_(q_->features.empty() ? 0 : q_->coder.inputs(), 0.0),
      sp_(q_->coder.tilings()),
      cached_sp_(q_->coder.tilings(), ~std::uint64_t{0}),
      stride_((q_->coder.actions() + 7) / 8 * 8),
      block_(q_->coder.tilings() * stride_, 0.0),
      values_(stride_, 0.0) {
  if (!q_->memory.fits(q_->coder)) throw Error("tile-coded policy: its tile memory does not fit its tile coder");
}

std::size_t GreedyPolicy::act_state(std::span<const double> x) {
  if (!features_.empty()) throw Error("act_state: this policy tiles derived features; call act() with an observation");
  return act_inputs(x);
}

std::size_t GreedyPolicy::act_inputs(std::span<const double> x) {
  const TileCoder& c = q_->coder;
  const double* w = q_->weights.data();
  const std::size_t A = c.actions();
  c.state_part(x, sp_.data());
  q_->memory.find(sp_.data());
  for (std::size_t t = 0; t < c.tilings(); ++t) {
    double* blk = block_.data() + t * stride_;
    if (c.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) blk[a] = w[c.feature(t, sp_[t], a)];
    } else if (cached_sp_[t] != sp_[t]) {
      cached_sp_[t] = sp_[t];
      const double* base = w + sp_[t];
      const std::uint64_t* off = c.action_offsets(t);
      for (std::size_t a = 0; a < A; ++a) blk[a] = base[off[a]];
    }
  }
  detail::block_sums(block_.data(), c.tilings(), stride_, values_.data());
  return argmax_first(values_.data(), A);
}

std::size_t GreedyPolicy::act(const Observation& obs) {
  if (features_.empty()) return act_inputs(obs.state);
  features_.compute(obs.state, obs.sensors, obs.last_action, xa_);
  return act_inputs(xa_);
}

void append_crc(std::string& bytes) {
  const std::uint32_t c = crc32(bytes);
  char b[4];
  std::memcpy(b, &c, 4);
  bytes.append(b, 4);
}

bool check_crc(std::string_view bytes, std::string_view& body) {
  if (bytes.size() < 4) return false;
  body = bytes.substr(0, bytes.size() - 4);
  std::uint32_t c = 0;
  std::memcpy(&c, bytes.data() + body.size(), 4);
  return c == crc32(body);
}

std::string policy_bytes(const Problem& problem, const QFunction& q, const std::string& solver_description) {
  BinaryWriter w;
  w.bytes().append(policy_magic, 8);
  // Files without features are version 1 and without memory groups at most 2, as before.
  const bool memory = !q.coder.memory_layout().empty();
  w.put<std::uint32_t>(memory ? 3 : q.features.empty() ? 1 : 2);
  w.put<std::uint64_t>(problem.space_hash());
  w.put_string(problem.name());
  w.put_string(solver_description);
  q.coder.write(w);
  if (memory || !q.features.empty()) {
    w.put<std::uint32_t>(static_cast<std::uint32_t>(q.features.size()));
    for (const auto& f : q.features) {
      w.put_string(f.name);
      w.put<std::uint8_t>(f.sensor ? 1 : 0);
      w.put_string(f.text);
    }
  }
  if (memory) {
    w.put<std::uint32_t>(static_cast<std::uint32_t>(q.coder.groups().size()));
    for (const auto& g : q.coder.groups()) w.put<std::uint64_t>(g.memory);
    q.memory.write(w);
  }
  w.put_array<double>(q.weights);
  std::string bytes = std::move(w.bytes());
  append_crc(bytes);
  return bytes;
}

namespace {

std::vector<FeatureSpec> read_policy_features(BinaryReader& r, std::uint32_t version) {
  std::vector<FeatureSpec> out;
  const auto n = r.get<std::uint32_t>("feature count");
  if ((version < 3 && n < 1) || n > 256) r.fail("feature count", "out of range");
  for (std::uint32_t i = 0; i < n; ++i) {
    FeatureSpec f;
    f.name = r.get_string("feature name", 256);
    const auto kind = r.get<std::uint8_t>("feature kind");
    if (kind > 1) r.fail("feature kind", "unknown");
    f.sensor = kind == 1;
    f.text = r.get_string("feature text", 1 << 16);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

QFunction parse_policy(const Problem& problem, std::string_view bytes, const std::string& file) {
  if (bytes.size() < 8 || bytes.compare(0, 8, std::string_view(policy_magic, 8)) != 0)
    throw Error(fmt::format("{}: not a tile-coded policy file (bad magic bytes)", file));
  std::string_view body;
  if (!check_crc(bytes, body))
    throw Error(fmt::format("{}: corrupt policy file (checksum mismatch: truncated or modified)", file));
  BinaryReader r(body.substr(8), file);
  const auto version = r.get<std::uint32_t>("header version");
  if (version < 1 || version > 3)
    r.fail("header version", fmt::format("version {} is not supported (this program reads 1 to 3)", version));
  const auto hash = r.get<std::uint64_t>("space hash");
  const auto name = r.get_string("problem name", 4096);
  r.get_string("solver description", 1 << 16);
  if (hash != problem.space_hash())
    throw Error(
        fmt::format("{}: this policy was trained for problem '{}' whose state and action spaces differ from "
                    "those of '{}' (space hash {:016x}, this problem's {:016x}); refusing to use it",
                    file, name, problem.name(), hash, problem.space_hash()));
  auto groups = TileCoder::read(r);
  QFunction q;
  if (version >= 2) q.features = read_policy_features(r, version);
  if (version >= 3) {
    if (r.get<std::uint32_t>("memory group count") != groups.size())
      r.fail("memory group count", "does not match the tiling groups");
    for (auto& g : groups) g.memory = r.get<std::uint64_t>("group memory");
  }
  q.scope = FeatureScope::of(problem);
  try {
    q.coder = TileCoder(std::move(groups), problem.state_space(), problem.actions(), feature_names(q.features));
    FeatureEvaluator check(q.features, q.scope);  // the expressions and sensors fit this problem
  } catch (const Error& e) {
    throw Error(
        fmt::format("{}: the policy's tile coder does not fit problem '{}': {}", file, problem.name(), e.what()));
  }
  if (version >= 3) q.memory = TileMemory::read(r, q.coder);
  if (!q.memory.fits(q.coder)) r.fail("tile memory", "the tile coder has memory groups but the file no memory");
  q.weights = r.get_array<double>("weights", TileCoder::max_features);
  if (q.weights.size() != q.coder.size())
    r.fail("weights", fmt::format("{} weights, the tile coder needs {}", q.weights.size(), q.coder.size()));
  if (r.remaining() != 0) r.fail("end", "unexpected bytes after the weights");
  for (std::size_t i = 0; i < q.weights.size(); ++i)
    if (!std::isfinite(q.weights[i])) r.fail("weights", fmt::format("weight {} is not finite", i));
  return q;
}

void save_policy(const std::filesystem::path& file, const Problem& problem, const QFunction& q,
                 const std::string& solver_description) {
  write_atomic(file, policy_bytes(problem, q, solver_description));
}

std::shared_ptr<const QFunction> load_policy_file(const Problem& problem, const std::filesystem::path& file) {
  const std::string bytes = read_file(file);
  return std::make_shared<const QFunction>(parse_policy(problem, bytes, file.string()));
}

}  // namespace mdp::rl
