// `reckon batch`: `run` with one or several methods on every deployment of a study, over a pool of worker threads,
// each deployment isolated from the others' failures, resumable from the run records, and split into shards for a
// job array. Layout of the output folder (docs/batch.md):
//   DIR/<deployment id>/<method>/{track.csv, fixes.csv, bias.csv, run.json}   as `run` writes them
//   DIR/summary.csv                  one row per deployment and method (summary.shard-K-of-N.csv for a shard)
//   DIR/batch.run.json               the batch's run record (batch.shard-K-of-N.run.json for a shard)
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ostream>

#include "eval/run.h"
#include "core/types.h"

namespace reckon {

class OutputLock;

/// A batch's hold on its --out, for as long as it writes there (core/io/output_folder.h OutputLock, whose lock files
/// lie beside the folder): an unsharded batch, or a merge, holds the folder's lock alone, as `run` and `compare` do;
/// the shards of a job array share it (they write disjoint deployments into one folder) and each holds its own
/// shard's lock (`.DIR.shard-K-of-N.lock`) alone. A second batch into the same --out, or a second copy of a shard,
/// stops with InputError naming the first's process.
class BatchOutputLock {
 public:
  BatchOutputLock(const std::string& out_dir, std::size_t shard_index, std::size_t shard_count);
  ~BatchOutputLock();
  BatchOutputLock(const BatchOutputLock&) = delete;
  BatchOutputLock& operator=(const BatchOutputLock&) = delete;

 private:
  std::unique_ptr<OutputLock> folder_;
  std::unique_ptr<OutputLock> shard_;
};

struct BatchOptions {
  /// The methods run on each deployment, in the order given (--method dcdr,smoother). Default: the smoother.
  std::vector<Method> methods = {Method::kSmoother};
  /// Everything else `run` takes; its `method` is replaced by each of `methods` in turn.
  RunOptions run;
  /// Worker threads across deployments (0 = all cores). Outputs do not depend on it.
  unsigned threads = 0;
  /// --shard K/N: only the deployments at positions K, K+N, K+2N, ... of the study (0 <= K < N).
  std::size_t shard_index = 0;
  std::size_t shard_count = 1;
  /// Skip a deployment and method whose outputs are complete and whose run record has the same options and input
  /// checksums (false: redo everything, --no-resume).
  bool resume = true;
  /// The command line that runs the batch, recorded in every run record it writes.
  std::vector<std::string> argv;

  bool IsValid(std::string* error) const;
  /// "summary.csv" alone, "summary.shard-K-of-N.csv" for a shard; likewise for the run record.
  std::string SummaryName() const;
  std::string RecordName() const;
};

/// Parses "K/N" (0 <= K < N) into the shard fields; throws InputError naming --shard otherwise.
void ParseShard(const std::string& text, BatchOptions* options);

/// One row of the summary: one deployment, one method.
struct BatchRow {
  std::size_t index = 0;  ///< Position of the deployment in the study (0-based).
  std::string id;         ///< The deployment's id; its path when the id could not be read.
  std::string method;
  std::string status;     ///< "ok" or "failed".
  std::size_t epochs = 0, fixes = 0, points = 0;
  double rms_m = kNaN;     ///< 2D-RMS against the 1 Hz GPS (with a fix schedule drawn from dense GPS).
  double dp = kNaN;        ///< D_p against the 1 Hz GPS.
  double cv_rms_m = kNaN;  ///< Cross-validation RMS at held-out fixes (--cross-validate).
  std::string reason;      ///< Why it failed (one line).
  // Not part of summary.csv, which must not depend on the machine or on what was redone:
  double wall_s = kNaN;    ///< Time the method took (or took when it was run, for a skipped one), seconds.
  bool skipped = false;    ///< Up to date from an earlier run.
};

/// Runs the batch on `study_path` (a manifest, a folder of deployments or one deployment, as `compare` takes) into
/// `out_dir`, prints what it runs and the summary table to `out`, and writes the summary and run record. Throws InputError before any work for
/// a bad study or bad options (the output folder is then not created). Returns the rows, in study order.
std::vector<BatchRow> RunBatch(const std::string& study_path, const std::string& out_dir,
                               const BatchOptions& options, std::ostream& out);

/// Why the method folder `dir` (OUT/ID/METHOD) does not hold the complete outputs its run.json lists, each with the
/// SHA-256 recorded there, or "" when it does. What a resumed batch and a merge check before they trust a folder.
std::string WhyMethodFolderIsIncomplete(const std::string& dir);

/// Joins the shard summaries found in `shard_dirs` (every summary.shard-K-of-N.csv, K = 0..N-1, each exactly once)
/// into `out_dir`/summary.csv, copying each shard's method folders into `out_dir` when it is elsewhere (each staged
/// and put in place whole, WriteMethodFolder), and prints the table to `out`; `argv` is recorded in the merged run
/// record. Throws InputError when a shard is missing or repeated or the shards ran different batches.
std::vector<BatchRow> MergeBatches(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                   const std::vector<std::string>& argv, std::ostream& out);

// --- A method folder, DIR/<id>/<method> (eval/batch.cc) ----------------------------------------------------------

/// Clears what killed batches or merges left in a method folder and beside it, before it is written again (the
/// caller holds the batch's lock): the staging folder METHOD.tmp.PID (or METHOD.old.PID, restored), and the per-file
/// temporaries (NAME.tmp.PID, NAME.tmp.merge) that batches and merges before the staging folder wrote inside it.
void RemoveKilledRuns(const std::filesystem::path& dir);
/// Writes a method folder as a whole: `fill` writes every file into the staging folder DIR.tmp.PID, which then
/// replaces `dir` in one step (ReplaceFolder), so that a batch or merge killed or failed at any moment leaves the
/// previous complete outputs, and a rerun none of the previous run's files. The caller holds the batch's lock. If
/// `fill` throws, the staging folder is removed and the exception passes on.
void WriteMethodFolder(const std::filesystem::path& dir,
                       const std::function<void(const std::filesystem::path& staging)>& fill);

// --- The summary file (eval/batch_summary.cc) -------------------------------------------------------------------

/// Writes the summary atomically: `header_comment` (the batch's description, the same for every shard), then
/// `extra_comment` if not empty, the column names and the rows.
void WriteSummary(const std::string& path, const std::string& header_comment, const std::string& extra_comment,
                  const std::vector<BatchRow>& rows);
/// Reads a summary written by WriteSummary; *header_comment gets its first comment, *extra_comment its second (or
/// ""). Throws InputError naming the file and line when it is not one.
std::vector<BatchRow> ReadSummary(const std::string& path, std::string* header_comment, std::string* extra_comment);
/// Prints the rows as a table (with times and what was skipped) and the failures with their reasons.
void PrintSummaryTable(std::ostream& out, const std::vector<BatchRow>& rows);

}  // namespace reckon
