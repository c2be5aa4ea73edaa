// The frame at the first good fix and the GPS accuracy filter.
#include "core/prep/geodesy.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace reckon {
namespace {

bool PassesAccuracy(double h_acc_m, double max_h_acc_m) {
  return std::isnan(h_acc_m) || h_acc_m <= max_h_acc_m;
}

}  // namespace

LocalFrame FrameAtFirstGoodFix(const std::vector<GpsFix>& fixes, double max_h_acc_m,
                               const std::string& deployment_id) {
  for (const GpsFix& fix : fixes) {
    if (PassesAccuracy(fix.h_acc_m, max_h_acc_m) && std::isfinite(fix.lat_deg) && std::isfinite(fix.lon_deg)) {
      return LocalFrame(fix.lat_deg, fix.lon_deg);
    }
  }
  std::ostringstream message;
  message << "deployment " << deployment_id << ": no GPS fix with accuracy <= " << max_h_acc_m
          << " m (of " << fixes.size()
          << " read): positions are unobservable; raise max_h_acc_m or check the GPS file";
  throw InputError(message.str());
}

std::vector<LocalFix> ToLocalFixes(const std::vector<GpsFix>& fixes, const LocalFrame& frame, double max_h_acc_m,
                                   GpsFilterSummary* summary) {
  GpsFilterSummary local_summary;
  std::vector<LocalFix> out;
  out.reserve(fixes.size());
  for (const GpsFix& fix : fixes) {
    if (!PassesAccuracy(fix.h_acc_m, max_h_acc_m)) {
      ++local_summary.dropped_accuracy;
      continue;
    }
    if (std::isnan(fix.h_acc_m)) ++local_summary.missing_accuracy;
    LocalFix local;
    local.t_s = fix.t_s;
    frame.Forward(fix.lat_deg, fix.lon_deg, &local.east_m, &local.north_m);
    local.h_acc_m = fix.h_acc_m;
    local.speed_mps = fix.speed_mps;
    local.speed_acc_mps = fix.speed_acc_mps;
    local.course_rad = fix.course_rad;
    local.course_acc_rad = fix.course_acc_rad;
    out.push_back(local);
  }
  local_summary.kept = out.size();
  if (summary != nullptr) *summary = local_summary;
  return out;
}

}  // namespace reckon
