// mdp report DIR: report.html rebuilt from a run folder's files (a compare's or a sweep's), or the
// page of a tuning's parameter file; the same folder gives the same page, byte for byte.
#include <fmt/format.h>

#include "app.hpp"
#include "report_html.hpp"

namespace mdp::app {

void add_report_command(CLI::App& app, Context&) {
  auto dir = std::make_shared<std::filesystem::path>();
  auto* cmd =
      app.add_subcommand("report",
                         "write report.html of a run folder (mdp compare, mdp sweep) or FILE.html of a tuning's "
                         "FILE.yaml, from its files only");
  cmd->add_option("run", *dir, "run folder, or a parameter file written by mdp tune")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->callback([dir] { fmt::print("wrote {}\n", write_report(*dir).string()); });
}

}  // namespace mdp::app
