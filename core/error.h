// The one error type reckon throws for bad input. Its message names the file (and line, or the deployment), says
// what is wrong and what to do, so that the command line can print it as it is and exit non-zero.
// Programmer errors (broken invariants) are assert()s, not InputErrors.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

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

}  // namespace reckon
