// mdp train: not built yet (its issue replaces this file).
#include "app.hpp"

namespace mdp::app {

void add_train_command(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("train", "train a policy with the problem's solver (not available yet)");
  cmd->allow_extras();
  cmd->callback([] { throw Error("mdp train is not available in this build yet"); });
}

}  // namespace mdp::app
