#include "fuzz/fuzz_support.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace reckon::fuzz {

std::string AsFile(std::string_view bytes, int slot) {
  static int fds[4] = {-1, -1, -1, -1};
  int& fd = fds[slot & 3];
  if (fd < 0) fd = ::memfd_create("reckon-fuzz", MFD_CLOEXEC);
  if (fd < 0) std::abort();
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size())) {
    std::abort();
  }
  return "/proc/self/fd/" + std::to_string(fd);
}

const std::string& ScratchFolder() {
  static const std::string folder = [] {
    // Memory-backed where there is one: a disk file system's truncate-and-write per execution is I/O-bound (ext4 on
    // this machine: 270 executions/s, against thousands on tmpfs).
    const std::filesystem::path base =
        std::filesystem::is_directory("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
    // fuzz/run.sh names the folder (and removes it afterwards: libFuzzer ends without running atexit handlers).
    const char* given = std::getenv("RECKON_FUZZ_SCRATCH");
    const std::string dir =
        given != nullptr ? std::string(given) : (base / ("reckon-fuzz-" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    return dir;
  }();
  return folder;
}

void WriteInPlace(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) std::abort();
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size())) {
    std::abort();
  }
  ::close(fd);
}

std::string_view SplitAt(std::string_view* rest, std::string_view separator) {
  const std::size_t at = rest->find(separator);
  if (at == std::string_view::npos) {
    const std::string_view all = *rest;
    *rest = {};
    return all;
  }
  const std::string_view head = rest->substr(0, at);
  rest->remove_prefix(at + separator.size());
  return head;
}

}  // namespace reckon::fuzz
