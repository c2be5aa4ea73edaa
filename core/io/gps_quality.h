// A fix's horizontal accuracy from what a GPS file says about it: the receiver's own estimate in metres, the HDOP
// with the receiver's range error (UERE), and the number of satellites (docs/formats.md, "HDOP" and "Accuracy of
// a Movebank fix"). The one home of the HDOP convention, for every layout that has an HDOP column.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "core/types.h"

namespace reckon {

/// h_acc_m = HDOP · UERE: HDOP is the horizontal error's DRMS divided by the range error, so the product is the
/// 1-σ DRMS that max_h_acc_m is compared with. NaN when either is missing.
double HdopToHorizontalAccuracy_m(double hdop, double uere_m);

/// Fewer satellites than this give no 3-D position: the receiver solves for latitude and longitude with an assumed
/// height (a "2-D fix"), and its error grows with the height's error. Such fixes are counted in the read report.
inline constexpr int kSatellitesFor3dFix = 4;

/// What one row of a GPS file says about its fix's quality, as read (NaN where the file gives nothing).
struct FixQuality {
  double own_h_acc_m = kNaN;  ///< The receiver's horizontal accuracy estimate (1-σ), metres.
  double hdop = kNaN;         ///< Horizontal dilution of precision, no dimension.
  double satellites = kNaN;   ///< Satellites used in the fix.
};

/// How a file's quality columns are turned into an accuracy and a verdict. The defaults change nothing.
struct FixQualityRules {
  std::string path;              ///< The file, for messages.
  std::string h_acc_column;      ///< Column names, for messages ("" = the file's layout has none).
  std::string hdop_column;
  std::string satellite_column;
  double uere_m = kNaN;          ///< The receiver's range error (1-σ), metres; NaN = not stated.
  /// Fixes from fewer satellites are dropped (and counted); 0 keeps every fix (the default: the accuracy and
  /// max_h_acc_m judge it).
  int min_satellites = 0;
};

/// Applies FixQualityRules row by row and counts what it did, for the read report's notes.
class FixQualityJudge {
 public:
  explicit FixQualityJudge(FixQualityRules rules) : rules_(std::move(rules)) {}

  /// False for a fix from fewer than min_satellites satellites (counted); a row without a count is kept. A count
  /// that is not a whole number is an InputError at `line` (file line of the row).
  bool Keep(const FixQuality& q, std::size_t line);
  /// The kept fix's h_acc_m by precedence: (1) the receiver's own estimate where the row has one; (2) else
  /// HDOP · UERE where the row has an HDOP; (3) else NaN (unknown, kept by the accuracy filter). A row needing (2)
  /// without a stated UERE is an InputError at `line` saying what to do.
  double Accuracy_m(const FixQuality& q, std::size_t line);
  /// One note per kind of handling, appended to *report (nothing for a file without quality columns).
  void Report(ReadReport* report) const;

 private:
  FixQualityRules rules_;
  std::size_t from_hdop_ = 0, below_3d_ = 0, below_3d_kept_ = 0, dropped_ = 0;
};

}  // namespace reckon
