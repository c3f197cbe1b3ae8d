#pragma once
// A progress bar on a terminal (done/total, rate, ETA, status); plain periodic lines otherwise.
#include <chrono>
#include <mutex>
#include <string>

namespace mdp {

class Progress {
 public:
  Progress(std::string label, long total, bool enabled = true);
  ~Progress();
  void update(long done, const std::string& status = {});
  void finish(const std::string& status = {});

 private:
  void draw(long done, bool final);
  std::string label_;
  long total_;
  bool enabled_;
  bool tty_;
  std::string status_;
  std::chrono::steady_clock::time_point start_, last_;
  std::mutex mu_;
  bool finished_ = false;
};

}  // namespace mdp
