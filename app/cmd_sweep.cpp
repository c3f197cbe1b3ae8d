// mdp sweep: not built yet (its issue replaces this file).
#include "app.hpp"

namespace mdp::app {

void add_sweep_command(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("sweep", "train and evaluate over a grid of settings (not available yet)");
  cmd->allow_extras();
  cmd->callback([] { throw Error("mdp sweep is not available in this build yet"); });
}

}  // namespace mdp::app
