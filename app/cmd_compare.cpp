// mdp compare: not built yet (its issue replaces this file).
#include "app.hpp"

namespace mdp::app {

void add_compare_command(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("compare", "the paper's experiment: train, tune, evaluate, tables and plots (not available yet)");
  cmd->allow_extras();
  cmd->callback([] { throw Error("mdp compare is not available in this build yet"); });
}

}  // namespace mdp::app
