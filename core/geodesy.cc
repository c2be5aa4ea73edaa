// Local east/north frame on WGS84 (GeographicLib::LocalCartesian) and the GPS accuracy filter.
#include "core/geodesy.h"

#include <cmath>
#include <sstream>

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>

#include "core/error.h"

namespace reckon {
namespace {

bool PassesAccuracy(double h_acc_m, double max_h_acc_m) {
  return std::isnan(h_acc_m) || h_acc_m <= max_h_acc_m;
}

}  // namespace

LocalFrame::LocalFrame(double lat0_deg, double lon0_deg)
    : lat0_deg_(lat0_deg), lon0_deg_(lon0_deg), cartesian_(lat0_deg, lon0_deg, 0.0) {
  const double a = GeographicLib::Constants::WGS84_a(), f = GeographicLib::Constants::WGS84_f();
  const double b = a * (1.0 - f);
  const double phi = lat0_deg * kPi / 180.0, lambda = lon0_deg * kPi / 180.0;
  const double sp = std::sin(phi), cp = std::cos(phi), sl = std::sin(lambda), cl = std::cos(lambda);
  double o[3];
  GeographicLib::Geocentric::WGS84().Forward(lat0_deg, lon0_deg, 0.0, o[0], o[1], o[2]);
  const double east[3] = {-sl, cl, 0.0};
  const double north[3] = {-sp * cl, -sp * sl, cp};
  const double up[3] = {cp * cl, cp * sl, sp};
  const double d[3] = {1.0 / (a * a), 1.0 / (a * a), 1.0 / (b * b)};
  auto dot = [&d](const double* x, const double* y) { return x[0] * d[0] * y[0] + x[1] * d[1] * y[1] + x[2] * d[2] * y[2]; };
  ode_ = dot(o, east);
  odn_ = dot(o, north);
  odu_ = dot(o, up);
  ede_ = dot(east, east);
  edn_ = dot(east, north);
  ndn_ = dot(north, north);
  edu_ = dot(east, up);
  ndu_ = dot(north, up);
  udu_ = dot(up, up);
}

void LocalFrame::Forward(double lat_deg, double lon_deg, double* east_m, double* north_m) const {
  double up_m = 0.0;
  cartesian_.Forward(lat_deg, lon_deg, 0.0, *east_m, *north_m, up_m);
}

void LocalFrame::Reverse(double east_m, double north_m, double* lat_deg, double* lon_deg) const {
  // The "up" coordinate u of the ellipsoid point above or below (east, north) solves A u² + B u + C = 0 with
  // w = eE + nN: A = UᵀDU, B = 2(O + w)ᵀDU, C = 2OᵀDw + wᵀDw (OᵀDO = 1: the origin is on the ellipsoid, so that
  // term is dropped exactly rather than cancelled in rounding). The root near 0 in the form without cancellation;
  // one geodetic conversion then, where a fixed-point iteration on u took nine.
  const double e = east_m, n = north_m;
  const double a = udu_;
  const double b = 2.0 * (odu_ + e * edu_ + n * ndu_);
  const double c = 2.0 * (e * ode_ + n * odn_) + e * e * ede_ + 2.0 * e * n * edn_ + n * n * ndn_;
  const double up_m = -2.0 * c / (b + std::sqrt(b * b - 4.0 * a * c));
  double h_m = 0.0;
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
