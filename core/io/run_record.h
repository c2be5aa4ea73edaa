// The record every run writes beside its outputs (run.json): what ran, with which options and seed, on which
// inputs (SHA-256 of each file, so that `sha256sum` can confirm them), and how long it took. A reviewer reruns a
// table from this record alone.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace reckon {

/// SHA-256 of a file's bytes as 64 lowercase hex digits. Throws InputError if the file cannot be read.
std::string Sha256OfFile(const std::string& path);

/// Sha256OfFile of each path, in order.
std::vector<std::string> Sha256OfFiles(const std::vector<std::string>& paths);

/// Every regular file under `path` (or `path` itself if it is a file), sorted, for checksumming.
std::vector<std::string> FilesUnder(const std::string& path);

/// The run record at `path` as written (WriteRunRecord): std::nullopt when the file cannot be opened; otherwise the
/// parsed value, a JSON object only when the file holds one (a discarded or other value: not a run record).
std::optional<nlohmann::json> ReadRunRecordJson(const std::string& path);

/// The files under `folder` but its run.json, as a run record's results.outputs: [{"file": path relative to the
/// folder}], sorted, each with its "sha256" too where `with_sha256`. What a later run into the same --out may replace
/// (core/io/output_folder.h); compare's checksums let a reader tell a complete set from a mixed one.
nlohmann::json ListOutputs(const std::string& folder, bool with_sha256 = false);

struct RunRecord {
  std::string command;                 ///< The subcommand ("compare", "epochs", ...).
  std::vector<std::string> argv;       ///< The whole command line as given.
  nlohmann::json options;              ///< The effective options, defaults included.
  std::uint64_t seed = 0;              ///< The seed of every random choice in the run (0 if none was made).
  std::vector<std::string> inputs;     ///< Input files; their checksums are computed when the record is written,
  std::vector<std::string> input_sha256;  ///< unless given here, one per input in order (a batch hashes each
                                          ///< deployment's inputs once for all its methods).
  nlohmann::json results;              ///< Headline results or counts, free form.
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

/// Writes `record` as JSON to `path` atomically (temporary name, then rename): version, command line, options, seed,
/// inputs with SHA-256, wall time since record.start, and the results.
void WriteRunRecord(const RunRecord& record, const std::string& path);
/// The JSON WriteRunRecord writes (inputs hashed now), for a caller that commits it together with other outputs.
std::string RunRecordText(const RunRecord& record);

/// `v` as a run record's number, or null where it is not finite (JSON has no NaN or infinity).
inline nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace reckon
