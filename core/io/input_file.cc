#include "core/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <utility>

#include "core/error.h"

namespace reckon {
namespace {

struct InputIdentity {
  dev_t device;
  ino_t inode;
  std::string path;
};

// Trials are read on several threads (reckon compare), so the list is guarded.
std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}
std::vector<InputIdentity>& Registry() {
  static std::vector<InputIdentity> inputs;
  return inputs;
}

}  // namespace

int OpenInputFile(const std::string& path) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever. It has no effect on the
  // regular files that pass the check below, and is cleared for them anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    throw InputError(At(path, 0, "cannot open the file: " + std::string(std::strerror(errno)) +
                                     "; check the path (relative paths in a description are relative to it)"));
  }
  struct stat info;
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw InputError(At(path, 0, "not a regular file (a folder, FIFO, device or socket); give the path of a file"));
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const InputIdentity& in : Registry()) {
    if (in.device == info.st_dev && in.inode == info.st_ino) return fd;  // Read before (a rerun in-process).
  }
  Registry().push_back({info.st_dev, info.st_ino, path});
  return fd;
}

std::string ReadInputFile(const std::string& path, std::size_t max_bytes, const std::string& what) {
  const int fd = OpenInputFile(path);
  struct stat info;
  if (::fstat(fd, &info) != 0 || static_cast<std::size_t>(info.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(At(path, 0, "larger than " + std::to_string(max_bytes / 1024) + " KiB; expected " + what +
                                     ", which is a small text file"));
  }
  std::string text(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(done);
  return text;
}

std::string InputMatching(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) return "";
  std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const InputIdentity& in : Registry()) {
    if (in.device == info.st_dev && in.inode == info.st_ino) return in.path;
  }
  return "";
}

std::vector<std::string> InputsRead() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> paths;
  for (const InputIdentity& in : Registry()) paths.push_back(in.path);
  return paths;
}

}  // namespace reckon
