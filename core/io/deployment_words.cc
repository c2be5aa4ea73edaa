// The words and names of a deployment description that other readers share (core/io/deployment.h): the
// magnetometer calibration source by its word, and the check of a deployment id. Apart from deployment.cc so that
// the description's reader stays within its size.
#include <algorithm>
#include <string>

#include "core/choice.h"
#include "core/error.h"
#include "core/io/deployment.h"

namespace reckon {

MagCalibrationSource ParseMagCalibrationSource(const std::string& text, const std::string& where) {
  MagCalibrationSource source = MagCalibrationSource::kSeparateRecording;
  if (ParseChoice(text, {MagCalibrationSource::kSeparateRecording, MagCalibrationSource::kDeployment,
                         MagCalibrationSource::kNone},
                  &source)) {
    return source;
  }
  throw InputError(where + ": magnetometer calibration '" + text +
                   "' is not one of \"recording\", \"deployment\", \"none\"");
}

std::string ToString(MagCalibrationSource source) {
  switch (source) {
    case MagCalibrationSource::kSeparateRecording: return "recording";
    case MagCalibrationSource::kDeployment: return "deployment";
    case MagCalibrationSource::kNone: return "none";
  }
  return "?";
}

namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

void CheckDeploymentId(const std::string& id, const std::string& path, std::size_t line) {
  const bool control = std::any_of(id.begin(), id.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20; });
  if (id.empty() || id == "." || id == ".." || id.find_first_of("/\\") != std::string::npos || control) {
    throw InputError(At(path, line, "id '" + ShownText(id) + "' is not a plain name: it names the output folders, so "
                                    "it may not be empty, '.' or '..', or hold '/', '\\' or control characters; "
                                    "give a name like id = \"dog3-t2\""));
  }
  // Beside the deployments' folders a batch writes summary.csv and batch.run.json (and their shard forms), and every
  // run its hidden lock and NAME.tmp.PID staging: an id of that shape would take their place.
  const bool file_like = EndsWith(id, ".csv") || EndsWith(id, ".json") || EndsWith(id, ".lock") ||
                         id.find(".tmp.") != std::string::npos || id.find(".old.") != std::string::npos;
  if (id.front() == '.' || file_like) {
    throw InputError(At(path, line, "id '" + ShownText(id) + "' looks like a file reckon writes beside the output "
                                    "folders it names (a batch's summary.csv and batch.run.json, a run's hidden lock "
                                    "and NAME.tmp.PID): it may not start with '.', end in .csv, .json or .lock, or "
                                    "hold .tmp. or .old.; give a name like id = \"dog3-t2\""));
  }
}

}  // namespace reckon
