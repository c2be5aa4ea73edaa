// The value types that flow between reckon's stages: raw collar streams in, epochs and tracks out.
// Conventions (docs/conventions.md): time in seconds since the Unix epoch (UTC); positions in metres east (x) and
// north (y) of the deployment's origin; heading in radians clockwise from north in [0, 2π); speed in m/s;
// acceleration in g (1 g = 9.80665 m/s²) in the collar frame.
//
// The collar frame is x forward, y right, z down (FRD). An accelerometer at rest and level reads (0, 0, −1) g in it:
// it measures specific force, which points up. This is the frame the paper's Appendix assumes (z_down = −Ā).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace reckon {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
inline constexpr double kStandardGravity_mps2 = 9.80665;
inline constexpr double kPi = 3.14159265358979323846;

/// One GPS fix as the module reported it (geodetic). Optional fields are NaN when the file does not carry them.
struct GpsFix {
  double t_s = kNaN;             ///< Unix time, seconds.
  double lat_deg = kNaN;         ///< WGS84 latitude, degrees.
  double lon_deg = kNaN;         ///< WGS84 longitude, degrees.
  double h_acc_m = kNaN;         ///< Module's horizontal accuracy estimate (1-σ), metres; NaN if unknown.
  double speed_mps = kNaN;       ///< Ground speed, m/s; NaN if absent.
  double speed_acc_mps = kNaN;   ///< Module's speed accuracy (1-σ), m/s; NaN if absent.
  double course_rad = kNaN;      ///< Course over ground, radians clockwise from north in [0, 2π); NaN if absent.
  double course_acc_rad = kNaN;  ///< Module's course accuracy (1-σ), radians; NaN if absent.
};

/// A three-axis sensor stream at its own rate, stored as columns (structure of arrays) so that long streams stay
/// compact and the epoch loop reads them sequentially. Times are strictly increasing once a reader returns it.
struct Vec3Series {
  std::vector<double> t_s;  ///< Unix time of each sample, seconds.
  std::vector<double> x, y, z;

  std::size_t size() const { return t_s.size(); }
  bool empty() const { return t_s.empty(); }
  void reserve(std::size_t n) {
    t_s.reserve(n);
    x.reserve(n);
    y.reserve(n);
    z.reserve(n);
  }
  void push_back(double t, double vx, double vy, double vz) {
    t_s.push_back(t);
    x.push_back(vx);
    y.push_back(vy);
    z.push_back(vz);
  }
};

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// The depth of a diving animal as its logger recorded it (docs/formats.md, "Depth of a diving animal"): metres,
/// positive down, at increasing times. Empty when the description declares no depth column.
struct DepthSeries {
  std::vector<double> t_s;      ///< Unix time of each sample, seconds.
  std::vector<double> depth_m;  ///< Depth below the surface, metres (from pressure where the column is one).
  std::string column;           ///< The file's column it came from; "" = no depth declared.
  /// The depth rate of an epoch is the least-squares slope of the samples within this window centred on the epoch
  /// (never shorter than the epoch), seconds: a depth gauge's steps (0.5 m on the fur seal's logger) would
  /// otherwise read as spurious rates, and noise in the rate always shortens the projected path.
  double rate_window_s = 6.0;

  bool declared() const { return !column.empty(); }
  std::size_t size() const { return t_s.size(); }
};

/// Three floats: a vector stored where 7 significant digits are more than it was measured to (CollarEpoch).
struct Vec3f {
  float x = 0.0F, y = 0.0F, z = 0.0F;
};
/// The floats nearest x, y and z.
inline Vec3f StoredVec3(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

/// One on-collar epoch summary: what a long deployment stores instead of the raw 50 Hz / 15 Hz streams. The values
/// are floats, as an Epoch's are (below), so that a year of them is 601 MiB rather than 962 (40 bytes, not 64): a
/// collar's file gives them to 4–5 significant digits.
struct CollarEpoch {
  double t_s = kNaN;       ///< Start of the epoch window, Unix seconds.
  float vedba_g = kNaNf;   ///< VeDBA over the window, g (docs/conventions.md).
  Vec3f mean_acc_g;        ///< Mean acceleration over the window, collar frame, g.
  Vec3f mean_mag;          ///< Mean raw (uncalibrated) magnetic field over the window, collar frame, sensor units.
};
static_assert(sizeof(double) != 8 || sizeof(CollarEpoch) == 40, "a CollarEpoch is 40 bytes (docs/performance.md)");

/// Where the magnetometer calibration comes from.
enum class MagCalibrationSource {
  kSeparateRecording,  ///< A calibration recording turned through many orientations (the paper's protocol).
  kDeployment,         ///< The deployment's own magnetometer stream (or its epoch means).
  kNone,               ///< The field is already calibrated: B = 0, M = I.
};

/// What a reader did to the input beyond parsing it: every row it dropped or changed is counted here so that the
/// run's summary can report it (nothing is lost silently).
struct ReadReport {
  std::size_t rows_read = 0;
  std::size_t duplicate_rows_dropped = 0;  ///< Rows whose time equals the previous row's (the later is dropped).
  std::size_t nan_rows_dropped = 0;        ///< Rows with a NaN or empty value in a required column.
  std::size_t gaps = 0;                    ///< Gaps longer than the gap threshold (data kept; epochs skip them).
  double longest_gap_s = 0.0;
  std::vector<std::string> notes;  ///< Human-readable lines, one per handling ("gps.csv: dropped 12 duplicate rows").
  /// Handlings that most likely lost data the user meant to keep, with what to do (printed as warnings).
  std::vector<std::string> warnings;
};

/// Per-deployment settings that the description file (or the command line) declares.
struct DeploymentSettings {
  double epoch_s = 2.0;                 ///< Epoch length, seconds (the paper: 2 s, no overlap).
  double max_h_acc_m = 10.0;            ///< Fixes with a larger horizontal accuracy estimate are dropped (paper: 10 m).
  double stationary_vedba_g = 0.02;     ///< Epochs with VeDBA below this are flagged stationary, g.
  double gap_s = 5.0;                   ///< A sensor gap longer than this splits epochs, seconds.
  /// Magnetic declination at the site, degrees east of true north (east positive, as the NOAA/BGS calculators
  /// give it): added to every magnetic heading, so that headings and tracks are in true north. 0 = headings stay
  /// magnetic.
  double declination_deg = 0.0;
  MagCalibrationSource mag_calibration = MagCalibrationSource::kSeparateRecording;
};

/// A deployment: one collar on one individual for one trial, with its streams in the collar frame.
struct Deployment {
  std::string id;          ///< Unique id, e.g. "dog3-t2".
  std::string individual;  ///< Individual id; trials of one individual share a speed model.
  std::string trial;       ///< Trial id within the individual.
  std::string source;      ///< The file or folder it was read from (for messages).
  DeploymentSettings settings;

  std::vector<GpsFix> gps;       ///< All fixes as read (quality filter not yet applied).
  Vec3Series accel_g;            ///< Accelerometer, collar frame, g. Empty when only epoch summaries exist.
  Vec3Series mag;                ///< Magnetometer, collar frame, sensor units. Empty with epoch summaries.
  Vec3Series mag_calibration;    ///< Separate calibration recording, collar frame; may be empty.
  std::vector<CollarEpoch> collar_epochs;  ///< On-collar summaries; used when accel_g is empty.
  std::string truth_file;        ///< Simulated true path (truth.csv), if the deployment has one; else empty.
  DepthSeries depth;             ///< A diving animal's depth, where the accelerometer's file declares it.

  ReadReport report;  ///< What the readers did, all streams together.
};

/// A GPS fix in local east/north metres (after the quality filter).
struct LocalFix {
  double t_s = kNaN;
  double east_m = kNaN;
  double north_m = kNaN;
  double h_acc_m = kNaN;         ///< 1-σ horizontal accuracy, metres; NaN if unknown.
  double speed_mps = kNaN;       ///< Module speed if reported.
  double speed_acc_mps = kNaN;
  double course_rad = kNaN;      ///< Module course if reported, radians clockwise from north.
  double course_acc_rad = kNaN;
};

/// Consecutive epoch windows may touch or leave gaps, and may overlap the previous window by at most this, seconds
/// (clock round-off). The one tolerance of DR (baselines/) and the smoother (graph/) alike.
inline constexpr double kEpochOverlapTolerance_s = 1e-6;

/// One 2 s epoch, the unit every method reads. An epoch covers [t_s, t_s + dt_s).
///
/// Everything but the start time is a float, so that an epoch is 32 bytes (a year of 2 s epochs is 15.8 M of them:
/// 481 MiB, against 722 MiB with doubles; docs/performance.md, "Epochs in floats"). Seven significant digits are
/// far below what each measures to: a 12-bit accelerometer's VeDBA to about 3 digits, a compass heading to a degree
/// or so (a float's step at 2π is 5e-7 rad), a GPS speed to 0.1 m/s. The start time stays a double: a float of Unix
/// seconds would be 128 s coarse. Arithmetic on the fields is done in double (each is widened where it is read).
struct Epoch {
  double t_s = kNaN;              ///< Window start, Unix seconds.
  float dt_s = 2.0F;              ///< Window length, seconds.
  float vedba_g = kNaNf;          ///< VeDBA over the window, g.
  float heading_rad = kNaNf;      ///< Tilt-compensated magnetic heading, radians clockwise from north, [0, 2π).
  bool stationary = false;        ///< VeDBA below the stationary threshold.
  /// Rate of change of depth over the window, m/s, positive descending (core/prep/depth_rate.h); NaN where no depth
  /// is declared or none covers the window: the speed is then taken as horizontal. Its 7 significant digits are far
  /// below the resolution of a depth gauge's rate (0.5 m steps over a 6 s window, 0.08 m/s).
  float depth_rate_mps = kNaNf;
  float gps_speed_mps = kNaNf;    ///< Mean GPS speed over the window where GPS covers it (training target).
};
static_assert(sizeof(double) != 8 || sizeof(Epoch) == 32, "an Epoch is 32 bytes (docs/performance.md)");

/// A heading as an Epoch stores it: the float nearest `heading_rad`, kept inside [0, 2π) (the float nearest a
/// heading within 2.5e-7 rad below 2π is above 2π, and is stored as 0, the same direction).
inline float StoredHeading(double heading_rad) {
  const float f = static_cast<float>(heading_rad);
  return static_cast<double>(f) >= 2.0 * kPi ? 0.0F : f;
}

/// A reconstructed (or true) path: positions at increasing times. sigma_m is the 1-σ horizontal uncertainty where
/// the method knows it, NaN otherwise.
struct TrackPoint {
  double t_s = kNaN;
  double east_m = kNaN;
  double north_m = kNaN;
  double sigma_m = kNaN;
};

/// The shape of a track point's 1-σ error ellipse, kept beside the point's sigma_m (the DRMS, sigma_m² = major² +
/// minor²): with it, the point's whole 2×2 horizontal covariance in 8 bytes (core/ellipse.h turns it back into
/// axes). Floats, because a year of 2 s points is 15.8 M of them and 7 significant digits are far beyond what a 1-σ
/// means; NaN where unknown.
struct EllipseShape {
  float minor_m = std::numeric_limits<float>::quiet_NaN();      ///< Semi-minor 1-σ axis, metres.
  float azimuth_deg = std::numeric_limits<float>::quiet_NaN();  ///< Major axis, degrees clockwise from north, [0, 180).
};

struct Track {
  std::string method;  ///< "gps", "dr", "dcdr", "smoother", "truth", ...
  std::vector<TrackPoint> points;
  /// One per point where the method knows each point's covariance (the smoother), else empty: a method without an
  /// ellipse (GPS alone, DR, DCDR) pays nothing for it per point.
  std::vector<EllipseShape> ellipses;
};

/// Speed model v = m·VeDBA + c (paper, Methods), with the fit's quality.
struct SpeedModel {
  double m_mps_per_g = 0.0;  ///< Gradient, (m/s) per g.
  double c_mps = 0.0;        ///< Intercept, m/s.
  double r2 = kNaN;          ///< Coefficient of determination of the fit; NaN if set from outside.
  std::size_t n = 0;         ///< Epochs used in the fit.
  double Speed(double vedba_g) const { return m_mps_per_g * vedba_g + c_mps; }
};

/// The horizontal part of a speed through the water along the body, for a diving animal whose depth changes at
/// depth_rate_mps: sign(v)·sqrt(max(0, v² − ż²)) (the along-body speed is the hypotenuse, the depth rate its
/// vertical side; a depth rate above the speed leaves no horizontal motion). A NaN depth rate (no depth) returns
/// speed_mps unchanged. The sign is kept so that the paper's DR, which takes a negative modelled speed as it is,
/// stays the same method.
inline double HorizontalSpeed(double speed_mps, double depth_rate_mps) {
  if (std::isnan(depth_rate_mps)) return speed_mps;
  const double horizontal2 = speed_mps * speed_mps - depth_rate_mps * depth_rate_mps;
  return std::copysign(horizontal2 > 0.0 ? std::sqrt(horizontal2) : 0.0, speed_mps);
}

/// HorizontalSpeed(v, ż) / v, the factor in [0, 1] the smoother's collapsed odometry scales an epoch by (graph/
/// internal/odometry.h). For v ≤ 0 it is 1 without vertical motion and 0 with it; 1 for a NaN depth rate.
inline double HorizontalFraction(double speed_mps, double depth_rate_mps) {
  if (std::isnan(depth_rate_mps)) return 1.0;
  if (!(speed_mps > 0.0)) return depth_rate_mps == 0.0 ? 1.0 : 0.0;
  return HorizontalSpeed(speed_mps, depth_rate_mps) / speed_mps;
}

/// Wraps an angle to [0, 2π).
inline double WrapTwoPi(double a_rad) {
  double w = std::fmod(a_rad, 2.0 * kPi);
  if (w < 0.0) w += 2.0 * kPi;
  if (w >= 2.0 * kPi) w = 0.0;
  return w;
}

/// Wraps an angle to (−π, π].
inline double WrapPi(double a_rad) {
  double w = WrapTwoPi(a_rad);
  return w > kPi ? w - 2.0 * kPi : w;
}

}  // namespace reckon
