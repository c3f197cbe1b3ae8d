#pragma once
// Helpers shared by the core tests: example files, text edits, error capture, running `mdp`.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "../common/error_of.hpp"
#include "../common/temp_dir.hpp"
#include "mdp/error.hpp"
#include "mdp/io.hpp"

namespace mdp::test {

inline std::filesystem::path source_dir() { return MDP_SOURCE_DIR; }
inline std::filesystem::path mountaincar_file() { return source_dir() / "examples/mountaincar/mountaincar.yaml"; }
inline std::string mountaincar_yaml() { return read_file(mountaincar_file()); }

/// Replaces the one occurrence of `from` in `text` (a test edit that does not apply is a test bug).
inline std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "edit target not found: " << from;
  if (pos == std::string::npos) return text;
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "edit target not unique: " << from;
  std::string out = text;
  out.replace(pos, from.size(), to);
  return out;
}

struct RunResult {
  int status = -1;     ///< exit status (-1: did not exit normally)
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command, capturing its combined output.
inline RunResult run(const std::string& command) {
  RunResult r;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen((command + " 2>&1").c_str(), "r"), ::pclose);
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe.get())) > 0) r.output.append(buf.data(), n);
  const int st = ::pclose(pipe.release());
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// `mdp ARGS` (the binary under test), output captured.
inline RunResult run_mdp(const std::string& args) { return run(std::string("'") + MDP_BINARY + "' " + args); }

/// Workload scale: tests shrink their loops under the sanitizers (MDP_SANITIZED=1).
inline bool sanitized() {
  const char* v = std::getenv("MDP_SANITIZED");
  return v && std::string(v) == "1";
}

}  // namespace mdp::test
