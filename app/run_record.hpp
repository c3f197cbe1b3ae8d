#pragma once
// run.json (issue 30): what produced a run folder (the command line, where and when it ran, the
// version, its wall and CPU time and its timings), beside results.json, whose content must not
// depend on where or when the run was made.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mdp::app {

/// The start of a command: its arguments and clocks.
struct RunStart {
  std::vector<std::string> argv;
  std::chrono::system_clock::time_point utc = std::chrono::system_clock::now();
  std::chrono::steady_clock::time_point steady = std::chrono::steady_clock::now();
  double cpu_seconds = 0;  ///< process CPU time at the start
};
RunStart run_start(const std::vector<std::string>& argv);

/// The source tree's commit `mdp` was built from ("+modified" when it had changes; cmake/git_version.cmake).
std::string_view git_commit();

/// Writes FILE (run.json) atomically: {"command", "command_line", "working_directory", "git_commit",
/// "started_utc", "wall_seconds", "cpu_seconds", "threads", "timing_seconds": timings}.
void write_run_record(const std::filesystem::path& file, const RunStart& start, const nlohmann::json& timings);

}  // namespace mdp::app
