// mdp: the one command-line program. Subcommands are added from their own files.
#include <cstdio>
#include <exception>

#include <fmt/format.h>

#include "app.hpp"
#include "mdp/plugins/all.hpp"
#include "mpi_runner.hpp"

int main(int argc, char** argv) {
  // MPI is initialised only under mpirun (and finalised when main returns); see docs/mpi.md.
  mdp::app::mpi::Session mpi_session(argc, argv);
  // With several ranks a failing rank ends them all: the others would wait for it for ever.
  auto fail = [&](int code) {
    if (mdp::app::mpi::distributed()) mpi_session.abort(code);
    return code;
  };
  mdp::app::Context ctx;
  ctx.start = mdp::app::run_start(std::vector<std::string>(argv, argv + argc));
  CLI::App app{"mdp: model-based optimisation of control problems posed as continuous-state MDPs"};
  app.require_subcommand(1);
  try {
    mdp::register_all_plugins(ctx.registry);
    using namespace mdp::app;
    for (auto add : {&add_validate_command, &add_list_command, &add_simulate_command, &add_evaluate_command,
                     &add_train_command, &add_tune_command, &add_compare_command, &add_sweep_command,
                     &add_bench_command, &add_report_command, &add_fit_command})
      add(app, ctx);
    // Only sweep, tune (--solver) and compare know how to share their work between ranks; anything
    // else would run N times over the same files (docs/mpi.md).
    for (auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
      if (sub->get_name() != "sweep" && sub->get_name() != "tune" && sub->get_name() != "compare")
        sub->preparse_callback([name = sub->get_name()](std::size_t) {
          if (mdp::app::mpi::distributed())
            throw mdp::Error(
                fmt::format("mdp {} runs in one process; under mpirun only `mdp sweep`, `mdp tune --solver` and "
                            "`mdp compare` are distributed (run it with -np 1 or without mpirun; see docs/mpi.md)",
                            name));
        });
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mdp::Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return fail(2);
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return fail(3);
  }
  return 0;
}
