// A loaded problem's configuration document is frozen: building from it later records nothing,
// a write throws mdp::Error, and detached() copies record privately (the data race of issue 16).
#include <gtest/gtest.h>

#include <string>

#include "mdp/config.hpp"
#include "mdp/error.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"

namespace mdp::test {
namespace {

TEST(FrozenConfig, WritesToAFrozenDocumentThrowAndDetachedCopiesRecordPrivately) {
  auto root = ConfigNode::load_string("a: 1\nb: {c: 2}\n", "doc.yaml", {parse_override("b.c=3")});
  EXPECT_EQ(root.number("a"), 1.0);
  const std::string before = resolved_yaml(root.document());
  root.shared_document()->frozen = true;
  try {
    root.number("a");
    FAIL() << "a frozen document was read (and so written) without an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frozen"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("doc.yaml"), std::string::npos) << e.what();
  }
  const auto copy = root.detached();
  EXPECT_EQ(copy.number("a"), 1.0);
  EXPECT_EQ(copy.child("b").number("c"), 3.0);  // overrides apply in the copy
  EXPECT_NO_THROW(ConfigNode::check_overrides_used(copy.document()));
  EXPECT_EQ(resolved_yaml(root.document()), before);
  EXPECT_FALSE(root.document().overrides[0].used);
}

TEST(FrozenConfig, DetachedCopiesKeepPositionsInErrors) {
  auto root = ConfigNode::load_string("a: 1\nb:\n  c: x\n", "doc.yaml");
  root.shared_document()->frozen = true;
  try {
    root.detached().child("b").number("c");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("doc.yaml:3:"), std::string::npos) << e.what();
  }
}

TEST(FrozenConfig, LoadedProblemIsFrozenAndBuildingFromItRecordsNothing) {
  Registry registry;
  register_all_plugins(registry);
  const auto p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry,
                               {parse_override("solver.alpha=0.02")});
  EXPECT_TRUE(p->config().frozen);
  const std::string resolved = p->resolved_yaml();
  EXPECT_NE(resolved.find("alpha: 0.02"), std::string::npos);  // recorded while loading
  for (const auto& name : p->controller_names()) EXPECT_TRUE(p->make_named_controller(name));
  EXPECT_TRUE(p->make_solver());
  EXPECT_TRUE(p->make_solver("sarsa-lambda"));  // the file's own type: its section
  EXPECT_EQ(p->resolved_yaml(), resolved);
}

TEST(FrozenConfig, ASolverTypeGivenAtLoadIsBuiltAndRecorded) {
  Registry registry;
  register_all_plugins(registry);
  // Another type than the file's reads --set solver.* only (the file's section is not its own).
  const auto p = Problem::load(std::string(MDP_SOURCE_DIR) + "/examples/cabin/paper.yaml", registry,
                               {parse_override("solver.controller=bang-bang-avg")}, "nlopt-tune");
  EXPECT_EQ(p->solver_type(), "nlopt-tune");
  const auto resolved = p->resolved_yaml();
  EXPECT_NE(resolved.find("type: nlopt-tune"), std::string::npos) << resolved;
  EXPECT_EQ(resolved.find("lambda"), std::string::npos) << resolved;
  EXPECT_NO_THROW(ConfigNode::check_overrides_used(p->config()));
  EXPECT_TRUE(p->make_solver());
}

}  // namespace
}  // namespace mdp::test
