#pragma once
// The CSV files training writes (learning_curve.csv, timing.csv): a header line, then numbers.
#include <filesystem>
#include <string>
#include <vector>

namespace mdp::app {

/// Columns by header name; rows with the wrong number of cells are dropped.
struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /// Index of the column called `name`, -1 when absent.
  int col(const std::string& name) const;
};

/// Reads `file` (a missing or unreadable file is an mdp::Error naming it).
NumericCsv read_numeric_csv(const std::filesystem::path& file);

}  // namespace mdp::app
