// Time stamps in and out: ISO 8601 (UTC or with an offset), Unix seconds, and strptime-like declared formats, all to
// double Unix seconds with our own calendar arithmetic (no timegm, no locale), so a file parses the same everywhere;
// collar clocks that logged local time are mapped to UTC through ClockZone.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace reckon {

/// Days from 1970-01-01 to the proleptic Gregorian date y-m-d (negative before 1970). month 1..12, day 1..31.
std::int64_t DaysFromCivil(std::int64_t year, int month, int day);

/// The inverse of DaysFromCivil.
void CivilFromDays(std::int64_t days, std::int64_t* year, int* month, int* day);

/// Number of days in a month of a year (Gregorian leap rule).
int DaysInMonth(std::int64_t year, int month);

/// Parses ISO 8601: "YYYY-MM-DD", then `T` or a space, then "hh:mm:ss" with an optional fraction of any length,
/// then an optional zone: `Z`, or an offset `+hh:mm`, `+hhmm` or `+hh` (or `-`; at most 18 hours) east of UTC,
/// which is subtracted. Without a zone the stamp is read as UTC and *has_zone (when given) is false. Returns false
/// if the text is not such a stamp or a field is out of range (month 13, 30 February, 24:00, an offset of 25 h).
/// decimal_comma: the fraction may follow a comma as well as a point ("12:30:05,250"; ISO 8601 allows both).
bool ParseIso8601(std::string_view text, double* t_s, bool* has_zone = nullptr, bool decimal_comma = false);

/// The clock a collar logged calendar stamps in, when they carry no zone of their own (a `time_zone` key):
/// UTC, a fixed offset from UTC, or an IANA zone with its daylight-saving rules (the system's tz database, through
/// Howard Hinnant's date library, Debian's libhowardhinnant-date-dev).
class ClockZone {
 public:
  ClockZone() = default;  ///< UTC.
  /// "" or "UTC": UTC. "+01:00", "-0530", "+05": a fixed offset east of UTC. Otherwise an IANA name such as
  /// "Europe/Berlin" or "America/Anchorage". Throws InputError (prefixed by `where`) for an unknown name.
  ClockZone(const std::string& spec, const std::string& where);

  bool is_utc() const { return zone_ == nullptr && offset_s_ == 0; }
  const std::string& spec() const { return spec_; }

  /// How a wall-clock time maps to UTC.
  enum class Mapping { kUnique, kAmbiguous, kNonexistent };
  /// Local wall-clock seconds (the stamp read as if it were UTC) to Unix seconds. A local time that occurs twice
  /// (the hour repeated when daylight saving ends) gives the earlier instant unless that is before `not_before_s`
  /// (the previous row's time: the clock ran on through the repeated hour); a local time that does not occur (the
  /// hour skipped when it starts) gives kNonexistent and leaves *utc_s unchanged.
  Mapping ToUtc(double local_s, double not_before_s, double* utc_s) const;

 private:
  std::string spec_ = "UTC";
  const void* zone_ = nullptr;  // A date::time_zone from the tz database (kept opaque: only the .cc includes it).
  double offset_s_ = 0.0;       // A fixed offset east of UTC, seconds.
};

/// True if the text starts like an ISO 8601 date ("dddd-dd-dd"), which is how a file's time kind is detected.
bool LooksLikeIso8601(std::string_view text);

/// Formats Unix seconds as "YYYY-MM-DDThh:mm:ss.sssZ", rounded to the nearest millisecond ("NaN" if not finite).
std::string FormatIso8601(double t_s);

/// The most characters the buffer form of FormatIso8601 writes.
inline constexpr std::size_t kMaxIso8601Chars = 48;
/// As FormatIso8601, into `out` (room for kMaxIso8601Chars), returning the characters written. Without a printf or
/// a string per call: the CSV writers call it once per row, 16 million times for a year of epochs.
std::size_t FormatIso8601(double t_s, char* out);

/// A declared time format, strptime-like but locale-free. Conversions:
///   %Y four-digit year   %m month 1-12 (1-2 digits)   %d day (1-2 digits)   %b English month abbreviation
///   (Jan..Dec, any case)   %H hour 0-23   %I hour 1-12 with %p (AM or PM, any case: 12 AM is midnight)
///   %M minute 0-59   %S second 0-59 with an optional decimal fraction   %z a zone: Z or an offset ±hh:mm, ±hhmm,
///   ±hh   %% a literal percent sign. Every other character must appear literally. Without %z the stamp is taken
///   as UTC (or in the stream's ClockZone, TimeColumnParser).
class TimeFormat {
 public:
  /// Compiles the format; throws InputError (prefixed by `where`) for an unknown conversion or a format that does
  /// not give at least a year, a month and a day. decimal_comma: %S's fraction may follow a comma as well as a
  /// point ("05,250"), as in a file declared decimal = ",".
  TimeFormat(const std::string& format, const std::string& where, bool decimal_comma = false);

  /// Parses the whole text; false if it does not match or a field is out of range. *has_zone (when given) says
  /// whether the format's %z gave the stamp its own zone.
  bool Parse(std::string_view text, double* t_s, bool* has_zone = nullptr) const;

  const std::string& format() const { return format_; }

 private:
  struct Piece {
    char conversion = 0;  // 'Y', 'm', ... or 0 for a literal.
    char literal = 0;
  };
  std::string format_;
  bool decimal_comma_ = false;
  std::vector<Piece> pieces_;
};

/// Parses a file's time column row by row. With no declared format the first stamp decides the kind (ISO 8601 or
/// Unix seconds) and every later row must be of the same kind: a file may not mix the two (docs/formats.md).
class TimeColumnParser {
 public:
  /// `format` empty: ISO 8601 / Unix seconds, detected; otherwise a TimeFormat. `where` prefixes format errors.
  /// Calendar stamps without a zone of their own are in `zone` (Unix seconds are UTC by definition: a file of them
  /// with a zone other than UTC is an InputError, since the zone would change nothing the user expects).
  /// decimal_comma (a file declared decimal = ","): a fraction of a second may follow a comma, in calendar stamps
  /// ("12:30:05,250") and in Unix seconds ("1700000000,25"), as well as a point.
  explicit TimeColumnParser(const std::string& format = "", const std::string& where = "", ClockZone zone = {},
                            bool decimal_comma = false);

  /// Parses one stamp. Missing text (empty, NaN, NA) gives NaN. Throws InputError "FILE:LINE: ..." when the stamp
  /// cannot be read, is of the other kind than the file's first stamp, or lies outside kTimeRange (core/io/ranges.h).
  double Parse(std::string_view text, const std::string& file, std::size_t line);

  enum class Kind { kUnknown, kUnixSeconds, kIso8601, kDeclared };
  Kind kind() const { return kind_; }

 private:
  double ParseStamp(std::string_view text, const std::string& file, std::size_t line);
  // Unix seconds, with a decimal comma where the file has one.
  bool ParseUnixSeconds(std::string_view text, double* t_s) const;

  // A calendar stamp without a zone, read as if UTC, into the clock's zone.
  double FromClock(double local_s, std::string_view text, const std::string& file, std::size_t line);

  Kind kind_ = Kind::kUnknown;
  std::size_t first_line_ = 0;
  std::optional<TimeFormat> format_;
  ClockZone zone_;
  bool decimal_comma_ = false;
  double previous_utc_s_ = -INFINITY;  // The last stamp put through the zone (a repeated hour runs on from it).
};

}  // namespace reckon
