// What the smoother's tests share (tests/graph/smoother_test.cc, smoother_noise_test.cc, smoother_shape_test.cc and
// smoother_speed_choice_test.cc): the white-noise options the synthetic trials are drawn to, errors against the
// known truth, coverage of the 2·sigma_m circle, a small trial with everything the collapsing must handle, and
// hand-held walks scored against their truth.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "baselines/dcdr.h"
#include "eval/evaluator.h"
#include "graph/smoother.h"
#include "sim/hand_held_walk.h"
#include "sim/synthetic.h"

namespace reckon::smoother_test {

using sim::MakeTrial;
using sim::SyntheticOptions;
using sim::SyntheticTrial;


// The synthetic trials draw white speed and heading noise (sim/synthetic.h): the smoother is told so.
inline SmootherOptions White() {
  SmootherOptions o;
  o.speed_error_correlation_s = 0.0;
  o.heading_error_correlation_s = 0.0;
  return o;
}

// 2D-RMS of a track against the truth at epoch boundaries between the first and last fix, metres: the common
// evaluator's (eval/evaluator.h ScoreTrack, the track interpolated in time at the truth's times).
inline double Rms(const Track& track, const SyntheticTrial& trial) {
  return ScoreTrack(track, trial.truth, trial.fixes.front().t_s, trial.fixes.back().t_s).rms_m;
}

// Truth points (at epoch boundaries, between the first and last fix) inside the circle of radius 2·sigma_m, and
// all of them with a finite sigma_m: the common evaluator's coverage (eval/evaluator.h CountCoverage).
inline void CountCoverage(const SmootherResult& r, const SyntheticTrial& trial, std::size_t* inside, std::size_t* total) {
  Coverage c;
  reckon::CountCoverage(r.track, trial.truth, trial.fixes.front().t_s, trial.fixes.back().t_s, &c);
  *inside += c.in_2drms;
  *total += c.seconds;
}

// A trial with everything the collapsing must handle: fixes inside epochs, stationary bouts, a sensor gap, module
// speed and course at the fixes, and one outlier.
inline SyntheticTrial RichSmallTrial() {
  SyntheticOptions so;
  so.epochs = 420;
  so.fix_interval_s = 97.3;
  so.stationary_probability = 0.01;
  so.speed_and_course = true;
  so.seed = 7;
  SyntheticTrial trial = MakeTrial(so);
  trial.epochs.erase(trial.epochs.begin() + 200, trial.epochs.begin() + 203);  // A 6 s gap.
  trial.fixes[4].east_m += 180.0;
  return trial;
}

// 2D-RMS of a track against a walk's truth between its first and last fix (the common evaluator), metres.
inline double WalkRms(const Track& track, const sim::HandHeldWalk& w) {
  return ScoreTrack(track, w.truth, w.fixes.front().t_s, w.fixes.back().t_s).rms_m;
}

// Hand-held walk `seed` (sim/hand_held_walk.h, the errors of `wo`: by default the walk's own) with a fix every
// interval_s, and DCDR's 2D-RMS on it given the walk's speed model, metres.
struct ScoredWalk {
  sim::HandHeldWalk walk;
  double dcdr_rms_m = 0.0;
};
inline ScoredWalk MakeScoredWalk(std::uint64_t seed, double interval_s, sim::HandHeldWalkOptions wo = {}) {
  wo.fix_interval_s = interval_s;
  wo.seed = seed;
  ScoredWalk out{sim::MakeHandHeldWalk(wo)};
  const sim::HandHeldWalk& w = out.walk;
  DcdrSummary dcdr_summary;
  out.dcdr_rms_m = WalkRms(Dcdr(w.epochs, w.given, w.fixes, &dcdr_summary), w);
  return out;
}

}  // namespace reckon::smoother_test
