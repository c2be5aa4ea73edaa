// reckon batch: the plan (which deployments, under which names), the resume check against each run record, and
// each deployment's run, isolated so that one failure is a row of the summary and not the end of the batch.
#include "eval/batch.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <ostream>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include <unistd.h>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/io/output.h"
#include "core/io/output_folder.h"
#include "core/io/run_record.h"
#include "core/io/study.h"
#include "core/io/toml_file.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/time.h"
#include "core/version.h"

namespace reckon {
namespace fs = std::filesystem;
namespace {

// A run record of the batch, its clock started now.
RunRecord StartRunRecord(const BatchOptions& o) {
  RunRecord record;
  record.command = "batch";
  record.argv = o.argv;
  return record;
}

// As the run records and summary name them.
std::vector<std::string> MethodNames(const std::vector<Method>& methods) {
  std::vector<std::string> names;
  for (Method m : methods) names.push_back(ToString(m));
  return names;
}

}  // namespace

bool BatchOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (methods.empty()) return fail("--method needs at least one of gps, dr, dcdr, smoother");
  for (std::size_t k = 0; k < methods.size(); ++k) {
    RunOptions one = run;
    one.method = methods[k];
    if (!one.IsValid(error)) return false;
    if (std::find(methods.begin(), methods.begin() + k, methods[k]) != methods.begin() + k) {
      return fail("--method lists '" + ToString(methods[k]) + "' twice");
    }
  }
  if (shard_count == 0 || shard_index >= shard_count) return fail("--shard K/N needs 0 <= K < N");
  return true;
}

BatchOutputLock::BatchOutputLock(const std::string& out_dir, std::size_t shard_index, std::size_t shard_count) {
  fs::path folder = fs::path(out_dir).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();  // "out/" is "out".
  if (folder.filename().empty() || folder.filename() == "." || folder.filename() == "..") {
    throw InputError(At(out_dir, 0, "a batch's output folder needs a name of its own (not . or ..); give e.g. "
                                    "--out out/batch"));
  }
  if (folder.has_parent_path()) fs::create_directories(folder.parent_path());  // Where the lock files go.
  if (shard_count <= 1) {
    folder_ = std::make_unique<OutputLock>(folder.string());
    return;
  }
  folder_ = std::make_unique<OutputLock>(folder.string(), OutputLock::Mode::kShared);
  shard_ = std::make_unique<OutputLock>(folder.string() + ".shard-" + std::to_string(shard_index) + "-of-" +
                                        std::to_string(shard_count));
}

BatchOutputLock::~BatchOutputLock() = default;

std::string BatchOptions::SummaryName() const {
  if (shard_count == 1) return "summary.csv";
  return "summary.shard-" + std::to_string(shard_index) + "-of-" + std::to_string(shard_count) + ".csv";
}

std::string BatchOptions::RecordName() const {
  if (shard_count == 1) return "batch.run.json";
  return "batch.shard-" + std::to_string(shard_index) + "-of-" + std::to_string(shard_count) + ".run.json";
}

void ParseShard(const std::string& text, BatchOptions* o) {
  std::istringstream in(text);
  long long k = -1, n = 0;
  char slash = 0;
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || k < 0 || n < 1 || k >= n) {
    throw InputError("--shard '" + text + "': expected K/N with 0 <= K < N, e.g. 0/3 for the first of three shards "
                     "(with a Slurm job array: --shard $SLURM_ARRAY_TASK_ID/N and --array=0-(N-1))");
  }
  o->shard_index = static_cast<std::size_t>(k);
  o->shard_count = static_cast<std::size_t>(n);
}

void RemoveKilledRuns(const fs::path& dir) {
  CleanUpKilledRuns(dir.string());
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> temporary;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) temporary.push_back(e.path());
  }
  for (const fs::path& t : temporary) fs::remove_all(t, ec);
}

void WriteMethodFolder(const fs::path& dir, const std::function<void(const fs::path& staging)>& fill) {
  const fs::path staging = dir.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging);
  struct Discard {  // The staging folder goes unless it was put in place.
    const fs::path& path;
    ~Discard() {
      std::error_code e;
      fs::remove_all(path, e);
    }
  } discard{staging};
  fill(staging);
  ReplaceFolder(staging.string(), dir.string());
}

namespace {

// The summary keeps one line per row: a line break in a message becomes a space.
std::string OneLine(std::string text) {
  for (char& ch : text) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return text;
}

// The deployment's id as ReadDeployment will give it, read cheaply (the TOML's `id`, a phyphox folder's name), so
// that the output folder and the resume check are known before the recordings are read.
std::string PeekId(const std::string& path) {
  if (fs::is_directory(path)) {
    fs::path p(path);
    if (!p.has_filename()) p = p.parent_path();
    return p.filename().string();
  }
  // The same reader and checks as ReadDeployment (regular file, size, BOM, the id a plain name), without the rest.
  const toml::table root = ParseTomlFile(path, "a deployment description");
  const TomlSection top(&root, "", &path);
  const std::optional<std::string> id = top.String("id");
  if (!id || id->empty()) {
    throw InputError(At(path, 0, "missing key 'id': every deployment needs a unique name, e.g. id = \"dog3-t2\""));
  }
  CheckDeploymentId(*id, path, top.Line("id"));
  return *id;
}

// Every deployment of the study with its id (or why it has none), the ids checked for clashes.
struct Plan {
  Study study;
  std::vector<std::string> ids;     // Per entry; empty when unreadable.
  std::vector<std::string> errors;  // Per entry; why the id could not be read.
  std::vector<std::size_t> selected;
};

Plan MakePlan(const std::string& study_path, const BatchOptions& o) {
  Plan plan;
  plan.study = LoadStudy(study_path);
  // Each deployment by its absolute path: the run records keep the paths, and a resume started from another folder
  // (a cluster job's) must find them the same.
  for (StudyEntry& e : plan.study.entries) {
    std::error_code ec;
    const fs::path absolute = fs::weakly_canonical(e.path, ec);
    if (!ec) e.path = absolute.string();
  }
  const std::size_t n = plan.study.entries.size();
  plan.ids.resize(n);
  plan.errors.resize(n);
  std::map<std::string, std::size_t> seen;
  // Every entry, not only this shard's: shards must agree on the names whichever of them runs.
  for (std::size_t i = 0; i < n; ++i) {
    try {
      if (!plan.study.entries[i].problem.empty()) throw InputError(plan.study.entries[i].problem);
      plan.ids[i] = OneLine(PeekId(plan.study.entries[i].path));
    } catch (const InputError& e) {
      plan.errors[i] = OneLine(e.what());
      continue;
    }
    const auto [it, inserted] = seen.emplace(plan.ids[i], i);
    if (!inserted) {
      throw InputError("study " + study_path + ": two deployments have the id '" + plan.ids[i] + "' (" +
                       plan.study.entries[it->second].path + " and " + plan.study.entries[i].path +
                       "); their outputs would overwrite each other: give each a unique id");
    }
  }
  for (std::size_t i = o.shard_index; i < n; i += o.shard_count) plan.selected.push_back(i);
  return plan;
}

// A deployment's input files with their SHA-256, computed once for all its methods: the resume check compares
// them with each record, and each new record stores them (a year of epochs is a gigabyte to hash).
struct HashedInputs {
  std::vector<std::string> files;
  std::vector<std::string> sha256;

  // As the run record stores them.
  nlohmann::json ToJson() const {
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < files.size(); ++i) list.push_back({{"path", files[i]}, {"sha256", sha256[i]}});
    return list;
  }
};

HashedInputs HashInputs(const std::vector<std::string>& files) {
  return HashedInputs{files, Sha256OfFiles(files)};
}

// Why `dir` does not hold every output its run `record` lists, each with its recorded SHA-256, or "".
std::string OutputsMismatch(const fs::path& dir, const nlohmann::json& record) {
  const nlohmann::json& results = record.contains("results") ? record["results"] : nlohmann::json();
  const nlohmann::json outputs =
      results.is_object() ? results.value("outputs", nlohmann::json::array()) : nlohmann::json::array();
  if (!outputs.is_array() || outputs.empty()) return "its run.json lists no outputs";
  for (const nlohmann::json& out : outputs) {
    if (!out.is_object()) return "its run.json's outputs are not a list of files";
    const std::string name = out.value("file", std::string());
    const fs::path file = dir / name;
    if (!fs::is_regular_file(file)) return name + " is missing";
    if (Sha256OfFile(file.string()) != out.value("sha256", std::string())) {
      return name + " is not the file its run.json lists (another SHA-256)";
    }
  }
  return "";
}

// The results of an earlier run of the same work in `dir`, or null when it must be redone: no record, another
// reckon version (an upgrade may change any output), other options or inputs, or an output missing or changed since.
nlohmann::json UpToDate(const fs::path& dir, const nlohmann::json& options, const nlohmann::json& inputs) {
  const std::optional<nlohmann::json> read = ReadRunRecordJson((dir / "run.json").string());
  if (!read) return nullptr;
  const nlohmann::json& record = *read;
  if (!record.is_object() || !record.contains("options") || !record.contains("results")) return nullptr;
  if (!record.contains("reckon_version") || record["reckon_version"] != kVersion) return nullptr;
  nlohmann::json recorded_options = record["options"];
  recorded_options.erase("speed_model_source");
  if (recorded_options != options || record.value("inputs", nlohmann::json()) != inputs) return nullptr;
  if (!OutputsMismatch(dir, record).empty()) return nullptr;
  nlohmann::json results = record["results"];
  results["wall_time_s"] = record.value("wall_time_s", kNaN);
  return results;
}

}  // namespace

std::string WhyMethodFolderIsIncomplete(const std::string& dir) {
  const std::optional<nlohmann::json> record = ReadRunRecordJson((fs::path(dir) / "run.json").string());
  if (!record) return dir + ": no run.json (the folder is missing or was not completed)";
  if (!record->is_object()) return dir + "/run.json: not a run record";
  const std::string why = OutputsMismatch(dir, *record);
  return why.empty() ? "" : dir + ": " + why;
}

namespace {

void FillFromResults(const nlohmann::json& results, BatchRow* row) {
  row->epochs = results.value("epochs", std::size_t{0});
  row->fixes = results.value("fixes", std::size_t{0});
  row->points = results.value("points", std::size_t{0});
  auto number = [](const nlohmann::json& j, const char* key) {
    return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
  };
  const nlohmann::json none;
  row->rms_m = number(results.value("vs_gps", none), "rms_m");
  row->dp = number(results.value("vs_gps", none), "dp");
  row->cv_rms_m = number(results.value("cross_validation", none), "rms_m");
}

// The deployment a method runs on: its manifest entry and the prepared data, which the last method to run on
// it may take (nothing reads the data afterwards): the run then gives the epochs' pages back as it passes them
// (eval/run.h), so that a worker's peak on a year-long collar is what `run`'s is.
struct StagedDeployment {
  const StudyEntry& entry;
  PreparedDeployment& prepared;
  bool last = false;
};

// The options a method runs a manifest entry with, as its run record keeps them: the run's, and the manifest's
// individual and trial where it names them (they label the outputs), so that a resumed batch redoes a deployment
// whose labels the manifest changed.
nlohmann::json EntryRunOptions(const RunOptions& run, const StudyEntry& entry) {
  nlohmann::json options = run.ToJson(entry.path);
  if (!entry.individual.empty()) options["manifest_individual"] = entry.individual;
  if (!entry.trial.empty()) options["manifest_trial"] = entry.trial;
  return options;
}

// One method on a prepared deployment, its outputs and its run record (with the log in it) written into `staging`.
nlohmann::json RunStaged(const RunOptions& run, const GivenModel& given, const StagedDeployment& d,
                         const fs::path& staging, RunRecord* record) {
  std::ostringstream log;
  PrintPrepareSummary(log, d.prepared);
  const RunOutcome outcome =
      d.last ? RunPrepared(run, given, std::move(d.prepared), staging.string(), log, /*progress=*/false)
             : RunPrepared(run, given, std::as_const(d.prepared), staging.string(), log, /*progress=*/false);
  record->options = EntryRunOptions(run, d.entry);
  record->options["speed_model_source"] = outcome.model_source;
  record->results = outcome.results;
  record->results["stage_s"] = outcome.stage_s;
  nlohmann::json outputs = nlohmann::json::array();
  for (const std::string& f : outcome.outputs) {
    outputs.push_back({{"file", f}, {"sha256", Sha256OfFile((staging / f).string())}});
  }
  record->results["outputs"] = outputs;
  // What `run` would have printed. In the record, not a file of its own: it holds the solver's times.
  nlohmann::json lines = nlohmann::json::array();
  std::istringstream text(log.str());
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  record->results["log"] = lines;
  WriteRunRecord(*record, (staging / "run.json").string());
  return outcome.results;
}

// Runs one method on a prepared deployment and writes its run record, with the log in it, into the method folder
// as a whole (WriteMethodFolder). Returns the run's results.
nlohmann::json RunMethodInto(const RunOptions& run, const GivenModel& given, const StagedDeployment& d,
                             const fs::path& dir, RunRecord* record) {
  nlohmann::json results;
  WriteMethodFolder(dir, [&](const fs::path& staging) { results = RunStaged(run, given, d, staging, record); });
  return results;
}

// Every method on one deployment: those up to date are taken from their records, the rest share one reading.
std::vector<BatchRow> RunDeployment(const Plan& plan, std::size_t i, const BatchOptions& o,
                                    const std::vector<GivenModel>& given, const fs::path& out_dir) {
  const StudyEntry& entry = plan.study.entries[i];
  std::vector<BatchRow> rows(o.methods.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    rows[k].index = i;
    rows[k].id = plan.ids[i].empty() ? OneLine(entry.path) : plan.ids[i];
    rows[k].method = ToString(o.methods[k]);
    rows[k].status = "failed";
  }
  if (!plan.errors[i].empty()) {
    for (BatchRow& r : rows) r.reason = plan.errors[i];
    return rows;
  }
  std::vector<RunOptions> runs(rows.size(), o.run);
  std::vector<std::size_t> todo;
  HashedInputs hashed;
  try {
    hashed = HashInputs(RunInputs(o.run, entry.path));
    const nlohmann::json inputs = hashed.ToJson();
    for (std::size_t k = 0; k < rows.size(); ++k) {
      runs[k].method = o.methods[k];
      RemoveKilledRuns(out_dir / plan.ids[i] / ToString(o.methods[k]));
      const nlohmann::json results =
          o.resume ? UpToDate(out_dir / plan.ids[i] / ToString(o.methods[k]), EntryRunOptions(runs[k], entry), inputs)
                   : nullptr;
      if (results.is_null()) {
        todo.push_back(k);
        continue;
      }
      FillFromResults(results, &rows[k]);
      rows[k].status = "ok";
      rows[k].skipped = true;
      rows[k].wall_s = results.value("wall_time_s", kNaN);
    }
  } catch (const std::exception& e) {
    for (BatchRow& r : rows) r.reason = OneLine(e.what());
    return rows;
  }
  if (todo.empty()) return rows;
  RunRecord first = StartRunRecord(o);  // The reading counts with the first method that runs.
  first.inputs = hashed.files;
  first.input_sha256 = hashed.sha256;
  PreparedDeployment p;
  try {
    p = Prepare(ReadDeployment(entry.path, o.run.overrides));
    // The manifest's labels, as compare takes them (the description's own still choose its Movebank rows).
    if (!entry.individual.empty()) p.individual = entry.individual;
    if (!entry.trial.empty()) p.trial = entry.trial;
  } catch (const std::exception& e) {
    for (std::size_t k : todo) rows[k].reason = OneLine(e.what());
    return rows;
  }
  for (std::size_t k : todo) {
    RunRecord record = first;
    if (k != todo.front()) record.start = std::chrono::steady_clock::now();
    try {
      const fs::path dir = out_dir / plan.ids[i] / ToString(o.methods[k]);
      const StagedDeployment staged{entry, p, k == todo.back()};
      FillFromResults(RunMethodInto(runs[k], given[k], staged, dir, &record), &rows[k]);
      rows[k].status = "ok";
    } catch (const std::exception& e) {
      rows[k].reason = OneLine(e.what());
    }
    rows[k].wall_s = Seconds(record.start);
  }
  return rows;
}

// The first comment line of the summary: what the batch ran, the same for every shard and thread count.
std::string Describe(const Plan& plan, const std::string& study_path, const BatchOptions& o) {
  nlohmann::json options = o.run.ToJson("");
  options.erase("deployment");
  options.erase("method");
  options["methods"] = MethodNames(o.methods);
  return "reckon batch of study '" + plan.study.name + "' (" + study_path + "), " +
         std::to_string(plan.study.entries.size()) + " deployment(s); options " + options.dump();
}

}  // namespace

std::vector<BatchRow> RunBatch(const std::string& study_path, const std::string& out_dir, const BatchOptions& o,
                               std::ostream& out) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  RunRecord record = StartRunRecord(o);
  const Plan plan = MakePlan(study_path, o);
  std::vector<GivenModel> given;
  for (Method method : o.methods) {
    RunOptions run = o.run;
    run.method = method;
    given.push_back(ChooseGivenModel(run));
  }
  // From here until the summary is written the batch owns its --out: the cleanup of killed runs' files and every
  // write happen under the lock.
  const BatchOutputLock lock(out_dir, o.shard_index, o.shard_count);
  fs::create_directories(out_dir);
  for (const std::string& name : {o.SummaryName(), o.RecordName()}) {
    CleanUpKilledRuns((fs::path(out_dir) / name).string());
  }
  const unsigned threads = WorkerThreads(o.threads);
  out << "batch: " << plan.selected.size() << " of " << plan.study.entries.size() << " deployment(s)";
  if (o.shard_count > 1) out << " (shard " << o.shard_index << "/" << o.shard_count << ")";
  out << " x " << o.methods.size() << " method(s) on " << threads << " thread(s) into " << out_dir << "\n";

  std::vector<std::vector<BatchRow>> per_deployment(plan.selected.size());
  {
    Progress progress("batch", plan.selected.size());
    ParallelFor(plan.selected.size(), threads, &progress, [&](std::size_t s) {
      per_deployment[s] = RunDeployment(plan, plan.selected[s], o, given, out_dir);
    });
  }
  std::vector<BatchRow> rows;
  for (const std::vector<BatchRow>& d : per_deployment) rows.insert(rows.end(), d.begin(), d.end());

  const std::string shard_comment = o.shard_count > 1 ? "shard " + std::to_string(o.shard_index) + "/" +
                                                            std::to_string(o.shard_count)
                                                      : "";
  WriteSummary((fs::path(out_dir) / o.SummaryName()).string(), Describe(plan, study_path, o), shard_comment, rows);
  PrintSummaryTable(out, rows);
  record.options = {{"study", study_path},     {"methods", MethodNames(o.methods)},         {"run", o.run.ToJson("")},
                    {"threads", threads},      {"shard_index", o.shard_index}, {"shard_count", o.shard_count},
                    {"resume", o.resume}};
  nlohmann::json results = nlohmann::json::array();
  for (const BatchRow& r : rows) {
    results.push_back({{"id", r.id}, {"method", r.method}, {"status", r.status}, {"skipped", r.skipped},
                       {"wall_s", std::isfinite(r.wall_s) ? nlohmann::json(r.wall_s) : nlohmann::json()},
                       {"reason", r.reason}});
  }
  record.results = results;
  WriteRunRecord(record, (fs::path(out_dir) / o.RecordName()).string());
  out << "wrote " << out_dir << "/{<id>/<method>/...," << o.SummaryName() << "," << o.RecordName() << "}\n";
  return rows;
}

}  // namespace reckon
