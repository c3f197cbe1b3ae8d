// mdp bench: not built yet (its issue replaces this file).
#include "app.hpp"

namespace mdp::app {

void add_bench_command(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("bench", "benchmark simulation and learning speed (not available yet)");
  cmd->allow_extras();
  cmd->callback([] { throw Error("mdp bench is not available in this build yet"); });
}

}  // namespace mdp::app
