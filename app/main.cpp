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
    for (auto add : {&mdp::app::add_validate_command, &mdp::app::add_list_command, &mdp::app::add_simulate_command})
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
