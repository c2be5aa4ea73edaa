// Reading a deployment: a TOML description (docs/formats.md) or a phyphox export folder becomes a Deployment with
// every stream in the collar frame and acceleration in g; the front door of every reckon command.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace reckon {

/// Values given on the command line; they win over the description. Empty string / NaN / unset = not given.
struct ReadOverrides {
  std::string accel_axes;       ///< "+y,+x,-z" (axes.h); replaces [accel] axes.
  std::string mag_axes;         ///< Replaces [mag] axes; when neither gives mag axes, the accel axes are used.
  std::optional<MagCalibrationSource> mag_calibration;  ///< Replaces [mag] calibration; unset = not given.
  std::string accel_units;      ///< "g" or "m/s2"; replaces [accel] units.
  double epoch_s = kNaN;             ///< Replaces epoch_s, seconds.
  double max_h_acc_m = kNaN;         ///< Replaces max_h_acc_m, metres.
  double gap_s = kNaN;               ///< Replaces gap_s, seconds.
  double stationary_vedba_g = kNaN;  ///< Replaces stationary_vedba_g, g.
};

/// Checks settings a method can run with: each inside its range of core/io/ranges.h (epoch_s in [0.01, 3600] s,
/// max_h_acc_m in (0, 10000] m, stationary_vedba_g in [0, 500] g, gap_s in [0.01, 1e7] s) and gap_s >= epoch_s (an
/// epoch must fit between two gaps). On failure writes what is wrong to *error.
bool IsValidSettings(const DeploymentSettings& settings, std::string* error);

/// "recording" / "deployment" / "none" -> MagCalibrationSource; throws InputError prefixed by `where` otherwise.
MagCalibrationSource ParseMagCalibrationSource(const std::string& text, const std::string& where);
/// The inverse of ParseMagCalibrationSource.
std::string ToString(MagCalibrationSource source);

/// Reads a deployment. `path` is either
///   - a TOML description (format "reckon", "columns" or "phyphox"; file paths relative to the TOML's folder), or
///   - a phyphox export folder (id = the folder's name; settings from their defaults and `overrides`; magnetometer
///     calibration from the deployment itself unless overridden).
/// Streams are returned in the collar frame (x forward, y right, z down; accel in g, reading (0, 0, −1) at rest).
/// Throws InputError for: a missing file; a TOML syntax error, an unknown key (the message lists the valid keys) or
/// a value of the wrong type (with the TOML line); a missing `id`; invalid settings; an accelerometer without a
/// magnetometer or the reverse; a deployment with neither accelerometer+magnetometer nor on-collar epochs.
/// A deployment without GPS is accepted (noted in report): the pipeline decides whether it can run without fixes.
/// `threads` read a long file of on-collar epochs in pieces (ParallelRead, core/io/readers.h): the same deployment
/// and the same errors for any count.
Deployment ReadDeployment(const std::string& path, const ReadOverrides& overrides = {}, unsigned threads = 1);

/// The files a deployment is read from, without reading them: the description itself and every file it names
/// (the streams, on-collar epochs, the calibration recording, the truth), or a phyphox folder's recordings, as
/// normalised paths, each once, only those that exist (a missing one is ReadDeployment's error to report). What a
/// run record checksums, from whatever folder the run was started. Throws InputError for a description that cannot
/// be parsed.
std::vector<std::string> DeploymentFiles(const std::string& path);

/// A deployment's id names its output folders (`batch`: OUT/ID/METHOD, `compare`: tracks/ID), so it must be one
/// plain name: not empty, not "." or "..", without '/', '\\' or control characters. Throws InputError naming
/// `path` and `line` otherwise.
void CheckDeploymentId(const std::string& id, const std::string& path, std::size_t line);

}  // namespace reckon
