// The smoother beside DCDR and GPS alone on hand-held phone walks (sim/hand_held_walk.h): exact fixes every 30, 60
// and 120 s, three kinds of compass error, one with speed errors as well (VeDBA wandering with the hand, stops:
// sim/hand_held_walk.h) and one with the hand's sway five times the default, the smoother with its error's shape
// fitted and refitted between passes and the shape and the speed model chosen by held-out fixes (the default),
// without the speed model's choice ("n.s."), without either choice ("n.c."), with the first fit only
// (refit_across_track_scale off) and with the configured shape. Prints, per
// case, the median 2D-RMS of each method against the walk's truth (eval/evaluator.h ScoreTrack, the common
// evaluator), the median ratio smoother / DCDR over the walks, how many walks are worse than 1.05 x DCDR, and the
// median share of the truth's seconds inside the smoother's 95 % circle (CountCoverage) and of the error over its
// sigma_m (0.83 for a calibrated round Gaussian: its median radius over its DRMS); then, on the walks with one
// fix displaced, how often the smoother rejects it and what it costs each method. Walk seeds first..first +
// N - 1; the same arguments print the same figures. Seeds 1..40 were used to choose where the smoother fits its
// error's shape and how it refits it (docs/smoother.md, "The error's shape"); 101..140 were not, and report it
// (docs/protocol.md). The fourth case was added after those choices, to measure what they do where the speed errs
// too; nothing was chosen on it. The fifth was added with the speed model's choice, whose need showed on it (walk
// seeds 1-10); the choice has no constant to tune (docs/smoother.md, "The speed model chosen by held-out fixes").
// Usage: bench_hand_held_walks [walks=40] [first_seed=101]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "baselines/dcdr.h"
#include "core/track.h"
#include "baselines/gps_alone.h"
#include "eval/evaluator.h"
#include "graph/smoother.h"
#include "sim/hand_held_walk.h"

namespace {

struct Case {
  const char* name;
  double deviation_rad, disturbances_per_s, sway_rad;
  double speed_noise_sd = 0.0, stops_per_s = 0.0;  // VeDBA's wander with the hand, and stops (none by default).
};

double Median(std::vector<double> v) { return reckon::ComputeQuartiles(v).median; }

reckon::sim::HandHeldWalk MakeWalk(const Case& c, double interval_s, int seed) {
  reckon::sim::HandHeldWalkOptions o;
  o.fix_interval_s = interval_s;
  o.max_compass_deviation_rad = c.deviation_rad;
  o.disturbances_per_s = c.disturbances_per_s;
  o.sway_rad = c.sway_rad;
  o.speed_noise_sd = c.speed_noise_sd;
  o.stops_per_s = c.stops_per_s;
  o.seed = static_cast<std::uint64_t>(seed);
  return reckon::sim::MakeHandHeldWalk(o);
}

// The smoother without the shape's choice by held-out fixes (the refitted shape), with the refit off too (the
// shape's first fit through every pass) and with the shape as configured.
reckon::SmootherOptions NoChoice() {
  reckon::SmootherOptions o;
  o.choose_shape_by_held_out_fixes = false;
  return o;
}
// The default, but for the speed model's choice by held-out fixes (m and c always fitted, as before it).
reckon::SmootherOptions NoSpeedChoice() {
  reckon::SmootherOptions o;
  o.choose_speed_by_held_out_fixes = false;
  return o;
}
reckon::SmootherOptions FirstFitOnly() {
  reckon::SmootherOptions o = NoChoice();
  o.refit_across_track_scale = false;
  return o;
}
reckon::SmootherOptions ConfiguredShape() {
  reckon::SmootherOptions o = NoChoice();
  o.estimate_across_track_scale = false;
  return o;
}

// One row per case and fix interval: every method on the walks as simulated.
void PrintShapeTable(const std::vector<Case>& cases, int walks, int first) {
  std::printf("%-38s %5s %6s %6s %8s %9s %9s %10s %6s %10s %9s %11s %11s %7s %9s %9s %8s %8s\n", "compass error",
              "fix_s", "GPS", "DCDR", "smoother", "no choice", "first fit", "configured", "ratio", "ratio n.s.",
              "ratio n.c.", "ratio first", "ratio conf.", ">1.05x", "n.s.>1.05", "n.c.>1.05", "95% cov.", "err/DRMS");
  for (const Case& c : cases) {
    for (double interval_s : {30.0, 60.0, 120.0}) {
      std::vector<double> gps, dcdr, fitted, no_choice, first_fit, configured, coverage;
      std::vector<double> ratio, ratio_no_speed, ratio_no_choice, ratio_first, ratio_configured;
      std::vector<double> error_per_drms;  // Per walk, the median over its seconds of the error over sigma_m.
      for (int seed = first; seed < first + walks; ++seed) {
        const reckon::sim::HandHeldWalk w = MakeWalk(c, interval_s, seed);
        const double t0 = w.fixes.front().t_s, t1 = w.fixes.back().t_s;
        const auto rms = [&](const reckon::Track& track) { return reckon::ScoreTrack(track, w.truth, t0, t1).rms_m; };
        reckon::DcdrSummary summary;
        gps.push_back(rms(reckon::GpsAlone(w.fixes)));
        dcdr.push_back(rms(reckon::Dcdr(w.epochs, w.given, w.fixes, &summary)));
        const reckon::Track smoothed = reckon::Smooth(w.epochs, w.fixes, reckon::SmootherOptions{}, &w.given).track;
        fitted.push_back(rms(smoothed));
        ratio_no_speed.push_back(rms(reckon::Smooth(w.epochs, w.fixes, NoSpeedChoice(), &w.given).track) /
                                 dcdr.back());
        no_choice.push_back(rms(reckon::Smooth(w.epochs, w.fixes, NoChoice(), &w.given).track));
        first_fit.push_back(rms(reckon::Smooth(w.epochs, w.fixes, FirstFitOnly(), &w.given).track));
        configured.push_back(rms(reckon::Smooth(w.epochs, w.fixes, ConfiguredShape(), &w.given).track));
        ratio.push_back(fitted.back() / dcdr.back());
        ratio_no_choice.push_back(no_choice.back() / dcdr.back());
        ratio_first.push_back(first_fit.back() / dcdr.back());
        ratio_configured.push_back(configured.back() / dcdr.back());
        reckon::Coverage cover;
        reckon::CountCoverage(smoothed, w.truth, t0, t1, &cover);
        coverage.push_back(static_cast<double>(cover.in_95) / static_cast<double>(cover.seconds));
        std::vector<double> z;
        for (const reckon::TrackPoint& q : w.truth) {
          if (q.t_s < t0 || q.t_s > t1) continue;
          const reckon::TrackPoint p = reckon::InterpolateTrack(smoothed.points, q.t_s);
          z.push_back(std::hypot(p.east_m - q.east_m, p.north_m - q.north_m) / p.sigma_m);
        }
        error_per_drms.push_back(Median(z));
      }
      const auto worse_than_dcdr = [](const std::vector<double>& r) {
        return static_cast<long>(std::count_if(r.begin(), r.end(), [](double x) { return x > 1.05; }));
      };
      std::printf("%-38s %5.0f %6.2f %6.2f %8.2f %9.2f %9.2f %10.2f %6.2f %10.2f %10.2f %11.2f %11.2f %4ld/%d "
                  "%6ld/%d %6ld/%d %8.3f %8.2f\n",
                  c.name, interval_s, Median(gps), Median(dcdr), Median(fitted), Median(no_choice), Median(first_fit),
                  Median(configured), Median(ratio), Median(ratio_no_speed), Median(ratio_no_choice),
                  Median(ratio_first), Median(ratio_configured), worse_than_dcdr(ratio), walks,
                  worse_than_dcdr(ratio_no_speed), walks, worse_than_dcdr(ratio_no_choice), walks, Median(coverage),
                  Median(error_per_drms));
    }
  }
}

// The first case's walks (of at least 5 fixes, the fewest the outlier test judges) with the middle fix displaced
// by 20 or 100 m in a direction that turns with the seed: how often the smoother rejects it (refitted shape and
// first fit only) and the median 2D-RMS of the smoother, its first fit and DCDR, against the truth.
void PrintOutlierTable(const Case& c, int walks, int first) {
  std::printf("\none fix in the middle displaced (%s)\n%5s %8s %6s %10s %15s %8s %9s %6s\n", c.name, "fix_s",
              "offset_m", "walks", "rejected", "rejected first", "smoother", "first fit", "DCDR");
  for (double interval_s : {30.0, 60.0, 120.0}) {
    for (double offset_m : {20.0, 100.0}) {
      std::vector<double> smoothed, first_fit, dcdr;
      int rejected = 0, rejected_first = 0;
      for (int seed = first; seed < first + walks; ++seed) {
        const reckon::sim::HandHeldWalk w = MakeWalk(c, interval_s, seed);
        if (w.fixes.size() < 5) continue;
        std::vector<reckon::LocalFix> fixes = w.fixes;
        const std::size_t k = fixes.size() / 2;
        const double direction_rad = 2.399 * seed;  // The golden angle: directions spread evenly over the seeds.
        fixes[k].east_m += offset_m * std::sin(direction_rad);
        fixes[k].north_m += offset_m * std::cos(direction_rad);
        const double t0 = w.fixes.front().t_s, t1 = w.fixes.back().t_s;
        const auto rms = [&](const reckon::Track& track) { return reckon::ScoreTrack(track, w.truth, t0, t1).rms_m; };
        const reckon::SmootherResult r = reckon::Smooth(w.epochs, fixes, reckon::SmootherOptions{}, &w.given);
        const reckon::SmootherResult r1 = reckon::Smooth(w.epochs, fixes, FirstFitOnly(), &w.given);
        reckon::DcdrSummary summary;
        smoothed.push_back(rms(r.track));
        first_fit.push_back(rms(r1.track));
        dcdr.push_back(rms(reckon::Dcdr(w.epochs, w.given, fixes, &summary)));
        rejected += r.fixes[k].rejected ? 1 : 0;
        rejected_first += r1.fixes[k].rejected ? 1 : 0;
      }
      if (smoothed.empty()) continue;
      std::printf("%5.0f %8.0f %6zu %10d %15d %8.2f %9.2f %6.2f\n", interval_s, offset_m, smoothed.size(), rejected,
                  rejected_first, Median(smoothed), Median(first_fit), Median(dcdr));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int walks = argc > 1 ? std::atoi(argv[1]) : 40;
  const int first = argc > 2 ? std::atoi(argv[2]) : 101;
  if (walks < 1 || first < 1) {
    std::fprintf(stderr, "usage: bench_hand_held_walks [walks=40] [first_seed=101]\n");
    return 2;
  }
  const std::vector<Case> cases = {{"deviation, offset, sway", 0.25, 0.0, 0.1},
                                   {"+ magnetic disturbances (1 per 2 min)", 0.25, 1.0 / 120.0, 0.1},
                                   {"sway only", 0.0, 0.0, 0.1},
                                   {"deviation etc. + VeDBA wander, stops", 0.25, 0.0, 0.1, 0.2, 1.0 / 180.0},
                                   {"deviation, offset, sway 0.5 rad", 0.25, 0.0, 0.5}};
  std::printf("hand-held walks (sim/hand_held_walk.h), seeds %d..%d; median 2D-RMS against the truth, metres\n", first,
              first + walks - 1);
  PrintShapeTable(cases, walks, first);
  PrintOutlierTable(cases[0], walks, first);
  return 0;
}
