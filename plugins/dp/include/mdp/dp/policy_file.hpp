#pragma once
// DP policy files. The value tables are large and cheap to recompute, so a file holds the solver
// options and fingerprints of the problem it was solved for; loading recomputes (constants:
// grid solves its slices on load; constants: episode solves each episode's slice when it starts).
#include <filesystem>
#include <memory>

#include "mdp/dp/oracle.hpp"
#include "mdp/plugin.hpp"

namespace mdp::dp {

inline constexpr char kPolicyMagic[] = "MDPDP\x01\r\n";  ///< 8 bytes; the line ending catches text-mode damage

/// A fingerprint of what the values depend on: the model, reward, out-of-bounds rule, dt, horizon
/// and discount as resolved (defaults included).
std::uint64_t model_hash(const Problem& problem);
void write_policy_file(const std::filesystem::path& file, const Problem& problem, const DpOptions& options);
/// Refuses files for another problem (spaces or model) and damaged files, naming the reason.
std::unique_ptr<Controller> load_policy_file(const Problem& problem, const std::filesystem::path& file);

}  // namespace mdp::dp
