#include "core/io/netcdf_tables.h"

#include <memory>

#include "core/ellipse.h"
#include "core/io/output.h"
#include "core/version.h"

namespace reckon {
namespace {

const char kTimeUnits[] = "seconds since 1970-01-01 00:00:00";

NetcdfColumn TimeColumn(const std::string& long_name, std::function<double(std::size_t)> value) {
  return {"time",
          false,
          {{"standard_name", "time"}, {"long_name", long_name}, {"units", kTimeUnits}, {"calendar", "standard"},
           {"axis", "T"}},
          std::move(value)};
}

NetcdfAttributes GlobalAttributes(const std::string& title, const std::string& deployment_id) {
  return {{"Conventions", "CF-1.8"},
          {"title", title},
          {"source", std::string("reckon ") + kVersion},
          {"deployment_id", deployment_id},
          {"references", "docs/formats.md of reckon (netCDF)"}};
}

// Latitude and longitude of the track's points, computed a block at a time and shared by the two columns, so that
// each point is converted once and the whole track is never held twice.
class GeodeticCache {
 public:
  GeodeticCache(const Track& track, const LocalFrame& frame) : track_(track), frame_(frame) {}
  double Lat(std::size_t i) { return Fill(i).lat[i - begin_]; }
  double Lon(std::size_t i) { return Fill(i).lon[i - begin_]; }

 private:
  struct Block {
    std::vector<double> lat, lon;
  };
  const Block& Fill(std::size_t i) {
    if (i >= begin_ && i < begin_ + block_.lat.size()) return block_;
    constexpr std::size_t kRows = std::size_t{1} << 16;
    begin_ = i;
    const std::size_t n = std::min(kRows, track_.points.size() - i);
    block_.lat.resize(n);
    block_.lon.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const TrackPoint& p = track_.points[i + k];
      frame_.Reverse(p.east_m, p.north_m, &block_.lat[k], &block_.lon[k]);
    }
    return block_;
  }
  const Track& track_;
  const LocalFrame& frame_;
  std::size_t begin_ = 0;
  Block block_;
};

}  // namespace

NetcdfTable EpochsTable(const std::vector<Epoch>& e, const std::string& deployment_id) {
  NetcdfTable t;
  t.rows = e.size();
  t.attributes = GlobalAttributes("reckon calibrated epochs", deployment_id);
  t.columns.push_back(TimeColumn("start of the epoch window", [&e](std::size_t i) { return e[i].t_s; }));
  t.columns.push_back({"dt_s", false, {{"long_name", "length of the epoch window"}, {"units", "s"}},
                       [&e](std::size_t i) { return e[i].dt_s; }});
  // UDUNITS reads "g" as gram; standard gravity is spelled out.
  t.columns.push_back({"vedba_g",
                       false,
                       {{"long_name", "vectorial dynamic body acceleration (VeDBA) over the window, in g"},
                        {"units", "9.80665 m s-2"}},
                       [&e](std::size_t i) { return e[i].vedba_g; }});
  t.columns.push_back({"heading_deg",
                       false,
                       {{"long_name", "tilt-compensated magnetic heading, clockwise from magnetic north"},
                        {"units", "degree"}},
                       [&e](std::size_t i) { return e[i].heading_rad * 180.0 / kPi; }});
  t.columns.push_back({"stationary",
                       true,
                       {{"long_name", "VeDBA below the stationary threshold"}, {"flag_meanings", "moving stationary"}},
                       [&e](std::size_t i) { return e[i].stationary ? 1.0 : 0.0; }});
  t.columns.push_back({"gps_speed_mps",
                       false,
                       {{"long_name", "mean GPS speed over the window where GPS covers it"}, {"units", "m s-1"}},
                       [&e](std::size_t i) { return e[i].gps_speed_mps; }});
  return t;
}

NetcdfTable CollarEpochsTable(const std::vector<CollarEpoch>& e, const std::string& deployment_id) {
  NetcdfTable t;
  t.rows = e.size();
  t.attributes = GlobalAttributes("on-collar 2 s epochs", deployment_id);
  t.columns.push_back(TimeColumn("start of the epoch window", [&e](std::size_t i) { return e[i].t_s; }));
  t.columns.push_back({"vedba_g", false, {{"long_name", "VeDBA over the window, in g"}, {"units", "9.80665 m s-2"}},
                       [&e](std::size_t i) { return e[i].vedba_g; }});
  // The mean acceleration (g) and the raw field (sensor units), each along the collar's x, y, z.
  const char* const axes[] = {"x", "y", "z"};
  for (const bool acc : {true, false}) {
    for (int k = 0; k < 3; ++k) {
      NetcdfAttributes attributes = {
          {"long_name", std::string(acc ? "mean acceleration" : "mean raw magnetic field (sensor units)") +
                            " along collar " + axes[k]}};
      if (acc) attributes.push_back({"units", "9.80665 m s-2"});
      t.columns.push_back({std::string(acc ? "acc_" : "mag_") + axes[k] + (acc ? "_g" : ""), false, attributes,
                           [&e, acc, k](std::size_t i) {
                             const Vec3f& v = acc ? e[i].mean_acc_g : e[i].mean_mag;
                             return static_cast<double>(k == 0 ? v.x : k == 1 ? v.y : v.z);
                           }});
    }
  }
  return t;
}

NetcdfTable TrackTable(const Track& track, const LocalFrame& frame, const std::string& deployment_id) {
  NetcdfTable t;
  t.rows = track.points.size();
  t.trajectory_id = deployment_id;
  t.attributes = GlobalAttributes("reckon track (" + track.method + ")", deployment_id);
  t.attributes.push_back({"featureType", "trajectory"});
  t.attributes.push_back({"method", track.method});
  t.attributes.push_back({"local_frame_origin_lat_deg", FixedText(frame.lat0_deg(), 8)});
  t.attributes.push_back({"local_frame_origin_lon_deg", FixedText(frame.lon0_deg(), 8)});
  const std::vector<TrackPoint>& p = track.points;
  auto cache = std::make_shared<GeodeticCache>(track, frame);
  t.columns.push_back(TimeColumn("time of the position", [&p](std::size_t i) { return p[i].t_s; }));
  t.columns.push_back({"lat",
                       false,
                       {{"standard_name", "latitude"}, {"long_name", "latitude (WGS84)"}, {"units", "degrees_north"},
                        {"axis", "Y"}},
                       [cache](std::size_t i) { return cache->Lat(i); }});
  t.columns.push_back({"lon",
                       false,
                       {{"standard_name", "longitude"}, {"long_name", "longitude (WGS84)"}, {"units", "degrees_east"},
                        {"axis", "X"}},
                       [cache](std::size_t i) { return cache->Lon(i); }});
  const NetcdfAttributes coords = {{"coordinates", "time lat lon"}};
  auto with = [&coords](NetcdfAttributes a) {
    a.insert(a.end(), coords.begin(), coords.end());
    return a;
  };
  t.columns.push_back({"east_m", false,
                       with({{"long_name", "metres east of the local frame's origin"}, {"units", "m"}}),
                       [&p](std::size_t i) { return p[i].east_m; }});
  t.columns.push_back({"north_m", false,
                       with({{"long_name", "metres north of the local frame's origin"}, {"units", "m"}}),
                       [&p](std::size_t i) { return p[i].north_m; }});
  t.columns.push_back({"sigma_m", false,
                       with({{"long_name", "1-sigma horizontal uncertainty (DRMS) where the method gives it"},
                             {"units", "m"}}),
                       [&p](std::size_t i) { return p[i].sigma_m; }});
  // The 1-σ ellipse, NaN (the fill value) throughout for a method without one: the file's layout is the same
  // whatever the method.
  const struct {
    const char* name;
    const char* long_name;
    const char* units;
    double ErrorEllipse::*member;
  } ellipse_columns[] = {
      {"sigma_major_m", "semi-major axis of the 1-sigma horizontal error ellipse where the method gives it", "m",
       &ErrorEllipse::major_m},
      {"sigma_minor_m", "semi-minor axis of the 1-sigma horizontal error ellipse where the method gives it", "m",
       &ErrorEllipse::minor_m},
      {"ellipse_azimuth_deg", "direction of the error ellipse's major axis, clockwise from true north, in [0, 180)",
       "degree", &ErrorEllipse::azimuth_deg},
  };
  for (const auto& c : ellipse_columns) {
    t.columns.push_back({c.name, false, with({{"long_name", c.long_name}, {"units", c.units}}),
                         [&track, member = c.member](std::size_t i) { return PointEllipse(track, i).*member; }});
  }
  return t;
}

}  // namespace reckon
