// Readers for collar streams: reckon's own CSV layout, declared custom columns, and phyphox export folders. Each
// returns time-sorted streams in the sensor's own axes (axes.h maps them) and counts what it dropped in a ReadReport.
//
// Row rules, the same for every stream (docs/formats.md "Row rules"):
//   - a row whose time or any required value is missing (empty, NaN, NA) is dropped and counted;
//   - a time earlier than the previous row's is an InputError naming file:line ("sort the file by time");
//   - a time equal to the previous kept row's is an exact duplicate: the later row is dropped and counted;
//   - for sensor streams, a step between kept rows longer than gap_s is counted (longest kept); the data are kept;
//   - with rate_hz > 0 the stamps must be whole seconds and the rows sharing one are spread evenly across it:
//     row j (0-based) of a second S gets S + j/rate_hz. The first second of the file, and the first second after
//     a jump of more than one second, is usually partial (logging started inside it), so it is aligned to END at
//     S + (rate_hz − 1)/rate_hz: row j of n gets S + (rate_hz − n + j)/rate_hz. Any other short second is aligned
//     to its start. More rows in one second than rate_hz is an InputError.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/io/csv.h"
#include "core/io/row_filters.h"
#include "core/types.h"

namespace reckon {

/// How a three-axis stream is laid out in its CSV file and what to do with its values.
struct Vec3ReadOptions {
  /// Stream name for messages and notes ("accel", "mag", "mag_calibration").
  std::string stream = "accel";
  /// Field delimiter and decimal mark of the file (a vendor's CSV: `;` and `1,5`).
  CsvDialect dialect;
  /// Columns that together hold the time, joined with one space before parsing (e.g. {"Date", "Time"}).
  std::vector<std::string> time_columns = {"time"};
  /// Declared strptime-like format (time_parse.h TimeFormat); empty = ISO 8601 or Unix seconds, detected.
  std::string time_format;
  /// The zone of the logger's clock for calendar stamps without their own (time_parse.h ClockZone): "" = UTC.
  std::string time_zone;
  /// The sensor x, y, z value columns.
  std::array<std::string, 3> value_columns = {"x", "y", "z"};
  /// Units of the values: "" = kept as read (magnetometer: any consistent unit); "g" or "m/s2" = an
  /// accelerometer, returned in g (m/s² divided by 9.80665), with the wrong-units guard applied.
  std::string units;
  /// > 0: stamps are whole seconds and rows are spread across each second at this rate, Hz. Must be a whole
  /// number. 0 = times are taken as written.
  double rate_hz = 0.0;
  /// A step between consecutive kept rows longer than this is counted as a gap, seconds (DeploymentSettings).
  double gap_s = 5.0;
  /// 1-based file lines to ignore: known-bad rows declared in the description (`skip_lines`), counted in notes.
  std::vector<std::size_t> skip_lines;
  /// How the user sets the units, quoted by the wrong-units message (e.g. "[accel] units in dog.toml").
  std::string units_key = "[accel] units (or --accel-units)";
  /// A diving animal's depth in the same file ("" = none; docs/formats.md, "Depth of a diving animal"): an
  /// optional value per row (a logger that writes depth once a second leaves the other rows empty), returned by
  /// ReadVec3Csv in metres as value × depth_m_per_unit. The column must exist when named.
  std::string depth_column;
  /// Metres per unit of depth_column: 1 for depth in metres, kMetresPerDecibar for pressure in dbar.
  double depth_m_per_unit = 1.0;
  bool depth_is_pressure = false;  ///< depth_column is pressure, dbar (its valid range and unit in messages).
  /// Rows of one animal and one sensor in a file that holds several (a Movebank export's magnetometer rows,
  /// core/io/movebank.h); empty = every row.
  std::vector<RowFilter> filters;

  bool IsValid(std::string* error) const;
};

/// How a GPS file is laid out. The defaults are reckon's gps.csv.
struct GpsReadOptions {
  std::vector<std::string> time_columns = {"time"};  ///< As Vec3ReadOptions::time_columns.
  std::string time_format;                           ///< As Vec3ReadOptions::time_format.
  std::string time_zone;                             ///< As Vec3ReadOptions::time_zone.
  std::string lat_column = "lat_deg";                ///< Required: WGS84 latitude, degrees.
  std::string lon_column = "lon_deg";                ///< Required: WGS84 longitude, degrees.
  std::string h_acc_column = "h_acc_m";              ///< Optional: horizontal accuracy (1-σ), m; "" = none.
  /// Optional HDOP column ("" = none): where a fix has no h_acc, h_acc_m = HDOP · uere_m (the 1-σ horizontal error
  /// of a receiver with range error uere_m; core/io/gps_quality.h, docs/formats.md "HDOP").
  std::string hdop_column;
  /// The receiver's user equivalent range error (1-σ), m. With require_named_columns (the HDOP column is declared,
  /// so it is there) it is required with hdop_column; otherwise only a fix that needs it stops the read, at its line.
  double uere_m = kNaN;
  /// Optional satellite count column ("" = none): counted in the report (fewer than 4 is a 2-D fix), and fixes from
  /// fewer than min_satellites are dropped and counted (0 = none dropped).
  std::string satellite_count_column;
  int min_satellites = 0;
  std::string speed_column = "speed_mps";            ///< Optional: ground speed, m/s; "" = none.
  std::string speed_acc_column = "speed_acc_mps";    ///< Optional: speed accuracy (1-σ), m/s; "" = none.
  std::string course_column = "course_deg";          ///< Optional: course, degrees clockwise from north; "" = none.
  std::string course_acc_column = "course_acc_deg";  ///< Optional: course accuracy (1-σ), degrees; "" = none.
  /// true: a named optional column that is absent from the file is an InputError (declared columns); false: it is
  /// simply missing (reckon's layout, where those columns are optional).
  bool require_named_columns = false;
  /// true: negative speed, course, or accuracy values mean "missing" (phyphox writes −1).
  bool negative_means_missing = false;
  std::vector<std::size_t> skip_lines;  ///< As Vec3ReadOptions::skip_lines.
  CsvDialect dialect;                   ///< As Vec3ReadOptions::dialect.
  /// Files holding several animals (Movebank): only rows whose `individual_column` field is `individual` are read,
  /// the others counted in a note. With `individual` empty every row is read, and a second animal in that column
  /// is an InputError naming both (never one track of two animals). "" = no such column; a named column the file
  /// lacks keeps every row.
  std::string individual_column;
  /// Read in place of individual_column when the file lacks it ("" = none): Movebank's tag-local-identifier, the
  /// key of an export whose animals were never named, one tag per animal.
  std::string individual_fallback_column;
  std::string individual;
  /// The same for the sensor of each row (Movebank's `sensor-type`: "gps" rows among accelerometer rows).
  std::string sensor_type_column;
  std::string sensor_type;

  bool IsValid(std::string* error) const;
};

/// Reads reckon's gps.csv (time, lat_deg, lon_deg; optional h_acc_m, speed_mps, speed_acc_mps, course_deg,
/// course_acc_deg). Course and its accuracy are returned in radians, course wrapped to [0, 2π). Latitude outside
/// ±90° or longitude outside ±180° is an InputError. Gaps are not counted for GPS (fixes are sparse by design).
std::vector<GpsFix> ReadGpsCsv(const std::string& path, ReadReport* report);
/// As above with a declared layout.
std::vector<GpsFix> ReadGpsCsv(const std::string& path, const GpsReadOptions& options, ReadReport* report);

/// Seawater's depth per decibar of pressure, m: 10⁴ Pa / (ρ·g) with ρ = 1025 kg/m³ (seawater near the surface)
/// and g = 9.80665 m/s². Depth rates need only this scale: a constant offset (atmospheric pressure on an
/// absolute gauge) drops out of a rate.
inline constexpr double kMetresPerDecibar = 1.0e4 / (1025.0 * kStandardGravity_mps2);

/// Reads a three-axis stream (accel.csv, mag.csv, mag_cal.csv, or declared columns) in the sensor's axes. With
/// options.depth_column, the rows' depths (metres, positive down; rows without one left out) go to *depth (whose
/// column it sets); depth may be null otherwise.
Vec3Series ReadVec3Csv(const std::string& path, const Vec3ReadOptions& options, ReadReport* report,
                       DepthSeries* depth = nullptr);

/// How a reader may share a file's parsing among threads: runs of threads * 2 pieces of whole lines, each piece
/// parsed by one thread, joined in file order. The rows, values, counts and errors (message, file and line) are
/// those of the serial read for any setting.
struct ParallelRead {
  unsigned threads = 1;  ///< 1: the serial read, row by row.
  /// Text per piece: large enough that a thread's start-up and the join are small beside its parse, small enough
  /// that a run's pieces (and their columns) stay a few MiB. Tests use a few bytes, to put a boundary everywhere.
  std::size_t piece_bytes = std::size_t{2} << 20;
};

/// Reads reckon's epochs.csv (time = window start, vedba_g, acc_x_g, acc_y_g, acc_z_g, mag_x, mag_y, mag_z; already
/// in the collar frame). Gaps longer than gap_s between window starts are counted.
std::vector<CollarEpoch> ReadCollarEpochsCsv(const std::string& path, ReadReport* report, double gap_s = 5.0,
                                             const ParallelRead& parallel = {});

/// A phyphox export folder, in the phone's axes (x right of the screen, y up the screen, z out of the screen).
struct PhyphoxRecording {
  std::vector<GpsFix> gps;  ///< Location.csv; empty if the file is absent.
  Vec3Series accel_g;       ///< Accelerometer.csv, converted from m/s² to g.
  Vec3Series mag;           ///< Magnetometer.csv, µT; empty if the file is absent.
  /// true if meta/time.csv gave the absolute start; false: times are seconds since the start of the recording.
  bool absolute_time = false;
};

/// Reads a phyphox export folder (both header styles, docs/formats.md). Accelerometer.csv is required;
/// Magnetometer.csv and Location.csv are optional (their absence is noted). Times become Unix seconds through the
/// START events of meta/time.csv (system time at each START; after a pause, the next START's offset applies).
PhyphoxRecording ReadPhyphoxFolder(const std::string& folder, double gap_s, ReadReport* report);

}  // namespace reckon
