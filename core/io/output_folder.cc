#include "core/io/output_folder.h"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/io/input_file.h"
#include "core/io/run_record.h"

namespace reckon {
namespace {

namespace fs = std::filesystem;


fs::path LockPath(const fs::path& path) {
  const fs::path p = path.lexically_normal();
  const fs::path name = p.has_filename() ? p.filename() : p.parent_path().filename();
  const fs::path dir = p.has_filename() ? p.parent_path() : p.parent_path().parent_path();
  return dir / ("." + name.string() + ".lock");
}

// The process id of `suffix` = "tmp.PID" or "old.PID" (kind "tmp" or "old"), or 0.
long PidOfSuffix(const std::string& name, const std::string& kind) {
  const std::string marker = "." + kind + ".";
  const std::size_t at = name.rfind(marker);
  if (at == std::string::npos) return 0;
  const std::string digits = name.substr(at + marker.size());
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
  return std::stol(digits);
}

// Whether `inside` is `folder` or lies below it (both made absolute; symbolic links resolved where they exist).
bool IsInside(const fs::path& inside, const fs::path& folder) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(inside), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(folder), ec);
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai) {
    if (bi->empty()) continue;  // A trailing separator.
    if (ai == a.end() || *ai != *bi) return false;
  }
  return true;
}

void RefuseInputsInside(const std::string& folder, const std::vector<std::string>& inputs) {
  for (const std::string& in : inputs) {
    if (!in.empty() && IsInside(in, folder)) {
      throw InputError(At(folder, 0, "the output folder is or holds " + in + ", an input of this run, and is "
                                     "replaced as a whole by the run's outputs; choose another --out"));
    }
  }
}

// "out/" and "out" are one folder; "." and ".." have no name to stage beside.
std::string FolderName(const std::string& path) {
  fs::path p = fs::path(path).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw InputError(At(path, 0, "an output folder needs a name of its own (not . or ..); give e.g. --out out/run"));
  }
  return p.string();
}

// Makes the folder the output will be created in, so that its lock file can be; returns `path`.
const std::string& WithParentFolder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  return path;
}

}  // namespace

void CheckOutputFilePath(const std::string& path) {
  struct stat info;
  if (::lstat(path.c_str(), &info) != 0) return;  // Absent: it will be created.
  if (!S_ISREG(info.st_mode)) {
    throw InputError(At(path, 0, "exists and is not a regular file (a symbolic link, device, FIFO or folder); reckon "
                                 "writes only regular files: remove it or choose another output path"));
  }
  const std::string input = InputMatching(path);
  if (!input.empty()) {
    throw InputError(At(path, 0, "is " + input + ", an input of this run; writing would overwrite it: choose "
                                 "another output path"));
  }
}

OutputLock::OutputLock(const std::string& path, Mode mode) {
  const std::string lock = LockPath(path).string();
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) {
    throw InputError(At(path, 0, "cannot create the lock file " + lock + " (" + ErrnoText() +
                                     "); check that the folder exists and is writable"));
  }
  if (::flock(fd_, (mode == Mode::kShared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    char owner[32] = {0};
    const ssize_t n = ::pread(fd_, owner, sizeof owner - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw InputError(At(path, 0, "another reckon run" +
                                     (n > 0 ? std::string(" (process ") + ShownText(owner) + ")" : std::string()) +
                                     " is writing this output; wait for it to finish or choose another --out"));
  }
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);  // For messages only.
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // Closing releases the lock.
}

std::vector<std::string> CleanUpKilledRuns(const std::string& path) {
  std::vector<std::string> actions;
  const fs::path p = fs::path(path).lexically_normal();
  const std::string name = p.filename().string();
  const fs::path dir = p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir.empty() ? "." : dir, ec)) return actions;
  std::vector<fs::path> restore, stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir.empty() ? "." : dir, ec)) {
    const std::string n = entry.path().filename().string();
    if (n.rfind(name + ".", 0) != 0) continue;
    // The caller holds the lock of NAME, so no other run writes NAME's own temporaries now: those are a dead run's.
    // (Its process may still show as a zombie, so the lock, not the process table, is the test.) Only NAME.tmp.PID
    // and NAME.run.json.tmp.PID (a single-file output's record) are NAME's: out.csv.tmp.PID belongs to the output
    // out.csv, whose live run holds another lock.
    const long pid = PidOfSuffix(n, "tmp");
    const std::string stem = n.substr(0, n.rfind(".tmp."));
    const bool owned = stem == name || stem == name + ".run.json";
    if (owned && pid > 0 && pid != ::getpid()) stale.push_back(dir / n);
    if (n.rfind(name + ".old.", 0) == 0 && PidOfSuffix(n, "old") > 0) restore.push_back(dir / n);
  }
  // A run killed between its two renames left the previous outputs as NAME.old.PID and no NAME: restore them.
  for (const fs::path& old : restore) {
    if (fs::exists(fs::symlink_status(p, ec))) {
      stale.push_back(old);
      continue;
    }
    fs::rename(old, p, ec);
    if (!ec) actions.push_back("restored " + p.string() + " from " + old.string() + ", left by a killed run");
  }
  for (const fs::path& s : stale) {
    fs::remove_all(s, ec);
    if (!ec) actions.push_back("removed " + s.string() + ", left by a killed run");
  }
  return actions;
}

namespace {

// Why `record` (a run.json beside or inside an output) is not the record of an earlier `reckon COMMAND`, or "".
std::string NotARecordOf(const nlohmann::json& record, const std::string& command) {
  if (!record.is_object() || !record.contains("reckon_version") || !record.contains("command") ||
      !record["command"].is_string()) {
    return "is not a reckon run record";
  }
  const std::string previous = record["command"].get<std::string>();
  if (previous != command) return "records a `reckon " + previous + "`, not an earlier `reckon " + command + "`";
  return "";
}

}  // namespace

std::string WhyFolderIsNotReplaceable(const std::string& folder, const std::string& command) {
  const std::optional<nlohmann::json> record = ReadRunRecordJson((fs::path(folder) / "run.json").string());
  if (!record) return "holds files that reckon did not write (no run.json)";
  const std::string not_ours = NotARecordOf(*record, command);
  if (!not_ours.empty()) return "holds a run.json that " + not_ours;
  std::set<std::string> listed = {"run.json"};
  const nlohmann::json& results = record->contains("results") ? (*record)["results"] : nlohmann::json();
  const bool lists = results.is_object() && results.contains("outputs") && results["outputs"].is_array();
  if (lists) {
    for (const nlohmann::json& o : results["outputs"]) {
      if (o.is_object() && o.contains("file") && o["file"].is_string()) listed.insert(o["file"].get<std::string>());
    }
  }
  for (const std::string& f : FilesUnder(folder)) {
    const std::string name = fs::path(f).lexically_relative(folder).generic_string();
    if (listed.count(name) > 0) continue;
    return "holds " + name + ", which its run.json does not list as an output of that run" +
           (lists ? "" : " (records written before 22 December 2026 list none)");
  }
  return "";
}

std::string WhyFileIsNotReplaceable(const std::string& path, const std::string& command) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return "";
  const std::optional<nlohmann::json> record = ReadRunRecordJson(path + ".run.json");
  if (!record) return "exists, and no " + fs::path(path).filename().string() + ".run.json beside it says reckon wrote it";
  const std::string not_ours = NotARecordOf(*record, command);
  return not_ours.empty() ? "" : "exists, and the run.json beside it " + not_ours;
}

OutputFolder::OutputFolder(std::string final_path, const std::string& command, const std::vector<std::string>& inputs,
                           std::ostream& log)
    : final_(FolderName(final_path)),
      staging_(final_ + ".tmp." + std::to_string(static_cast<long>(::getpid()))),
      lock_(WithParentFolder(final_)) {
  for (const std::string& action : CleanUpKilledRuns(final_)) log << "note: " << action << "\n";
  RefuseInputsInside(final_, inputs);
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(final_, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) {
      throw InputError(At(final_, 0, "exists and is not a folder (a file or a symbolic link); give a new folder, "
                                     "or the folder a link points to, as --out"));
    }
    const std::string why = fs::is_empty(final_, ec) ? "" : WhyFolderIsNotReplaceable(final_, command);
    if (!why.empty()) {
      throw InputError(At(final_, 0, why + ", and a run replaces its output folder as a whole, which would delete "
                                           "them; move them away, or choose a new or empty folder as --out"));
    }
  }
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_);
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void ReplaceFolder(const std::string& staging, const std::string& final_path) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(final_path, ec))) {
    fs::rename(staging, final_path);
    return;
  }
  // One step: the staging folder becomes FINAL and the previous outputs take the staging name, then go.
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, final_path.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(staging, ec);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS) {
    throw InputError(At(final_path, 0, "cannot put the new outputs in place (" + ErrnoText() +
                                           "); the previous outputs are kept"));
  }
  const std::string old = final_path + ".old." + std::to_string(static_cast<long>(::getpid()));
  fs::rename(final_path, old);
  fs::rename(staging, final_path);
  fs::remove_all(old, ec);
}

void OutputFolder::Commit() {
  RefuseInputsInside(final_, InputsRead());
  ReplaceFolder(staging_, final_);
  committed_ = true;
}

}  // namespace reckon
