// Owning an output for the length of a run. A run locks what it writes (a file, or a folder), removes what killed
// runs left beside it, and writes a folder's outputs into a staging folder that replaces the old one in one step:
// two runs into one --out cannot mix their files, a rerun leaves no stale files of the previous one, and a run that
// fails or is killed leaves the previous complete outputs (or nothing), never a mixed set.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace reckon {

/// Refuses an output path that is not a regular file (a symbolic link, device, FIFO, folder or socket, which the
/// temporary-name-and-rename would replace) or that is one of this run's inputs (core/io/input_file.h). An absent
/// path passes. Throws InputError naming the path and what to do.
void CheckOutputFilePath(const std::string& path);

/// An exclusive lock on one output (`DIR/NAME` is locked through the file `DIR/.NAME.lock`, which is kept: deleting
/// a lock file races with a run opening it). Held until destruction; the kernel drops it when the process dies,
/// however it dies.
class OutputLock {
 public:
  /// kExclusive: this run alone writes the output. kShared: several runs that write disjoint parts of one folder
  /// (the shards of one batch) hold it together, while an exclusive holder (a run, compare or unsharded batch into
  /// the same --out) excludes them all.
  enum class Mode { kExclusive, kShared };
  /// Throws InputError if another run holds the lock in a conflicting mode (naming its process id) or the lock
  /// cannot be created.
  explicit OutputLock(const std::string& path, Mode mode = Mode::kExclusive);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

/// Removes what killed runs left beside `path` (whose lock the caller holds): `NAME.tmp.PID` and `NAME.*.tmp.PID`
/// files or folders, and restores `NAME.old.PID` when a run died between moving the old outputs aside and putting
/// the new ones in place (only where the rename-exchange is not available). Returns one line per action.
std::vector<std::string> CleanUpKilledRuns(const std::string& path);

/// Puts the complete folder `staging` in place of `final_path` in one step (renameat2 RENAME_EXCHANGE, or two
/// renames through FINAL.old.PID where the file system has no exchange) and removes the previous outputs. The
/// caller holds FINAL's lock. Throws InputError if the exchange fails; FINAL then keeps the previous outputs.
void ReplaceFolder(const std::string& staging, const std::string& final_path);

/// A run's output folder. Construction locks FINAL, cleans up after killed runs (listing what it removed on `log`),
/// and creates the staging folder `FINAL.tmp.PID` that every output is written into (path()). Commit() puts it in
/// place of FINAL in one step; without Commit() (an error, an exception) the staging folder is removed and FINAL
/// keeps the previous run's complete outputs.
/// Why `folder` (which exists and is not empty) may not be replaced by the outputs of a `reckon COMMAND` run, or ""
/// when it may: it must hold a reckon run record (run.json) of the same command, and nothing that record does not
/// list in results.outputs (ListOutputs). So --out on a folder of other files, on a study `simulate` wrote (whose
/// README a user added), or on one with a file of the user's beside the outputs, never deletes them.
std::string WhyFolderIsNotReplaceable(const std::string& folder, const std::string& command);

/// Why the single-file output `path` may not be replaced by a `reckon COMMAND` run, or "" when it may: it is absent,
/// or PATH.run.json beside it is the record of an earlier run of that command. So `epochs --out` onto a study's
/// manifest, or any file of the user's, never overwrites it.
std::string WhyFileIsNotReplaceable(const std::string& path, const std::string& command);

class OutputFolder {
 public:
  /// `command`: the subcommand writing the folder, as its run record names it. `inputs`: what the run reads
  /// (positional arguments). FINAL may not be one of them nor hold one, because replacing it would delete them; an
  /// existing FINAL must be empty or an earlier run's outputs (WhyFolderIsNotReplaceable). Throws InputError
  /// otherwise.
  OutputFolder(std::string final_path, const std::string& command, const std::vector<std::string>& inputs,
               std::ostream& log);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The staging folder to write into.
  const std::string& path() const { return staging_; }
  const std::string& final_path() const { return final_; }

  /// Replaces FINAL by the staging folder (renameat2 RENAME_EXCHANGE, or two renames where the file system has
  /// no exchange) and removes the previous outputs. Throws InputError if an input of this run lies inside FINAL.
  void Commit();

 private:
  std::string final_;
  std::string staging_;
  OutputLock lock_;
  bool committed_ = false;
};

}  // namespace reckon
