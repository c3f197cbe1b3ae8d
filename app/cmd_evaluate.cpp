// mdp evaluate: not built yet (its issue replaces this file).
#include "app.hpp"

namespace mdp::app {

void add_evaluate_command(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("evaluate", "evaluate controllers on the test scenario set (not available yet)");
  cmd->allow_extras();
  cmd->callback([] { throw Error("mdp evaluate is not available in this build yet"); });
}

}  // namespace mdp::app
