// Local east/north frame on WGS84 (GeographicLib::LocalCartesian).
#include "core/local_frame.h"

#include <cmath>

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>

#include "core/types.h"

namespace reckon {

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
  for (int i = 0; i < 3; ++i) {
    o_[i] = o[i];
    e_[i] = east[i];
    n_[i] = north[i];
    u_[i] = up[i];
  }
  b2_over_a2_ = (b / a) * (b / a);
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
  // The point X = O + eE + nN + uU is on the ellipsoid (to rounding), so its geodetic latitude is that of
  // the ellipsoid's normal there, ∝ (x/a², y/a², z/b²): tan(lat) = z / (p·b²/a²), p = sqrt(x² + y²). A
  // general geocentric-to-geodetic conversion (GeographicLib's, for any height) costs several times more: on a
  // year's track of 15.8 M points it was a fifth of a DCDR run's CPU (docs/performance.md, "The track's
  // latitude and longitude in closed form"). Rounding puts X within nanometres of the surface, and a height h
  // along the normal moves this latitude by about h·e²/N rad (1e-18 rad here); tests/core/prep/geodesy_test.cc
  // checks it against the general conversion.
  double x[3];
  for (int i = 0; i < 3; ++i) x[i] = o_[i] + e * e_[i] + n * n_[i] + up_m * u_[i];
  const double p = std::sqrt(x[0] * x[0] + x[1] * x[1]);
  *lat_deg = std::atan2(x[2], p * b2_over_a2_) * (180.0 / kPi);
  *lon_deg = std::atan2(x[1], x[0]) * (180.0 / kPi);
}

}  // namespace reckon
