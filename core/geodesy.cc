// Local east/north frame on WGS84 (GeographicLib::LocalCartesian) and the GPS accuracy filter.
#include "core/geodesy.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace reckon {
namespace {

// Reverse needs the "up" coordinate of the ellipsoid point below (east, north), which depends on that point:
// a fixed-point iteration converges by ~1e-4 per step at 50 km, so a few steps reach rounding level.
constexpr int kReverseIterations = 4;

bool PassesAccuracy(double h_acc_m, double max_h_acc_m) {
  return std::isnan(h_acc_m) || h_acc_m <= max_h_acc_m;
}

}  // namespace

LocalFrame::LocalFrame(double lat0_deg, double lon0_deg)
    : lat0_deg_(lat0_deg), lon0_deg_(lon0_deg), cartesian_(lat0_deg, lon0_deg, 0.0) {}

void LocalFrame::Forward(double lat_deg, double lon_deg, double* east_m, double* north_m) const {
  double up_m = 0.0;
  cartesian_.Forward(lat_deg, lon_deg, 0.0, *east_m, *north_m, up_m);
}

void LocalFrame::Reverse(double east_m, double north_m, double* lat_deg, double* lon_deg) const {
  double up_m = 0.0;
  double h_m = 0.0;
  for (int i = 0; i < kReverseIterations; ++i) {
    cartesian_.Reverse(east_m, north_m, up_m, *lat_deg, *lon_deg, h_m);
    double e = 0.0, n = 0.0;
    cartesian_.Forward(*lat_deg, *lon_deg, 0.0, e, n, up_m);
  }
  cartesian_.Reverse(east_m, north_m, up_m, *lat_deg, *lon_deg, h_m);
}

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
