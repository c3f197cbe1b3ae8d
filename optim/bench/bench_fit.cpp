// mdp-fit-bench: the CPU time of one calibration on one core (docs/calibration.md "Speed"):
// loads the problem, reads the logs, fits (threads = 1) and prints the estimates, evaluations and
// CPU seconds of the fit alone (no plots, no files).
//   mdp-fit-bench PROBLEM.yaml LOG.csv... [--set key=value ...] [--starts N] [--max-evals N]
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mdp/optim/fit.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/problem.hpp"
#include "mdp/run_log.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  std::string problem_file;
  std::vector<std::string> logs;
  std::vector<mdp::Override> overrides;
  mdp::optim::FitOptions options;
  options.threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--set" || a == "--starts" || a == "--max-evals") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--set") overrides.push_back(mdp::parse_override(v));
      if (a == "--starts") options.starts = std::atoi(v.c_str());
      if (a == "--max-evals") options.max_evals = std::atol(v.c_str());
    } else if (problem_file.empty()) {
      problem_file = a;
    } else {
      logs.push_back(a);
    }
  }
  if (problem_file.empty() || logs.empty()) {
    std::fprintf(stderr, "usage: mdp-fit-bench PROBLEM.yaml LOG.csv... [--set k=v] [--starts N] [--max-evals N]\n");
    return 2;
  }
  try {
    mdp::Registry registry;
    mdp::register_all_plugins(registry);
    const auto problem = mdp::Problem::load(problem_file, registry, overrides);
    std::vector<mdp::RunLog> runs;
    std::size_t rows = 0;
    for (const auto& l : logs) {
      runs.push_back(mdp::read_run_log(l, *problem));
      rows += runs.back().rows();
    }
    const double t0 = cpu_seconds();
    const auto r = mdp::optim::fit_logs(*problem, runs, options);
    const double cpu = cpu_seconds() - t0;
    for (const auto& p : r.parameters)
      fmt::print("{}{} = {:.6g} [{:.6g}, {:.6g}]\n", p.key, p.log.empty() ? "" : " (" + p.log + ")", p.estimate,
                 p.ci_lo, p.ci_hi);
    fmt::print(
        "{} logs, {} rows, {} parameters, {} evaluations: {:.2f} s CPU on one thread ({:.2f} ms per evaluation)\n",
        runs.size(), rows, r.parameters.size(), r.evals, cpu, 1e3 * cpu / static_cast<double>(r.evals));
  } catch (const mdp::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
