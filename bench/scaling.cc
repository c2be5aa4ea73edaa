// Prints the scaling curve of `reckon run`, file to file, for DCDR and the smoother side by side: simulated
// long deployments (2 s on-collar epochs, 12 fixes/h) of 1 day, 1 week and 1 month (and a year with --year), each
// run in its own process so that its peak RSS is its own. Stages come from the run record (run.json stage_s) and,
// for the smoother, from its solver summary. Issue 10 asks for linear growth: the ns/epoch column should not rise.
// Usage: bench_scaling [--year] [--format csv|netcdf] [DIR] (default DIR: a folder under /tmp, removed afterwards).
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/child_process.h"

namespace {
namespace fs = std::filesystem;

using reckon::bench::Measured;

Measured Run(const std::vector<std::string>& args, const std::string& log) {
  return reckon::bench::RunChild(RECKON_BINARY, args, log);
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// The smoother's own stages from its solver line: "...; 0.003 s (prepare 0.001, solve 0.002, ...)".
std::string SolverStages(const std::string& log) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    const std::size_t solver = line.find("  solver ");
    const std::size_t open = line.rfind("; ");
    if (solver != std::string::npos && open != std::string::npos) return line.substr(open + 2);
  }
  return "";
}

double Stage(const nlohmann::json& record, const char* name) {
  const nlohmann::json& s = record["results"]["stage_s"];
  return s.is_object() && s.contains(name) ? s[name].get<double>() : -1.0;
}

}  // namespace

int main(int argc, char** argv) {
  bool year = false;
  std::string format = "csv";
  std::string root = "/tmp/bench_scaling." + std::to_string(::getpid());
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--year") == 0) {
      year = true;
    } else if (std::strcmp(argv[i], "--format") == 0 && i + 1 < argc) {
      format = argv[++i];
    } else {
      root = argv[i];
      keep = true;
    }
  }
  std::vector<int> days = {1, 7, 30};
  if (year) days.push_back(365);
  std::printf("reckon run, file to file (%s outputs); simulated 2 s on-collar epochs, 12 fixes/h, speed model 4,0.1\n",
              format.c_str());
  std::printf("%5s %10s %-9s %8s %9s %8s %8s %8s %8s  %s\n", "days", "epochs", "method", "wall_s", "peak_MB",
              "read_s", "method_s", "write_s", "ns/epoch", "smoother stages");
  for (int d : days) {
    const std::string dir = root + "/d" + std::to_string(d);
    fs::create_directories(dir);
    const Measured sim = Run({"simulate", "--out", dir + "/data", "--seed", "3", "--long-days", std::to_string(d),
                              "--fixes-per-hour", "12"},
                             dir + "/simulate.log");
    if (sim.status != 0) {
      std::fprintf(stderr, "simulate failed for %d days (see %s/simulate.log)\n", d, dir.c_str());
      return 1;
    }
    for (const char* method : {"dcdr", "smoother"}) {
      const std::string out = dir + "/" + method, log = dir + "/" + method + ".log";
      // Without the map: it is drawn with gnuplot from a thinned copy, and its DR track would be counted as the
      // method's (docs/performance.md, "The scaling curve").
      const Measured m = Run({"run", dir + "/data/deployment.toml", "--method", method, "--speed-model", "4,0.1",
                              "--format", format, "--no-figure", "--out", out},
                             log);
      if (m.status != 0) {
        std::fprintf(stderr, "run --method %s failed for %d days (see %s)\n", method, d, log.c_str());
        return 1;
      }
      const nlohmann::json record = ReadJson(out + "/run.json");
      const double epochs = record["results"]["epochs"].get<double>();
      std::printf("%5d %10.0f %-9s %8.2f %9.0f %8.2f %8.2f %8.2f %8.0f  %s\n", d, epochs, method, m.wall_s, m.peak_mb,
                  Stage(record, "read_prepare"), Stage(record, "method"), Stage(record, "write"),
                  m.wall_s / epochs * 1e9, std::strcmp(method, "smoother") == 0 ? SolverStages(log).c_str() : "");
      std::fflush(stdout);
    }
    if (!keep) fs::remove_all(dir);
  }
  if (!keep) fs::remove_all(root);
  return 0;
}
