// libFuzzer target: bytes as YAML problem text through the loader and `mdp validate`'s checks,
// then a few steps of every action and of every named controller. An mdp::Error is the expected
// outcome of bad input; any other exception, a crash, a sanitizer report, a leak or a hang is a
// finding. Run by `make fuzz` (see docs/reliability.md).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "mdp/config.hpp"
#include "mdp/error.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace {

mdp::Registry& registry() {
  // Built once (registration is the costly, input-independent part); intentionally never freed.
  static mdp::Registry* r = [] {
    auto* reg = new mdp::Registry;
    mdp::register_all_plugins(*reg);
    return reg;
  }();
  return *r;
}

// What `mdp validate` does after loading, plus a short rollout so step/observe see the model.
void exercise(const mdp::Problem& p) {
  mdp::ConfigNode::check_overrides_used(p.config());
  (void)p.resolved_yaml();
  (void)p.reward().worst();
  const auto& starts = p.test_scenarios();
  if (starts.empty()) return;
  auto ep = p.make_episode(7);
  const std::size_t actions = std::min<std::size_t>(p.actions().size(), 3);
  const int steps = std::min(p.horizon(), 8);
  for (std::size_t a = 0; a < actions; ++a) {
    p.reset(ep, starts[a % starts.size()]);
    for (int t = 0; t < steps && !ep.terminated; ++t) {
      p.observe(ep);
      p.step(ep, a);
    }
  }
  for (const auto& name : p.controller_names()) {
    auto c = p.make_named_controller(name);
    p.reset(ep, starts[0]);
    c->reset();
    for (int t = 0; t < 3 && !ep.terminated; ++t) p.step(ep, c->act(p.observe(ep)));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Relative file names (a fuzzy rule base) resolve against the cabin example's folder.
    auto p =
        mdp::Problem::load_string(text, "fuzz.yaml", registry(), {}, std::string(MDP_SOURCE_DIR) + "/examples/cabin");
    exercise(*p);
  } catch (const mdp::Error&) {
    // Bad input, reported with a message: the expected outcome.
  }
  return 0;
}
