// Small helpers the test folders share: capturing an InputError's message, and writing scratch input files.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace reckon::test {

/// Runs `f` and returns the InputError's message, or "" if nothing was thrown (so a missing error fails the
/// assertion that inspects the message).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// How far a value stored in one of an Epoch's or a CollarEpoch's floats (core/types.h) can be from the double it
/// was computed as: half a float's step, 2^-24 of the value (a float has a 24-bit significand).
inline double FloatStorage(double value) { return std::fabs(value) * 0x1p-24; }

inline bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Writes `text` to `path` byte for byte (creating its folder) and returns the path.
inline std::string WriteTestFile(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace reckon::test
