// What the fuzz targets share: the input as a regular file the readers can open by path (they take paths, as the
// command line does), written to one memory-backed file per process.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"

namespace reckon::fuzz {

/// Replaces the contents of this process's memory file with `bytes` and returns a path that opens it (a regular
/// file: /proc/self/fd/N of a memfd). `slot` picks one of a few files, for targets that need several at once.
std::string AsFile(std::string_view bytes, int slot = 0);

/// A folder private to this process (created once, in /dev/shm where it exists), for targets that need files with
/// given names.
const std::string& ScratchFolder();

/// Writes `bytes` to `path`, replacing its contents in place (the same inode each time).
void WriteInPlace(const std::string& path, std::string_view bytes);

/// Splits the input at the first occurrence of `separator`: the part before, and (in *rest) the part after.
std::string_view SplitAt(std::string_view* rest, std::string_view separator);

/// Writes the input to `path` and calls read(path). An InputError, or a filesystem_error (a path the system refuses,
/// which main() reports with exit status 2), is a refusal; anything else escapes to libFuzzer as a finding.
template <typename Read>
void WriteAndRead(const std::string& path, const std::uint8_t* data, std::size_t size, Read read) {
  WriteInPlace(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    read(path);
  } catch (const InputError&) {
  } catch (const std::filesystem::filesystem_error&) {
  }
}

}  // namespace reckon::fuzz
