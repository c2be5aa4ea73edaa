// Internal to sim/: the file writers shared by trials and long deployments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/local_frame.h"
#include "core/types.h"
#include "sim/individual.h"
#include "sim/options.h"
#include "sim/random.h"
#include "sim/simulate.h"

namespace reckon::sim {

/// gps.csv in reckon's layout; adds the bytes written to *bytes.
void WriteGpsCsv(const std::vector<GpsFix>& gps, const std::string& path, std::uint64_t* bytes);
/// truth.csv (1 Hz for trials) with lat/lon through `frame`.
void WriteTruthCsv(const std::vector<TruthSample>& truth, const LocalFrame& frame, const std::string& path,
                   std::uint64_t* bytes);
/// time,x,y,z with fixed decimals (or integers); returns the bytes written.
std::uint64_t WriteVec3(const Vec3Series& s, int time_decimals, int value_decimals, const std::string& path,
                        bool ints);
/// deployment.toml text: raw streams (accel/mag) or epochs, with or without truth.
std::string DeploymentToml(const std::string& id, const std::string& individual, const std::string& trial, bool raw,
                           bool truth, const std::string& comment);
/// The 3-minute calibration recording ending at end_s (sensor frame, counts).
Vec3Series SimulateMagCalibration(const SimulationOptions& options, const Individual& individual, double end_s,
                                  Rng* rng);
/// One magnetometer reading (sensor frame, counts) for the true field in the collar frame, µT.
Eigen::Vector3d MagCounts(const Individual& individual, const Eigen::Vector3d& field_collar_ut, Rng* rng);

}  // namespace reckon::sim
