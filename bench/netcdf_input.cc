// Prints what reading on-collar epochs from netCDF instead of CSV saves, file to file: converts a deployment's
// epochs.csv (as `reckon simulate --long-days` writes it) to epochs.nc beside it, then runs `reckon run --method
// dcdr` on both descriptions, each in its own process (wall time, peak RSS, read stage), and checks that the two
// tracks are the same bytes.
// Usage: bench_netcdf_input SIMULATED_DEPLOYMENT_FOLDER (holding deployment.toml and epochs.csv).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/child_process.h"
#include "core/io/netcdf_io.h"
#include "core/io/netcdf_tables.h"
#include "core/io/readers.h"

namespace {
namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench_netcdf_input FOLDER (a reckon simulate --long-days output)\n");
    return 2;
  }
  const fs::path dir = argv[1];
  std::string toml = Slurp(dir / "deployment.toml");
  const std::size_t at = toml.find("\"epochs.csv\"");
  if (at == std::string::npos) {
    std::fprintf(stderr, "%s/deployment.toml has no epochs = \"epochs.csv\"\n", dir.c_str());
    return 2;
  }
  {
    reckon::ReadReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<reckon::CollarEpoch> epochs = reckon::ReadCollarEpochsCsv((dir / "epochs.csv").string(), &report);
    const auto t1 = std::chrono::steady_clock::now();
    reckon::WriteNetcdf((dir / "epochs.nc").string(), reckon::CollarEpochsTable(epochs, "converted"));
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("converted %zu epochs: read CSV %.2f s, wrote netCDF %.2f s; %.0f MB -> %.0f MB\n", epochs.size(),
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
                fs::file_size(dir / "epochs.csv") / 1e6, fs::file_size(dir / "epochs.nc") / 1e6);
  }
  toml.replace(at, 12, "\"epochs.nc\"");
  std::ofstream(dir / "deployment-nc.toml") << toml;
  std::printf("%-8s %8s %9s %8s\n", "epochs", "wall_s", "peak_MB", "read_s");
  std::string tracks[2];
  const char* const kinds[] = {"csv", "netcdf"};
  const char* const descriptions[] = {"deployment.toml", "deployment-nc.toml"};
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / (std::string("bench-") + kinds[k]);
    const reckon::bench::Measured m =
        reckon::bench::RunChild(RECKON_BINARY,
                                {"run", (dir / descriptions[k]).string(), "--method", "dcdr", "--speed-model",
                                 "4,0.1", "--out", out.string()},
                                out.string() + ".log");
    if (m.status != 0) {
      std::fprintf(stderr, "run failed on %s (see %s.log)\n", descriptions[k], out.c_str());
      return 1;
    }
    std::ifstream record(out / "run.json");
    const nlohmann::json j = nlohmann::json::parse(record, nullptr, false);
    std::printf("%-8s %8.2f %9.0f %8.2f\n", kinds[k], m.wall_s, m.peak_mb,
                j["results"]["stage_s"]["read_prepare"].get<double>());
    tracks[k] = Slurp(out / "track.csv");
  }
  std::printf("tracks identical: %s\n", tracks[0] == tracks[1] ? "yes" : "NO");
  return tracks[0] == tracks[1] ? 0 : 1;
}
