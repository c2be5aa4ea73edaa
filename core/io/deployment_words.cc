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

void CheckDeploymentId(const std::string& id, const std::string& path, std::size_t line) {
  const bool control = std::any_of(id.begin(), id.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20; });
  if (id.empty() || id == "." || id == ".." || id.find_first_of("/\\") != std::string::npos || control) {
    throw InputError(At(path, line, "id '" + ShownText(id) + "' is not a plain name: it names the output folders, so "
                                    "it may not be empty, '.' or '..', or hold '/', '\\' or control characters; "
                                    "give a name like id = \"dog3-t2\""));
  }
}

}  // namespace reckon
