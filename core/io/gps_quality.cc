// A fix's accuracy and verdict from its quality columns (core/io/gps_quality.h).
#include "core/io/gps_quality.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/error.h"

namespace reckon {

double HdopToHorizontalAccuracy_m(double hdop, double uere_m) { return hdop * uere_m; }

double FixQualityJudge::Accuracy_m(const FixQuality& q, std::size_t line) {
  if (!std::isnan(q.own_h_acc_m)) return q.own_h_acc_m;
  if (std::isnan(q.hdop)) return kNaN;
  if (std::isnan(rules_.uere_m)) {
    // No default UERE (docs/formats.md, "HDOP"): a guessed one would decide which fixes pass max_h_acc_m.
    throw InputError(At(rules_.path, line,
                        "the fix has " + rules_.hdop_column + " " + ShownNumber(q.hdop) +
                            (rules_.h_acc_column.empty() ? "" : " but no " + rules_.h_acc_column) +
                            ": turning HDOP into metres needs the receiver's range error; add [gps] uere_m = ... "
                            "(1-sigma, metres, from the collar's data sheet or a test at a surveyed point; "
                            "docs/formats.md, \"HDOP\")"));
  }
  ++from_hdop_;
  return HdopToHorizontalAccuracy_m(q.hdop, rules_.uere_m);
}

bool FixQualityJudge::Keep(const FixQuality& q, std::size_t line) {
  if (std::isnan(q.satellites)) return true;
  if (!std::isnan(q.satellites) && q.satellites != std::floor(q.satellites)) {
    throw InputError(At(rules_.path, line, "column '" + rules_.satellite_column + "': " + ShownNumber(q.satellites) +
                                               " is not a whole number of satellites; correct the row, or list its "
                                               "line in [gps] skip_lines"));
  }
  const bool keep = !(q.satellites < rules_.min_satellites);
  if (q.satellites < kSatellitesFor3dFix) {
    ++below_3d_;
    if (keep) ++below_3d_kept_;
  }
  if (!keep) ++dropped_;
  return keep;
}

void FixQualityJudge::Report(ReadReport* report) const {
  const std::string name = rules_.path + " (gps)";
  if (from_hdop_ > 0) {
    report->notes.push_back(name + ": " + std::to_string(from_hdop_) + " fix(es) without " +
                            (rules_.h_acc_column.empty() ? std::string("an accuracy") : rules_.h_acc_column) +
                            " took h_acc = " + rules_.hdop_column + " x " + ShownNumber(rules_.uere_m) + " m (uere_m)");
  }
  if (below_3d_ > 0) {
    report->notes.push_back(name + ": " + std::to_string(below_3d_) + " fix(es) from fewer than " +
                            std::to_string(kSatellitesFor3dFix) + " satellites (" + rules_.satellite_column +
                            "; 2-D fixes, poorer), " + std::to_string(below_3d_kept_) + " kept" +
                            (rules_.min_satellites > 0 ? "" : "; [gps] min_satellites = 4 drops them"));
  }
  if (dropped_ > 0) {
    report->notes.push_back(name + ": dropped " + std::to_string(dropped_) + " fix(es) from fewer than " +
                            std::to_string(rules_.min_satellites) + " satellites (min_satellites)");
  }
}

}  // namespace reckon
