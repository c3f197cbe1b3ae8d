#include "mdp/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace mdp {

Progress::Progress(std::string label, long total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (!finished_ && enabled_ && tty_) std::fputs("\n", stderr);
}

void Progress::update(long done, const std::string& status) {
  if (!enabled_) return;
  std::lock_guard lock(mu_);
  if (!status.empty()) status_ = status;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.2 : 10.0)) return;
  last_ = now;
  draw(done, false);
}

void Progress::finish(const std::string& status) {
  if (!enabled_ || finished_) return;
  std::lock_guard lock(mu_);
  if (!status.empty()) status_ = status;
  draw(total_, true);
  finished_ = true;
}

void Progress::draw(long done, bool final) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  const double frac = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  if (tty_) {
    const int width = 24;
    const int fill = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(width, '.');
    fmt::print(stderr, "\r{} [{}] {}/{} {:.0f}/s ETA {:.0f}s {}\033[K{}", label_, bar, done, total_, rate, eta, status_,
               final ? "\n" : "");
  } else {
    fmt::print(stderr, "{}: {}/{} ({:.0f}%) {:.0f}/s elapsed {:.0f}s ETA {:.0f}s {}\n", label_, done, total_,
               frac * 100, rate, el, eta, status_);
  }
  std::fflush(stderr);
}

}  // namespace mdp
