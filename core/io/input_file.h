// Opening the files a run reads. Every input goes through OpenInputFile, which refuses anything but a regular file
// before a read could block on it (a FIFO, a terminal, a device) and remembers the file, so that an output of the
// same run can be refused when it would overwrite one of its own inputs (core/io/output.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace reckon {

/// Opens `path` read-only and returns the descriptor (the caller closes it). Throws InputError naming the path if
/// it cannot be opened or is not a regular file; the open never blocks. The file is recorded as an input of this
/// process (thread-safe).
int OpenInputFile(const std::string& path);

/// Reads a whole regular file of at most `max_bytes` through OpenInputFile. Throws InputError naming the path if
/// it is larger (`what` says what the file should be, e.g. "a deployment description").
std::string ReadInputFile(const std::string& path, std::size_t max_bytes, const std::string& what);

/// The input `path` is the same file as (device and inode), or "" if it is none of this process's inputs.
std::string InputMatching(const std::string& path);

/// Every input read so far by this process, as opened (for an output folder that must not hold any of them).
std::vector<std::string> InputsRead();

}  // namespace reckon
