#pragma once
// The experiment behind `mdp compare` (and `make demo`).
#include <filesystem>
#include <string>
#include <vector>

#include "app.hpp"

namespace mdp::app {

struct CompareOptions {
  std::string problem_file;
  std::filesystem::path out;
  std::vector<std::string> sets;
  bool front = false;
  bool quick = false;
  bool tune = true;
  bool alpha = true;
  bool optimal = true;
  int seeds = 3;
  int threads = 0;
  long tune_evals = 0;
};

void run_compare(Context& ctx, const CompareOptions& options);

}  // namespace mdp::app
