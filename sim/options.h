// What `reckon simulate` simulates: the site (Earth's field, origin), the study design, the collar's faults and
// the GPS schedule. Every default and its source is in docs/simulator.md.
#pragma once

#include <cstdint>
#include <string>

namespace reckon::sim {

struct SimulationOptions {
  std::uint64_t seed = 1;  ///< Seed of every random choice; the same seed gives the same bytes.

  // Site: the paper's dogs were exercised around Hatfield, UK.
  double origin_lat_deg = 51.76;    ///< Centre of the routes, degrees WGS84.
  double origin_lon_deg = -0.24;    ///< Degrees WGS84.
  double declination_deg = -1.0;    ///< Magnetic declination, degrees east of true north (UK, 2020s: about −1°).
  double inclination_deg = 66.0;    ///< Magnetic inclination (dip), degrees below horizontal (UK: about 66°).
  double field_ut = 49.0;           ///< Total field strength, µT (UK: about 49 µT).
  double start_unix_s = 1700038800; ///< Start of the first trial: 2023-11-15 09:00:00 UTC.

  // Study design (paper, Methods: nine dogs, three to eight trials each, trials of free exercise).
  int individuals = 9;            ///< Individuals in a study, ≥ 1.
  int min_trials = 3;             ///< Fewest trials per individual, ≥ 1.
  int max_trials = 8;             ///< Most trials per individual, ≥ min_trials.
  double min_trial_min = 20.0;    ///< Shortest trial, minutes.
  double max_trial_min = 60.0;    ///< Longest trial, minutes (each trial's length is uniform in between).

  // Collar faults and test options.
  double collar_turn_deg = 0.0;    ///< A sudden rotation of the collar around the neck halfway through each trial, °.
  double outlier_fraction = 0.0;   ///< Fraction of GPS fixes replaced by gross outliers (tests of robustness), [0, 1].
  double outlier_min_m = 50.0;     ///< Outlier displacement range, metres.
  double outlier_max_m = 500.0;
  bool multipath = true;           ///< Multipath episodes (displaced fixes with partly inflated accuracy estimates).
  bool outages = true;             ///< GPS outages (no fix for seconds to a minute).

  // Long deployments: on-collar 2 s epoch summaries plus a fix schedule instead of raw streams.
  double long_days = 0.0;          ///< > 0: simulate deployments of this many days instead of trials.
  double fixes_per_hour = 12.0;    ///< Fix schedule of a long deployment, fixes per hour (regular from the start).
  int walks_per_day = 2;           ///< Exercise walks per day in a long deployment (the rest is mostly rest).

  /// False with a message naming the first offending field when an option is out of range.
  bool IsValid(std::string* error) const;
};

}  // namespace reckon::sim
