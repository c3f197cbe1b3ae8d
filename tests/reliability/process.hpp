#pragma once
// Running `mdp` as a child process: to completion, or killed with SIGKILL after a delay.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include "../common/temp_dir.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace mdp::reliability {

inline bool sanitized() {
  const char* v = std::getenv("MDP_SANITIZED");
  return v && std::string(v) == "1";
}

inline std::filesystem::path mountaincar() {
  return std::filesystem::path(MDP_SOURCE_DIR) / "examples/mountaincar/mountaincar.yaml";
}
inline std::filesystem::path cabin() { return std::filesystem::path(MDP_SOURCE_DIR) / "examples/cabin/paper.yaml"; }

struct Child {
  pid_t pid = -1;
};

/// Starts MDP_BINARY with `args`; its stdout and stderr go to `log`.
inline Child spawn_mdp(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> all{MDP_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  Child c;
  const int rc = posix_spawn(&c.pid, MDP_BINARY, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("posix_spawn failed");
  return c;
}

/// Waits for the child; returns its exit status, or 128 + signal when a signal ended it.
inline int wait_for(const Child& c) {
  int st = 0;
  while (::waitpid(c.pid, &st, 0) < 0) {}
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/// Runs `mdp args` to completion.
inline int run_mdp(const std::vector<std::string>& args, const std::filesystem::path& log) {
  return wait_for(spawn_mdp(args, log));
}

/// Starts `mdp args` and SIGKILLs it `delay` after `reached()` first holds, polled every 200 us.
/// Progress, not wall time, picks the moment: a loaded host (ctest -j) cannot make every child
/// finish before its kill. Returns the status (0 when it ended before).
template <class Reached>
int run_and_kill_after(const std::vector<std::string>& args, const std::filesystem::path& log, Reached reached,
                       std::chrono::microseconds delay) {
  const Child c = spawn_mdp(args, log);
  int st = 0;
  while (!reached()) {
    if (::waitpid(c.pid, &st, WNOHANG) == c.pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  std::this_thread::sleep_for(delay);
  ::kill(c.pid, SIGKILL);
  return wait_for(c);
}

inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using mdp::test::TempDir;  // tests/common/temp_dir.hpp

}  // namespace mdp::reliability
