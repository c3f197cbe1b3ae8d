// mdp tune: not built yet (its issue replaces this file).
#include "app.hpp"

namespace mdp::app {

void add_tune_command(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("tune", "tune a hand-coded controller's parameters with NLopt (not available yet)");
  cmd->allow_extras();
  cmd->callback([] { throw Error("mdp tune is not available in this build yet"); });
}

}  // namespace mdp::app
