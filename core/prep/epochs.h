// 2 s epochs from collar streams: VeDBA, mean acceleration, mean calibrated field, tilt-compensated heading and the
// stationary flag per window (paper, Methods "Speed estimation" and "Dead reckoning"; Appendix for the heading).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/prep/duty_cycle.h"
#include "core/prep/magcal.h"
#include "core/types.h"

namespace reckon {

struct EpochOptions {
  double epoch_s = 2.0;              ///< Window length, seconds; windows do not overlap (paper: 2 s).
  double stationary_vedba_g = 0.02;  ///< An epoch with VeDBA below this is flagged stationary, g.
  /// A window holding a sampling gap longer than this (between samples, or from a window edge to its nearest
  /// sample) is skipped, seconds. Matters for long epochs; a 2 s window fails coverage first.
  double gap_s = 5.0;
  /// A window needs at least this fraction of the samples its length and the stream's rate imply (accelerometer,
  /// and magnetometer when there is one); windows below it are skipped and counted, in (0, 1].
  double min_coverage = 0.8;

  bool IsValid(std::string* error) const;
};

struct EpochSummary {
  std::size_t epochs = 0;             ///< Epochs returned.
  std::size_t windows_skipped = 0;    ///< Windows between the first and the last sample without enough coverage.
  std::size_t heading_undefined = 0;  ///< Epochs returned with a NaN heading (collar x vertical, or no magnetometer).
  double accel_rate_hz = kNaN;        ///< Detected accelerometer rate (median interval), Hz.
  double mag_rate_hz = kNaN;          ///< Detected magnetometer rate, Hz; NaN without a magnetometer stream.
  /// Of windows_skipped: those holding accelerometer samples too few or with a gap (the rest of the skipped windows
  /// hold none), and those whose accelerometer was covered but whose magnetometer was not.
  std::size_t windows_short_accel = 0;
  std::size_t windows_short_mag = 0;
  StreamCoverage accel_coverage;      ///< Bursts and duty cycle of the accelerometer against gap_s.
  StreamCoverage mag_coverage;        ///< The same for the magnetometer (rows = 0 without one).
};

/// Epochs over windows [t0 + k·epoch_s, t0 + (k+1)·epoch_s), t0 = the first accelerometer time floored to a whole
/// second. Per window: VeDBA = sqrt(mean(ax²) + mean(ay²) + mean(az²)) after subtracting the window's mean per axis
/// (paper, Methods); heading = TiltCompensatedHeading(mean acceleration, cal.Apply(mean raw field)) (Appendix; the
/// calibration is affine, so the mean of calibrated samples is the calibrated mean); stationary = VeDBA below the
/// threshold. An empty mag stream gives NaN headings (counted). Windows short of coverage or holding a gap are
/// skipped and counted, never interpolated. One O(n) pass, no allocation per window. accel_g in g, collar frame;
/// mag_raw in sensor units, collar frame; times strictly increasing. Invalid options throw InputError.
/// summary may be null.
std::vector<Epoch> ComputeEpochs(const Vec3Series& accel_g, const Vec3Series& mag_raw, const MagCalibration& cal,
                                 const EpochOptions& options, EpochSummary* summary);

/// Epochs from on-collar summaries (CollarEpoch: VeDBA and window means already computed on the collar): the
/// heading from the mean acceleration and the calibrated mean field as above. Rows with a non-finite VeDBA are
/// skipped and counted. The collar's epoch length must be options.epoch_s: a median spacing of the rows more than
/// 1% away from it throws InputError (the description's epoch_s is wrong). summary may be null.
std::vector<Epoch> EpochsFromCollar(const std::vector<CollarEpoch>& collar, const MagCalibration& cal,
                                    const EpochOptions& options, EpochSummary* summary);
/// As above, consuming the on-collar epochs: their memory is given back as they are calibrated (a year's 1 GB is
/// then never resident beside the calibrated epochs). `collar` is left empty. `threads` calibrate slabs of epochs
/// at once; the epochs do not depend on their count.
std::vector<Epoch> EpochsFromCollar(std::vector<CollarEpoch>&& collar, const MagCalibration& cal,
                                    const EpochOptions& options, EpochSummary* summary, unsigned threads = 1);

/// The raw mean fields of on-collar epochs as a series (t = window start), so that a deployment can calibrate on
/// itself (MagCalibrationSource::kDeployment) with FitEllipsoid when only summaries exist.
Vec3Series CollarEpochMeansAsSeries(const std::vector<CollarEpoch>& collar);

}  // namespace reckon
