#include "cli/progress_line.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace vodoe::cli {

bool ProgressLine::DefaultEnabled() {
  const char* ci = std::getenv("CI");
  if (ci != nullptr && *ci != '\0' && std::string(ci) != "false" && std::string(ci) != "0") return false;
  return ::isatty(STDERR_FILENO) == 1;
}

ProgressLine::ProgressLine(std::string what, std::size_t total, std::string unit)
    : ProgressLine(std::move(what), total, std::move(unit), DefaultEnabled()) {}

ProgressLine::ProgressLine(std::string what, std::size_t total, std::string unit, bool enabled)
    : what_(std::move(what)), unit_(std::move(unit)), total_(total), enabled_(enabled),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::Advance(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  Draw(false);
}

void ProgressLine::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) Draw(true);
}

void ProgressLine::Draw(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  char eta[32] = "";
  if (!final && rate > 0 && done_ < total_) {
    std::snprintf(eta, sizeof eta, "  ETA %.0f s", static_cast<double>(total_ - done_) / rate);
  }
  std::fprintf(stderr, "\r%s %zu/%zu %s  %.1f/s%s%s", what_.c_str(), done_, total_, unit_.c_str(), rate, eta,
               final ? "\n" : "\033[K");
  std::fflush(stderr);
}

}  // namespace vodoe::cli
