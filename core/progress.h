// A one-line progress display for long work: drawn on standard error only when it is a terminal, so piped and CI
// output stays clean. Thread-safe: workers call Advance() from any thread.
#pragma once

#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>

namespace reckon {

class Progress {
 public:
  /// `label` is printed before the count; `total` is the number of units of work (0 hides the display). The line
  /// is drawn at once, with 0 done.
  Progress(std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// One more unit done; `what` names it (shown on the line).
  void Advance(const std::string& what = "");
  /// Clears the line (also done by the destructor).
  void Finish();

  /// True when standard error is a terminal and progress lines are drawn.
  static bool Enabled();

 private:
  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  bool enabled_;
  bool finished_ = false;
};

}  // namespace reckon
