// The one error type reckon throws for bad input. Its message names the file (and line, or the deployment), says
// what is wrong and what to do, so that the command line can print it as it is and exit non-zero.
// Programmer errors (broken invariants) are assert()s, not InputErrors.
#pragma once

#include <cerrno>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace reckon {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A study or batch finished with some of its deployments left out (each reported with its reason; the outputs hold
/// the rest). The command line prints it and exits with status 3, so that a script sees that something failed.
class PartialFailure : public std::runtime_error {
 public:
  explicit PartialFailure(const std::string& message) : std::runtime_error(message) {}
};

/// "FILE:LINE: WHAT" (LINE is 1-based as an editor shows it; 0 means the file as a whole).
inline std::string At(const std::string& file, std::size_t line, const std::string& what) {
  return line == 0 ? file + ": " + what : file + ":" + std::to_string(line) + ": " + what;
}

/// Text from an input file as a message may quote it: at most `max_chars` bytes (then "..."), and every byte that
/// is not printable ASCII or part of UTF-8 shown as '?', so that a binary or huge field cannot flood the terminal.
inline std::string ShownText(std::string_view text, std::size_t max_chars = 40) {
  std::string shown;
  const std::size_t n = text.size() < max_chars ? text.size() : max_chars;
  shown.reserve(n + 3);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    shown.push_back((c >= 0x20 && c < 0x7f) || c >= 0x80 ? static_cast<char>(c) : '?');
  }
  if (text.size() > max_chars) shown += "...";
  return shown;
}

/// A number as a message shows it (printf's %g: 0.5, 1e+20).
inline std::string ShownNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

/// printf into a string, for messages and printed summaries: Formatted("%.1f s", t). Any length.
std::string Formatted(const char* format, ...) __attribute__((format(printf, 1, 2)));
inline std::string Formatted(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

/// What errno says, for a message about a failed system call.
inline std::string ErrnoText() { return std::strerror(errno); }

}  // namespace reckon
