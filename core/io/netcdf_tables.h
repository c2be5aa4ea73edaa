// What reckon's epochs and tracks look like in netCDF: the variables, their units and CF attributes
// (docs/formats.md, "netCDF"). The CSV layouts are in apps/cmd_epochs.cc and eval/run.cc.
#pragma once

#include <string>
#include <vector>

#include "core/io/netcdf_io.h"
#include "core/local_frame.h"
#include "core/types.h"

namespace reckon {

/// The calibrated epochs (`reckon epochs --format netcdf`): time, dt_s, vedba_g, heading_deg, stationary,
/// gps_speed_mps. The table refers to `epochs`, which must outlive it.
NetcdfTable EpochsTable(const std::vector<Epoch>& epochs, const std::string& deployment_id);

/// On-collar epochs as ReadCollarEpochsNetcdf reads them (docs/formats.md, "On-collar epochs in netCDF"): time,
/// vedba_g, acc_x_g, acc_y_g, acc_z_g, mag_x, mag_y, mag_z. The table refers to `epochs`.
NetcdfTable CollarEpochsTable(const std::vector<CollarEpoch>& epochs, const std::string& deployment_id);

/// A track (`reckon run --format netcdf`) as a CF trajectory: time, lat, lon, east_m, north_m, sigma_m and the 1-σ
/// ellipse (sigma_major_m, sigma_minor_m, ellipse_azimuth_deg; NaN where the method has none), with the local
/// frame's origin as attributes. The table refers to `track` and `frame`, which must outlive it.
NetcdfTable TrackTable(const Track& track, const LocalFrame& frame, const std::string& deployment_id);

}  // namespace reckon
