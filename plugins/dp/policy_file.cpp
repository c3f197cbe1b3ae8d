#include "mdp/dp/policy_file.hpp"

#include <cstring>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "mdp/error.hpp"
#include "mdp/io.hpp"

namespace mdp::dp {
namespace {

constexpr std::uint32_t kVersion = 1;
const std::string kMagic(kPolicyMagic, 8);

}  // namespace

std::uint64_t model_hash(const Problem& p) {
  const YAML::Node& resolved = p.config().resolved;
  std::uint64_t h = fnv1a("libmdp dp model v1");
  for (const char* key : {"transition", "reward", "out_of_bounds", "dt", "horizon", "discount"}) {
    h = fnv1a(key, h);
    const YAML::Node n = resolved[key];
    if (!n.IsDefined() || n.IsNull()) continue;
    YAML::Emitter e;
    e << n;
    h = fnv1a(e.c_str(), h);
  }
  return h;
}

void write_policy_file(const std::filesystem::path& file, const Problem& p, const DpOptions& o) {
  BinaryWriter w;
  w.bytes().append(kMagic);
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint64_t>(p.space_hash());
  w.put<std::uint64_t>(model_hash(p));
  w.put<std::int32_t>(p.horizon());
  w.put_string(p.name());
  w.put_string(options_yaml(o));
  w.put<std::uint32_t>(crc32(w.bytes()));
  write_atomic(file, w.bytes());
}

std::unique_ptr<Controller> load_policy_file(const Problem& p, const std::filesystem::path& file) {
  const std::string bytes = read_file(file);
  const std::string name = file.string();
  if (bytes.size() < kMagic.size() + 4 || bytes.compare(0, kMagic.size(), kMagic) != 0)
    throw Error(fmt::format("{}: not a dynamic-programming policy file", name));
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  if (crc32(std::string_view(bytes).substr(0, bytes.size() - 4)) != stored)
    throw Error(fmt::format("{}: corrupt dynamic-programming policy file (checksum mismatch)", name));
  BinaryReader r(std::string_view(bytes).substr(kMagic.size(), bytes.size() - kMagic.size() - 4), name);
  const auto version = r.get<std::uint32_t>("version");
  if (version != kVersion)
    r.fail("version", fmt::format("format version {} (this program reads {})", version, kVersion));
  const auto space = r.get<std::uint64_t>("space hash");
  const auto model = r.get<std::uint64_t>("model hash");
  const auto horizon = r.get<std::int32_t>("horizon");
  const std::string problem_name = r.get_string("problem name");
  const std::string yaml = r.get_string("options");
  if (space != p.space_hash())
    throw Error(fmt::format("{}: this policy was solved for problem '{}' with other state or action spaces than '{}'",
                            name, problem_name, p.name()));
  if (horizon != p.horizon())
    throw Error(fmt::format("{}: this policy was solved for a horizon of {} steps; the problem has {}", name, horizon,
                            p.horizon()));
  if (model != model_hash(p))
    throw Error(
        fmt::format("{}: this policy was solved for another model, reward or discount than '{}' has now; "
                    "solve again",
                    name, p.name()));
  const auto node = ConfigNode::load_string(yaml, name + " (solver options)");
  const DpOptions o = read_options(p, node);
  node.finish();
  return make_policy(p, o);
}

}  // namespace mdp::dp
