// A local level frame: WGS84 latitude/longitude <-> east/north metres about a deployment's origin. Ground shared
// by the readers (truth.csv, track writers), the preparation (geodesy.h) and the simulator.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>

namespace reckon {

/// A local level frame (east, north) tangent to the WGS84 ellipsoid at an origin on the ellipsoid (height 0).
/// Points are taken on the ellipsoid (height 0) both ways, so Reverse(Forward(p)) = p to well below a millimetre
/// at tens of kilometres from the origin (the frame's "up" coordinate is solved for, not assumed 0).
class LocalFrame {
 public:
  /// lat0_deg in [−90, 90], lon0_deg any (degrees WGS84).
  LocalFrame(double lat0_deg, double lon0_deg);

  /// Geodetic point (height 0) -> metres east and north of the origin.
  void Forward(double lat_deg, double lon_deg, double* east_m, double* north_m) const;
  /// Metres east/north of the origin -> the point on the ellipsoid (height 0) that Forward maps there.
  void Reverse(double east_m, double north_m, double* lat_deg, double* lon_deg) const;

  double lat0_deg() const { return lat0_deg_; }
  double lon0_deg() const { return lon0_deg_; }

 private:
  double lat0_deg_;
  double lon0_deg_;
  GeographicLib::LocalCartesian cartesian_;
  // For Reverse: the ellipsoid x²/a² + y²/a² + z²/b² = 1 seen from the frame. With the origin O (geocentric) and
  // the east, north, up unit vectors E, N, U, a point (e, n, u) is O + eE + nN + uU; these are the products with
  // D = diag(1/a², 1/a², 1/b²) that the quadratic in u needs.
  double ode_ = 0.0, odn_ = 0.0, odu_ = 0.0;             // OᵀDE, OᵀDN, OᵀDU
  double ede_ = 0.0, edn_ = 0.0, ndn_ = 0.0;             // EᵀDE, EᵀDN, NᵀDN
  double edu_ = 0.0, ndu_ = 0.0, udu_ = 0.0;             // EᵀDU, NᵀDU, UᵀDU
  // O, E, N, U themselves (geocentric metres and unit vectors), for the point's geocentric coordinates.
  double o_[3] = {0.0, 0.0, 0.0}, e_[3] = {0.0, 0.0, 0.0}, n_[3] = {0.0, 0.0, 0.0}, u_[3] = {0.0, 0.0, 0.0};
  double b2_over_a2_ = 1.0;  // (b/a)², b the semi-minor axis
};

}  // namespace reckon
