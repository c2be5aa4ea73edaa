// Calendar arithmetic and the time-stamp parsers. The day count uses the era decomposition of the proleptic
// Gregorian calendar (400-year cycles of 146097 days), which is exact for every year an int64 can hold here.
#include "core/io/time_parse.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include <date/tz.h>

#include "core/error.h"
#include "core/io/csv.h"
#include "core/io/ranges.h"
#include "core/types.h"

namespace reckon {
namespace {

constexpr std::int64_t kSecondsPerDay = 86400;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Reads between min_digits and max_digits decimal digits at text[*pos].
bool ReadInt(std::string_view text, std::size_t* pos, int min_digits, int max_digits, int* value) {
  int v = 0, n = 0;
  while (*pos < text.size() && n < max_digits && IsDigit(text[*pos])) {
    v = v * 10 + (text[*pos] - '0');
    ++*pos;
    ++n;
  }
  if (n < min_digits) return false;
  *value = v;
  return true;
}

// Reads seconds "ss" or "ss.fff..." (1 or 2 integer digits unless exactly_two) at text[*pos]; with decimal_comma
// the fraction may also follow a comma, "ss,fff" (a file whose numbers are written 1,5).
bool ReadSeconds(std::string_view text, std::size_t* pos, bool exactly_two, double* seconds,
                 bool decimal_comma = false) {
  int whole = 0;
  if (!ReadInt(text, pos, exactly_two ? 2 : 1, 2, &whole)) return false;
  double fraction = 0.0;
  const bool comma = decimal_comma && *pos + 1 < text.size() && text[*pos] == ',' && IsDigit(text[*pos + 1]);
  if (*pos < text.size() && (text[*pos] == '.' || comma)) {
    const std::size_t begin = *pos;
    ++*pos;
    const std::size_t digits_begin = *pos;
    while (*pos < text.size() && IsDigit(text[*pos])) ++*pos;
    if (*pos == digits_begin) return false;
    // "0.fff" parsed by from_chars: exact rounding of the fraction, no locale.
    std::string buffer = "0.";
    buffer.append(text.data() + begin + 1, *pos - begin - 1);
    auto [ptr, ec] = std::from_chars(buffer.data(), buffer.data() + buffer.size(), fraction);
    if (ec != std::errc() || ptr != buffer.data() + buffer.size()) return false;
  }
  if (whole > 59) return false;
  *seconds = whole + fraction;
  return true;
}

bool ValidDateTime(std::int64_t year, int month, int day, int hour, int minute) {
  return month >= 1 && month <= 12 && day >= 1 && day <= DaysInMonth(year, month) && hour >= 0 && hour <= 23 &&
         minute >= 0 && minute <= 59;
}

double ToUnix(std::int64_t year, int month, int day, int hour, int minute, double seconds) {
  const std::int64_t whole = DaysFromCivil(year, month, day) * kSecondsPerDay + hour * 3600 + minute * 60;
  return static_cast<double>(whole) + seconds;
}

bool ParseMonthAbbreviation(std::string_view text, std::size_t* pos, int* month) {
  static constexpr const char* kMonths[12] = {"jan", "feb", "mar", "apr", "may", "jun",
                                              "jul", "aug", "sep", "oct", "nov", "dec"};
  if (*pos + 3 > text.size()) return false;
  char lower[3];
  for (int i = 0; i < 3; ++i) {
    char c = text[*pos + i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    lower[i] = c;
  }
  for (int m = 0; m < 12; ++m) {
    if (lower[0] == kMonths[m][0] && lower[1] == kMonths[m][1] && lower[2] == kMonths[m][2]) {
      *month = m + 1;
      *pos += 3;
      return true;
    }
  }
  return false;
}

// A zone at text[*pos]: "Z", or "+hh:mm", "+hhmm", "+hh" (or "-"), at most 18 hours. Sets the offset east of
// UTC, seconds.
bool ReadZone(std::string_view text, std::size_t* pos, double* offset_s) {
  if (*pos < text.size() && text[*pos] == 'Z') {
    ++*pos;
    *offset_s = 0.0;
    return true;
  }
  if (*pos >= text.size() || (text[*pos] != '+' && text[*pos] != '-')) return false;
  const double sign = text[*pos] == '-' ? -1.0 : 1.0;
  ++*pos;
  int hours = 0, minutes = 0;
  if (!ReadInt(text, pos, 2, 2, &hours)) return false;
  if (*pos < text.size() && text[*pos] == ':') ++*pos;
  if (*pos < text.size() && IsDigit(text[*pos]) && !ReadInt(text, pos, 2, 2, &minutes)) return false;
  if (hours > 18 || minutes > 59 || hours * 60 + minutes > 18 * 60) return false;
  *offset_s = sign * (hours * 3600.0 + minutes * 60.0);
  return true;
}

// AM or PM, any case, at text[*pos]: true with *pm set.
bool ReadMeridiem(std::string_view text, std::size_t* pos, bool* pm) {
  if (*pos + 2 > text.size()) return false;
  const char a = static_cast<char>(text[*pos] | 0x20), m = static_cast<char>(text[*pos + 1] | 0x20);
  if ((a != 'a' && a != 'p') || m != 'm') return false;
  *pm = a == 'p';
  *pos += 2;
  return true;
}

}  // namespace

std::int64_t DaysFromCivil(std::int64_t year, int month, int day) {
  // Shift the year to start in March so that the leap day is the last day of the shifted year.
  const std::int64_t y = month <= 2 ? year - 1 : year;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t year_of_era = y - era * 400;                                     // [0, 399]
  const int shifted_month = month > 2 ? month - 3 : month + 9;                          // March = 0
  const std::int64_t day_of_year = (153 * shifted_month + 2) / 5 + day - 1;            // [0, 365]
  const std::int64_t day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  constexpr std::int64_t kDaysTo1970FromEra0 = 719468;  // 0000-03-01 to 1970-01-01.
  return era * 146097 + day_of_era - kDaysTo1970FromEra0;
}

void CivilFromDays(std::int64_t days, std::int64_t* year, int* month, int* day) {
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t day_of_era = z - era * 146097;
  const std::int64_t year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36524 - day_of_era / 146096) / 365;
  const std::int64_t day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
  const std::int64_t shifted_month = (5 * day_of_year + 2) / 153;
  *day = static_cast<int>(day_of_year - (153 * shifted_month + 2) / 5 + 1);
  *month = static_cast<int>(shifted_month < 10 ? shifted_month + 3 : shifted_month - 9);
  *year = year_of_era + era * 400 + (*month <= 2 ? 1 : 0);
}

int DaysInMonth(std::int64_t year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) return 0;
  if (month == 2) {
    const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    return leap ? 29 : 28;
  }
  return kDays[month - 1];
}

bool LooksLikeIso8601(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  return text.size() >= 10 && IsDigit(text[0]) && IsDigit(text[1]) && IsDigit(text[2]) && IsDigit(text[3]) &&
         text[4] == '-' && IsDigit(text[5]) && IsDigit(text[6]) && text[7] == '-' && IsDigit(text[8]) &&
         IsDigit(text[9]);
}

bool ParseIso8601(std::string_view text, double* t_s, bool* has_zone, bool decimal_comma) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (!LooksLikeIso8601(text)) return false;
  std::size_t pos = 0;
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
  ReadInt(text, &pos, 4, 4, &year);
  ++pos;
  ReadInt(text, &pos, 2, 2, &month);
  ++pos;
  ReadInt(text, &pos, 2, 2, &day);
  if (pos >= text.size() || (text[pos] != 'T' && text[pos] != ' ')) return false;
  ++pos;
  if (!ReadInt(text, &pos, 2, 2, &hour) || pos >= text.size() || text[pos] != ':') return false;
  ++pos;
  if (!ReadInt(text, &pos, 2, 2, &minute) || pos >= text.size() || text[pos] != ':') return false;
  ++pos;
  double seconds = 0.0;
  if (!ReadSeconds(text, &pos, /*exactly_two=*/true, &seconds, decimal_comma)) return false;
  double offset_s = 0.0;
  const bool zoned = pos < text.size();
  if (zoned && (!ReadZone(text, &pos, &offset_s) || pos != text.size())) return false;
  if (!ValidDateTime(year, month, day, hour, minute)) return false;
  *t_s = ToUnix(year, month, day, hour, minute, seconds) - offset_s;
  if (has_zone) *has_zone = zoned;
  return true;
}

ClockZone::ClockZone(const std::string& spec, const std::string& where) : spec_(spec.empty() ? "UTC" : spec) {
  if (spec_ == "UTC" || spec_ == "Z") return;
  if (spec_[0] == '+' || spec_[0] == '-') {
    std::size_t pos = 0;
    if (!ReadZone(spec_, &pos, &offset_s_) || pos != spec_.size()) {
      throw InputError(where + "time zone '" + ShownText(spec_) + "' is not an offset like +01:00, -0530 or +05 "
                       "(at most 18 hours), nor an IANA name like Europe/Berlin");
    }
    return;
  }
  try {
    zone_ = date::locate_zone(spec_);
  } catch (const std::exception&) {
    throw InputError(where + "time zone '" + ShownText(spec_) + "' is not in the system's time-zone database: give "
                     "an IANA name such as Europe/Berlin or America/Anchorage (Debian: package tzdata), or a fixed "
                     "offset such as +01:00");
  }
}

ClockZone::Mapping ClockZone::ToUtc(double local_s, double not_before_s, double* utc_s) const {
  if (zone_ == nullptr) {
    *utc_s = local_s - offset_s_;
    return Mapping::kUnique;
  }
  const auto* zone = static_cast<const date::time_zone*>(zone_);
  const double whole = std::floor(local_s);
  const date::local_seconds local{std::chrono::seconds(static_cast<std::int64_t>(whole))};
  const date::local_info info = zone->get_info(local);
  const double fraction = local_s - whole;
  if (info.result == date::local_info::nonexistent) return Mapping::kNonexistent;
  const double first = whole - static_cast<double>(info.first.offset.count()) + fraction;
  if (info.result == date::local_info::unique) {
    *utc_s = first;
    return Mapping::kUnique;
  }
  // Ambiguous: the first mapping is the earlier instant (still on daylight time), the second the later.
  const double second = whole - static_cast<double>(info.second.offset.count()) + fraction;
  *utc_s = first >= not_before_s ? first : second;
  return Mapping::kAmbiguous;
}

std::size_t FormatIso8601(double t_s, char* out) {
  if (!std::isfinite(t_s)) {
    std::memcpy(out, "NaN", 3);
    return 3;
  }
  const std::int64_t total_ms = std::llround(t_s * 1000.0);
  // Floor division so that times before 1970 format correctly.
  std::int64_t days = total_ms / (kSecondsPerDay * 1000);
  std::int64_t ms_of_day = total_ms % (kSecondsPerDay * 1000);
  if (ms_of_day < 0) {
    ms_of_day += kSecondsPerDay * 1000;
    --days;
  }
  std::int64_t year;
  int month, day;
  CivilFromDays(days, &year, &month, &day);
  const int hour = static_cast<int>(ms_of_day / 3600000);
  const int minute = static_cast<int>(ms_of_day / 60000 % 60);
  const int second = static_cast<int>(ms_of_day / 1000 % 60);
  const int ms = static_cast<int>(ms_of_day % 1000);
  if (year < 0 || year > 9999) {  // Outside four digits: the general formatter.
    return static_cast<std::size_t>(std::snprintf(out, kMaxIso8601Chars, "%04lld-%02d-%02dT%02d:%02d:%02d.%03dZ",
                                                  static_cast<long long>(year), month, day, hour, minute, second,
                                                  ms));
  }
  // Each field's digits, then the character after it.
  const struct {
    int value, width;
    char after;
  } fields[] = {{static_cast<int>(year), 4, '-'}, {month, 2, '-'}, {day, 2, 'T'}, {hour, 2, ':'},
                {minute, 2, ':'},             {second, 2, '.'}, {ms, 3, 'Z'}};
  char* p = out;
  for (const auto& f : fields) {
    int value = f.value;
    for (int k = f.width - 1; k >= 0; --k, value /= 10) p[k] = static_cast<char>('0' + value % 10);
    p += f.width;
    *p++ = f.after;
  }
  return static_cast<std::size_t>(p - out);
}

std::string FormatIso8601(double t_s) {
  char buffer[kMaxIso8601Chars];
  return std::string(buffer, FormatIso8601(t_s, buffer));
}

TimeFormat::TimeFormat(const std::string& format, const std::string& where, bool decimal_comma)
    : format_(format), decimal_comma_(decimal_comma) {
  bool has_year = false, has_month = false, has_day = false, has_12_hour = false, has_meridiem = false;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') {
      pieces_.push_back({0, format[i]});
      continue;
    }
    if (i + 1 == format.size()) {
      throw InputError(where + "time format '" + format + "' ends with a lone '%'; write %% for a percent sign");
    }
    const char c = format[++i];
    switch (c) {
      case 'Y': has_year = true; break;
      case 'm': case 'b': has_month = true; break;
      case 'd': has_day = true; break;
      case 'H': case 'M': case 'S': case 'z': break;
      case 'I': has_12_hour = true; break;
      case 'p': has_meridiem = true; break;
      case '%': pieces_.push_back({0, '%'}); continue;
      default:
        throw InputError(where + "time format '" + format + "': unknown conversion %" + std::string(1, c) +
                         "; supported: %Y %m %d %b %H %I %p %M %S %z %%");
    }
    pieces_.push_back({c, 0});
  }
  if (!has_year || !has_month || !has_day) {
    throw InputError(where + "time format '" + format + "' must give the date: %Y, %m or %b, and %d");
  }
  if (has_12_hour != has_meridiem) {
    throw InputError(where + "time format '" + format + "': %I (a 12-hour clock) and %p (AM/PM) go together; use "
                     "%H for a 24-hour clock");
  }
}

bool TimeFormat::Parse(std::string_view text, double* t_s, bool* has_zone) const {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  std::size_t pos = 0;
  int year = 0, month = 0, day = 0, hour = 0, minute = 0;
  double seconds = 0.0, offset_s = 0.0;
  bool zoned = false, twelve_hour = false, pm = false;
  for (const Piece& p : pieces_) {
    bool ok = true;
    switch (p.conversion) {
      case 0: ok = pos < text.size() && text[pos] == p.literal; pos += ok ? 1 : 0; break;
      case 'Y': ok = ReadInt(text, &pos, 4, 4, &year); break;
      case 'm': ok = ReadInt(text, &pos, 1, 2, &month); break;
      case 'b': ok = ParseMonthAbbreviation(text, &pos, &month); break;
      case 'd': ok = ReadInt(text, &pos, 1, 2, &day); break;
      case 'H': ok = ReadInt(text, &pos, 1, 2, &hour); break;
      case 'I': ok = ReadInt(text, &pos, 1, 2, &hour) && hour >= 1 && hour <= 12; twelve_hour = true; break;
      case 'p': ok = ReadMeridiem(text, &pos, &pm); break;
      case 'z': ok = ReadZone(text, &pos, &offset_s); zoned = true; break;
      case 'M': ok = ReadInt(text, &pos, 1, 2, &minute); break;
      case 'S': ok = ReadSeconds(text, &pos, /*exactly_two=*/false, &seconds, decimal_comma_); break;
      default: ok = false;
    }
    if (!ok) return false;
  }
  if (twelve_hour) hour = hour % 12 + (pm ? 12 : 0);  // 12 AM is midnight, 12 PM noon.
  if (pos != text.size() || !ValidDateTime(year, month, day, hour, minute)) return false;
  *t_s = ToUnix(year, month, day, hour, minute, seconds) - offset_s;
  if (has_zone) *has_zone = zoned;
  return true;
}

TimeColumnParser::TimeColumnParser(const std::string& format, const std::string& where, ClockZone zone,
                                   bool decimal_comma)
    : zone_(std::move(zone)), decimal_comma_(decimal_comma) {
  if (!format.empty()) {
    format_.emplace(format, where, decimal_comma);
    kind_ = Kind::kDeclared;
  }
}

double TimeColumnParser::Parse(std::string_view text, const std::string& file, std::size_t line) {
  const double t = ParseStamp(text, file, line);
  if (!std::isnan(t) && !kTimeRange.Contains(t)) {
    throw InputError(At(file, line, "time '" + ShownText(text) +
                                        "' is outside 1970-01-01 to 2099-12-31 UTC, the valid range; is it in "
                                        "milliseconds, or is the row corrupt (list it in skip_lines)?"));
  }
  return t;
}

double TimeColumnParser::ParseStamp(std::string_view text, const std::string& file, std::size_t line) {
  double t = kNaN;
  // Fast path for the common case, a file of Unix seconds: one from_chars and done.
  if (kind_ == Kind::kUnixSeconds && ParseCsvNumber(text, &t)) return t;
  if (IsMissingField(text)) return kNaN;
  bool has_zone = false;
  if (format_) {
    if (!format_->Parse(text, &t, &has_zone)) {
      throw InputError(At(file, line, "cannot read time '" + ShownText(text) + "' with the declared format '" +
                                          format_->format() + "'; check time_format"));
    }
    return has_zone ? t : FromClock(t, text, file, line);
  }
  const bool iso = LooksLikeIso8601(text);
  if (kind_ == Kind::kUnknown) {
    kind_ = iso ? Kind::kIso8601 : Kind::kUnixSeconds;
    first_line_ = line;
  }
  const Kind kind = iso ? Kind::kIso8601 : Kind::kUnixSeconds;
  if (kind != kind_) {
    throw InputError(At(file, line, "time '" + ShownText(text) + "' is " +
                                        (iso ? "ISO 8601" : "not ISO 8601") + " but line " +
                                        std::to_string(first_line_) + " is " +
                                        (iso ? "Unix seconds" : "ISO 8601") +
                                        "; a file may not mix the two, write every time the same way"));
  }
  const bool ok = iso ? ParseIso8601(text, &t, &has_zone, decimal_comma_) : ParseUnixSeconds(text, &t);
  if (!ok) {
    throw InputError(At(file, line, "cannot read time '" + ShownText(text) +
                                        "'; expected Unix seconds (1700000000.02) or ISO 8601 "
                                        "(2023-11-14T22:13:20.02Z, or with an offset such as +01:00)"));
  }
  if (!iso && !zone_.is_utc()) {
    throw InputError(At(file, line, "time '" + ShownText(text) + "' is Unix seconds, which are UTC whatever the "
                                        "clock's zone, but time_zone = \"" + zone_.spec() +
                                        "\" is set; remove time_zone, or write calendar stamps"));
  }
  return iso && !has_zone ? FromClock(t, text, file, line) : t;
}

bool TimeColumnParser::ParseUnixSeconds(std::string_view text, double* t_s) const {
  const std::size_t comma = decimal_comma_ ? text.find(',') : std::string_view::npos;
  if (comma == std::string_view::npos) return ParseCsvNumber(text, t_s) && std::isfinite(*t_s);
  std::string dotted(text);  // "1700000000,25" in a decimal-comma file: its numbers' rule.
  dotted[comma] = '.';
  return ParseCsvNumber(dotted, t_s) && std::isfinite(*t_s);
}

double TimeColumnParser::FromClock(double local_s, std::string_view text, const std::string& file,
                                   std::size_t line) {
  if (zone_.is_utc()) return local_s;
  double utc = kNaN;
  if (zone_.ToUtc(local_s, previous_utc_s_, &utc) == ClockZone::Mapping::kNonexistent) {
    throw InputError(At(file, line, "time '" + ShownText(text) + "' does not exist in " + zone_.spec() +
                                        " (the clocks skip that hour when daylight saving starts); is time_zone "
                                        "right, or did the collar log in standard time all year (give the fixed "
                                        "offset, e.g. +01:00)?"));
  }
  previous_utc_s_ = utc;
  return utc;
}

}  // namespace reckon
