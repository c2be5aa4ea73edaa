#include "apps/common.h"

#include "core/progress.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace reckon::app {

std::vector<std::string>& CommandLine() {
  static std::vector<std::string> argv;
  return argv;
}

RunRecord StartRunRecord(const std::string& command, std::uint64_t seed) {
  RunRecord record;
  record.command = command;
  record.argv = CommandLine();
  record.seed = seed;
  return record;
}

PreparedDeployment ReadAndPrepare(const std::string& path, const ReadOverrides& overrides, unsigned threads) {
  Progress progress("reading " + path, 2);
  Deployment deployment = ReadDeployment(path, overrides, threads);
  progress.Advance("read; calibrating and making epochs");
  PreparedDeployment prepared = Prepare(std::move(deployment), threads);
  progress.Advance("prepared");
  return prepared;
}

}  // namespace reckon::app
