// reckon batch --merge: the shards of a job array joined into the summary a single process would have written.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <map>

#include "eval/batch.h"
#include "core/error.h"
#include "core/io/run_record.h"

namespace reckon {
namespace fs = std::filesystem;
namespace {

struct ShardFile {
  std::string path;
  std::string dir;
  std::size_t k = 0, n = 0;
};

// Every summary.shard-K-of-N.csv in the folders given.
std::vector<ShardFile> FindShards(const std::vector<std::string>& dirs) {
  std::vector<ShardFile> shards;
  for (const std::string& dir : dirs) {
    if (!fs::is_directory(dir)) throw InputError(dir + ": no such folder; give the --out folders of batch --shard");
    std::size_t found = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      ShardFile s;
      unsigned long k = 0, n = 0;
      int end = 0;
      const std::string name = e.path().filename().string();
      if (std::sscanf(name.c_str(), "summary.shard-%lu-of-%lu.csv%n", &k, &n, &end) != 2 ||
          static_cast<std::size_t>(end) != name.size()) {
        continue;
      }
      if (n == 0 || k >= n) {
        throw InputError(e.path().string() + ": shard " + std::to_string(k) + " of " + std::to_string(n) +
                         " is impossible (need 0 <= K < N); it was not written by batch --shard K/N");
      }
      shards.push_back({e.path().string(), dir, k, n});
      ++found;
    }
    if (found == 0) {
      throw InputError(dir + ": no summary.shard-K-of-N.csv in it; give the --out folders of batch --shard");
    }
  }
  std::sort(shards.begin(), shards.end(), [](const ShardFile& a, const ShardFile& b) { return a.k < b.k; });
  return shards;
}

void CheckShardSet(const std::vector<ShardFile>& shards) {
  const std::size_t n = shards.front().n;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    if (shards[i].n != n) {
      throw InputError(shards[i].path + ": a shard of " + std::to_string(shards[i].n) + " where " +
                       shards.front().path + " is one of " + std::to_string(n) + "; merge the shards of one batch");
    }
    if (i > 0 && shards[i].k == shards[i - 1].k) {
      throw InputError(shards[i].path + " and " + shards[i - 1].path + " are both shard " +
                       std::to_string(shards[i].k) + "; give each shard's folder once");
    }
  }
  for (std::size_t k = 0, i = 0; k < n; ++k, ++i) {
    if (i >= shards.size() || shards[i].k != k) {
      throw InputError("shard " + std::to_string(k) + "/" + std::to_string(n) +
                       " is missing (no summary.shard-" + std::to_string(k) + "-of-" + std::to_string(n) +
                       ".csv); run it, or give its folder too");
    }
  }
}

double RecordedWallTime(const fs::path& record_path) {
  const std::optional<nlohmann::json> record = ReadRunRecordJson(record_path.string());
  return record && record->is_object() && record->contains("wall_time_s") && (*record)["wall_time_s"].is_number()
             ? (*record)["wall_time_s"].get<double>()
             : kNaN;
}

}  // namespace

std::vector<BatchRow> MergeBatches(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                   const std::vector<std::string>& argv, std::ostream& out) {
  RunRecord record;
  record.command = "batch";
  record.argv = argv;
  std::vector<ShardFile> shards = FindShards(shard_dirs);
  CheckShardSet(shards);
  std::string header;
  std::vector<BatchRow> rows;
  std::map<std::size_t, const ShardFile*> shard_of_index;
  for (const ShardFile& s : shards) {
    std::string this_header, extra;
    std::vector<BatchRow> part = ReadSummary(s.path, &this_header, &extra);
    if (header.empty()) header = this_header;
    if (this_header != header) {
      throw InputError(s.path + ": ran another batch than " + shards.front().path +
                       " (their first lines differ); merge the shards of one batch");
    }
    for (BatchRow& r : part) {
      if (r.index % s.n != s.k) {
        throw InputError(At(s.path, 0, "deployment " + std::to_string(r.index) + " does not belong to this shard"));
      }
      shard_of_index[r.index] = &s;
      rows.push_back(r);
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const BatchRow& a, const BatchRow& b) { return a.index < b.index; });
  const BatchOutputLock lock(out_dir, 0, 1);  // No shard may still be writing into out_dir.
  fs::create_directories(out_dir);
  for (BatchRow& r : rows) {
    const fs::path from = fs::path(shard_of_index[r.index]->dir) / r.id / r.method;
    const fs::path to = fs::path(out_dir) / r.id / r.method;
    const bool elsewhere = !fs::exists(to) || !fs::equivalent(from, to);
    // A row the shard reported ok is trusted only with its complete outputs: a folder removed or changed since would
    // be listed as done with no track, or with another one.
    const std::string incomplete = r.status == "ok" ? WhyMethodFolderIsIncomplete(from.string()) : "";
    if (!incomplete.empty()) {
      r.status = "failed";
      r.reason = "merge: " + incomplete + "; rerun that shard (batch resumes what is complete)";
      r.rms_m = r.dp = r.cv_rms_m = kNaN;
    }
    if (r.status == "ok" && elsewhere) {
      // Staged and swapped in whole, as batch writes it: a merge killed or failed midway leaves each method folder
      // with its previous complete set (tests/apps/batch_merge_faults.cmake).
      RemoveKilledRuns(to);
      WriteMethodFolder(to, [&from](const fs::path& staging) {
        for (const fs::directory_entry& e : fs::directory_iterator(from)) {
          if (e.is_regular_file()) fs::copy_file(e.path(), staging / e.path().filename());
        }
      });
    }
    r.wall_s = RecordedWallTime(to / "run.json");
  }
  WriteSummary((fs::path(out_dir) / "summary.csv").string(), header, "", rows);
  PrintSummaryTable(out, rows);
  record.options = {{"merge", shard_dirs}, {"out", out_dir}};
  for (const ShardFile& s : shards) record.inputs.push_back(s.path);
  record.results = {{"shards", shards.size()}, {"rows", rows.size()}};
  WriteRunRecord(record, (fs::path(out_dir) / "batch.run.json").string());
  out << "merged " << shards.size() << " shard(s) into " << out_dir << "/summary.csv\n";
  return rows;
}

}  // namespace reckon
