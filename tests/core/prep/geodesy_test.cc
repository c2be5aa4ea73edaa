// Tests for the local east/north frame and the GPS accuracy filter, against GeographicLib's geodesic distances.
#include "core/prep/geodesy.h"

#include <cmath>
#include <string>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include "core/error.h"

namespace reckon {
namespace {

constexpr double kRoundTripTolerance_m = 1e-3;
// A local tangent plane is not a map projection: at 1 km the plane distance and the geodesic distance differ by
// ~ d³/(R²) (micrometres); 1 mm leaves room for that and nothing else.
constexpr double kDistanceTolerance_m = 1e-3;
// Over 50 km the plane-vs-geodesic difference grows to ~ d³/(3R²) ≈ 1 m; this only checks gross scale.
constexpr double kLongDistanceRelTolerance = 1e-4;

double GeodesicDistance_m(double lat1, double lon1, double lat2, double lon2) {
  double s12 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(lat1, lon1, lat2, lon2, s12);
  return s12;
}

TEST(LocalFrameTest, OriginMapsToZero) {
  LocalFrame frame(51.7, -0.2);
  double e = 1.0, n = 1.0;
  frame.Forward(51.7, -0.2, &e, &n);
  EXPECT_NEAR(e, 0.0, kRoundTripTolerance_m);
  EXPECT_NEAR(n, 0.0, kRoundTripTolerance_m);
  EXPECT_DOUBLE_EQ(frame.lat0_deg(), 51.7);
  EXPECT_DOUBLE_EQ(frame.lon0_deg(), -0.2);
}

TEST(LocalFrameTest, RoundTripWithinAMillimetreOver50Km) {
  for (double lat0 : {-70.0, -19.5, 0.0, 51.7, 80.0}) {
    LocalFrame frame(lat0, 23.4);
    for (double east : {-50000.0, -12345.6, 0.0, 777.7, 50000.0}) {
      for (double north : {-50000.0, -3.2, 0.0, 25000.0, 50000.0}) {
        double lat = 0.0, lon = 0.0;
        frame.Reverse(east, north, &lat, &lon);
        double e2 = 0.0, n2 = 0.0;
        frame.Forward(lat, lon, &e2, &n2);
        EXPECT_NEAR(e2, east, kRoundTripTolerance_m) << lat0 << " " << east << " " << north;
        EXPECT_NEAR(n2, north, kRoundTripTolerance_m) << lat0 << " " << east << " " << north;
      }
    }
  }
}

// Reverse solves for the ellipsoid point in closed form: the round trip is exact to far below the millimetre the
// outputs print, at every latitude (poles included) and over 200 km.
TEST(LocalFrameTest, RoundTripWithinAMicrometreOver200Km) {
  for (double lat0 : {-90.0, -45.0, 0.0, 33.3, 89.9, 90.0}) {
    LocalFrame frame(lat0, -120.0);
    for (double east : {-200000.0, -0.001, 0.0, 1234.5, 200000.0}) {
      for (double north : {-200000.0, 0.0, 0.25, 99999.0}) {
        double lat = 0.0, lon = 0.0, e2 = 0.0, n2 = 0.0;
        frame.Reverse(east, north, &lat, &lon);
        frame.Forward(lat, lon, &e2, &n2);
        EXPECT_NEAR(e2, east, 1e-6) << lat0 << " " << east << " " << north;
        EXPECT_NEAR(n2, north, 1e-6) << lat0 << " " << east << " " << north;
      }
    }
  }
}

// Reverse's latitude is the ellipsoid normal's at the point it solves for; the oracle is GeographicLib's general
// conversion of the frame's (east, north, up), with up found by its own fixed-point iteration (up -= height, 20
// times: the height then stays within 10 nm, geocentric rounding at 6,400 km being about 1 nm). 1e-11 degrees is
// about a micrometre on the ground; the track files print 1e-8.
TEST(LocalFrameTest, ReverseAgreesWithTheGeneralGeodeticConversion) {
  constexpr double kAngleTolerance_deg = 1e-11;
  for (double lat0 : {-90.0, -60.5, -1e-3, 0.0, 33.3, 51.76, 89.99, 90.0}) {
    for (double lon0 : {-180.0, -0.24, 120.0, 179.99}) {
      const LocalFrame frame(lat0, lon0);
      const GeographicLib::LocalCartesian general(lat0, lon0, 0.0);
      for (double east : {-200000.0, -1234.5, 0.0, 0.3, 50000.0}) {
        for (double north : {-150000.0, -7.0, 0.0, 2500.0, 200000.0}) {
          double lat = 0.0, lon = 0.0;
          frame.Reverse(east, north, &lat, &lon);
          double up = 0.0, lat_g = 0.0, lon_g = 0.0, h = 1.0;
          for (int i = 0; i < 20; ++i) {
            general.Reverse(east, north, up, lat_g, lon_g, h);
            up -= h;
          }
          ASSERT_LT(std::fabs(h), 1e-8) << "the oracle's iteration did not converge";
          EXPECT_NEAR(lat, lat_g, kAngleTolerance_deg) << lat0 << " " << lon0 << " " << east << " " << north;
          // Longitude is undefined at a pole; elsewhere compare modulo 360°.
          if (std::fabs(lat_g) < 90.0 - 1e-9) {
            const double dlon = std::remainder(lon - lon_g, 360.0);
            EXPECT_NEAR(dlon * std::cos(lat_g * M_PI / 180.0), 0.0, kAngleTolerance_deg)
                << lat0 << " " << lon0 << " " << east << " " << north;
            EXPECT_GE(lon, -180.0);
            EXPECT_LE(lon, 180.0);
          }
        }
      }
    }
  }
}

TEST(LocalFrameTest, ReverseGivesThePointOnTheEllipsoidAtTheGeodesicDistance) {
  // A point 1 km due north along the geodesic: its frame coordinates must be (0, ~1000).
  const double lat0 = 51.7, lon0 = -0.2;
  double lat2 = 0.0, lon2 = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(lat0, lon0, 0.0, 1000.0, lat2, lon2);
  LocalFrame frame(lat0, lon0);
  double e = 0.0, n = 0.0;
  frame.Forward(lat2, lon2, &e, &n);
  EXPECT_NEAR(e, 0.0, kDistanceTolerance_m);
  EXPECT_NEAR(n, 1000.0, kDistanceTolerance_m);
  // And a point 1 km north-east: both components ~707 m, norm ~ the geodesic distance.
  GeographicLib::Geodesic::WGS84().Direct(lat0, lon0, 45.0, 1000.0, lat2, lon2);
  frame.Forward(lat2, lon2, &e, &n);
  EXPECT_NEAR(std::hypot(e, n), GeodesicDistance_m(lat0, lon0, lat2, lon2), kDistanceTolerance_m);
  EXPECT_NEAR(e, n, 0.1);  // azimuth 45° at the origin; meridian convergence over 1 km is ~1e-4 rad
}

TEST(LocalFrameTest, FarPointsScaleLikeGeodesics) {
  LocalFrame frame(-19.5, 23.4);
  double lat = 0.0, lon = 0.0;
  frame.Reverse(30000.0, -40000.0, &lat, &lon);
  const double geodesic = GeodesicDistance_m(-19.5, 23.4, lat, lon);
  EXPECT_NEAR(50000.0 / geodesic, 1.0, kLongDistanceRelTolerance);
}

GpsFix Fix(double t, double lat, double lon, double h_acc) {
  GpsFix f;
  f.t_s = t;
  f.lat_deg = lat;
  f.lon_deg = lon;
  f.h_acc_m = h_acc;
  f.speed_mps = 1.5;
  return f;
}

TEST(GpsFilterTest, DropsInaccurateKeepsUnknownAndCounts) {
  const std::vector<GpsFix> fixes = {Fix(0, 51.0, 0.0, 25.0), Fix(1, 51.001, 0.0, 10.0),
                                     Fix(2, 51.002, 0.0, kNaN), Fix(3, 51.003, 0.0, 10.5),
                                     Fix(4, 51.004, 0.0, 3.0)};
  const LocalFrame frame = FrameAtFirstGoodFix(fixes, 10.0, "dog1-t1");
  EXPECT_DOUBLE_EQ(frame.lat0_deg(), 51.001);  // the first fix (25 m) is not good enough
  GpsFilterSummary summary;
  const std::vector<LocalFix> local = ToLocalFixes(fixes, frame, 10.0, &summary);
  EXPECT_EQ(summary.kept, 3u);
  EXPECT_EQ(summary.dropped_accuracy, 2u);
  EXPECT_EQ(summary.missing_accuracy, 1u);
  ASSERT_EQ(local.size(), 3u);
  EXPECT_DOUBLE_EQ(local[0].t_s, 1.0);
  EXPECT_DOUBLE_EQ(local[1].t_s, 2.0);
  EXPECT_DOUBLE_EQ(local[2].t_s, 4.0);
  EXPECT_NEAR(local[0].north_m, 0.0, kRoundTripTolerance_m);
  EXPECT_NEAR(local[2].north_m, GeodesicDistance_m(51.001, 0.0, 51.004, 0.0), kDistanceTolerance_m);
  EXPECT_DOUBLE_EQ(local[2].speed_mps, 1.5);
  EXPECT_TRUE(std::isnan(local[1].h_acc_m));
  EXPECT_NO_THROW(ToLocalFixes(fixes, frame, 10.0, nullptr));
}

TEST(GpsFilterTest, NoGoodFixIsAnInputErrorNamingTheDeployment) {
  const std::vector<GpsFix> fixes = {Fix(0, 51.0, 0.0, 25.0), Fix(1, 51.0, 0.0, 11.0)};
  try {
    FrameAtFirstGoodFix(fixes, 10.0, "dog7-t3");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("deployment dog7-t3"), std::string::npos) << message;
    EXPECT_NE(message.find("no GPS fix with accuracy <= 10 m"), std::string::npos) << message;
    EXPECT_NE(message.find("raise max_h_acc_m"), std::string::npos) << message;
  }
  EXPECT_THROW(FrameAtFirstGoodFix({}, 10.0, "empty"), InputError);
}

}  // namespace
}  // namespace reckon
