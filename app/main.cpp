// mdp: the one command-line program. Subcommands are added from their own files.
#include <cstdio>
#include <exception>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/plugins/all.hpp"

int main(int argc, char** argv) {
  mdp::app::Context ctx;
  CLI::App app{"mdp: model-based optimisation of control problems posed as continuous-state MDPs"};
  app.require_subcommand(1);
  try {
    mdp::register_all_plugins(ctx.registry);
    using namespace mdp::app;
    for (auto add : {&add_validate_command, &add_list_command, &add_simulate_command, &add_evaluate_command,
                     &add_train_command, &add_tune_command, &add_compare_command, &add_sweep_command,
                     &add_bench_command})
      add(app, ctx);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mdp::Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 3;
  }
  return 0;
}
