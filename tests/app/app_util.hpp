#pragma once
// Running the `mdp` binary from tests and reading what it wrote.
#include <stdlib.h>
#include <sys/wait.h>
#include "../common/temp_dir.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mdp::apptest {

inline std::filesystem::path source_dir() { return MDP_SOURCE_DIR; }
inline std::filesystem::path cabin_file() { return source_dir() / "examples/cabin/paper.yaml"; }

/// Under the sanitizers (MDP_SANITIZED=1, `make sanitize`) everything runs ~5-10x slower.
inline bool sanitized() {
  const char* v = std::getenv("MDP_SANITIZED");
  return v && std::string(v) == "1";
}

struct RunResult {
  int status = -1;     ///< exit status (-1: did not exit normally)
  std::string output;  ///< stdout and stderr together
};

/// Runs `mdp ARGS` (ARGS already shell-quoted where needed), output captured.
inline RunResult run_mdp(const std::string& args) {
  RunResult r;
  const std::string cmd = std::string("'") + MDP_BINARY + "' " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe.get())) > 0) r.output.append(buf.data(), n);
  const int st = ::pclose(pipe.release());
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::string quote(const std::filesystem::path& p) {
  std::string q(1, '\'');  // (appends: GCC 12 warns falsely about "'" + string)
  q.append(p.string());
  q.push_back('\'');
  return q;
}

inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

inline std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// scenarios.csv's `figure` column per row, in scenario order.
inline std::map<std::string, std::vector<double>> per_scenario(const std::filesystem::path& csv,
                                                               const std::string& figure) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  const auto head = split(line, ',');
  const auto col = static_cast<std::size_t>(std::find(head.begin(), head.end(), figure) - head.begin());
  std::map<std::string, std::vector<double>> out;
  while (std::getline(in, line))
    if (!line.empty()) {
      const auto cells = split(line, ',');
      out[cells[0]].push_back(std::stod(cells.at(col)));
    }
  return out;
}

using mdp::test::TempDir;  // tests/common/temp_dir.hpp

}  // namespace mdp::apptest
