// For benchmarks that run the real reckon binary: a child process's wall time and its own peak memory.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "core/time.h"

namespace reckon::bench {

struct Measured {
  double wall_s = 0.0;
  double peak_mb = 0.0;
  int status = -1;
};

/// Runs `binary` with `args` in a child process, its standard output to `log`.
inline Measured RunChild(const std::string& binary, const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> copy = args;
  copy.insert(copy.begin(), binary);
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);  // Or the child would print what is buffered once more.
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stdout)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Measured m;
  struct rusage usage {};
  int status = 0;
  wait4(pid, &status, 0, &usage);
  m.wall_s = reckon::Seconds(t0);
  m.peak_mb = usage.ru_maxrss / 1024.0;  // Linux reports kilobytes.
  m.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return m;
}

}  // namespace reckon::bench
