// A one-line progress display for long work ("simulating 37/160 flights  12.3/s  ETA 10 s"),
// redrawn in place on a terminal and silent otherwise (redirected output, or CI=true), so
// logs and CI output stay clean.
//
//   ProgressLine progress("simulating", flights.size(), "flights");
//   for (...) { ...; progress.Advance(); }
//   progress.Finish();
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace vodoe::cli {

class ProgressLine {
 public:
  // `enabled` defaults to: standard error is a terminal and the CI variable is not set.
  ProgressLine(std::string what, std::size_t total, std::string unit);
  ProgressLine(std::string what, std::size_t total, std::string unit, bool enabled);
  ~ProgressLine();

  // Counts `n` more items done; thread-safe; redraws at most ten times a second.
  void Advance(std::size_t n = 1);
  // Draws the final line and a newline (once).
  void Finish();

  static bool DefaultEnabled();

 private:
  void Draw(bool final);

  std::string what_;
  std::string unit_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace vodoe::cli
