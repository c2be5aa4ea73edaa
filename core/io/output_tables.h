// The CSV layouts of reckon's large outputs, one home each: tracks (run, batch, compare) and calibrated epochs
// (epochs). Their netCDF layouts are in core/io/netcdf_tables.h.
#pragma once

#include <string>
#include <vector>

#include "core/io/output.h"
#include "core/local_frame.h"
#include "core/types.h"

namespace reckon {

/// time, t_s, lat_deg, lon_deg, east_m, north_m, sigma_m, sigma_major_m, sigma_minor_m, ellipse_azimuth_deg (the
/// point's 1-σ ellipse, core/ellipse.h: empty where the method has none, as sigma_m is); written atomically
/// (core/io/output.h), formatted on `threads` workers (the bytes do not depend on it: WriteRowsInParallel).
void WriteTrackCsv(const std::string& path, const Track& track, const LocalFrame& frame, unsigned threads = 1);

/// time, t_s, dt_s, vedba_g, heading_deg, stationary, gps_speed_mps, into `file` under its temporary name; the
/// caller commits (so that several files of one run can be written in full before any is renamed into place).
/// with_depth_rate (a diving animal's deployment declares a depth column): a last column depth_rate_mps (m/s,
/// positive descending; empty where an epoch has none). Without it the columns are as they always were. Formatted
/// on `threads` workers, as WriteTrackCsv.
void WriteEpochsCsv(const std::vector<Epoch>& epochs, AtomicFile* file, bool with_depth_rate = false,
                    unsigned threads = 1);

}  // namespace reckon
