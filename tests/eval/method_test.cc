// The one method dispatch and the choices named by a word: every name parses back to its value, an unknown name is
// refused without touching the value, and RunMethod runs the method it names.
#include "eval/method.h"

#include <gtest/gtest.h>

#include "baselines/dcdr.h"
#include "baselines/dead_reckoning.h"
#include "baselines/gps_alone.h"
#include "eval/compare.h"
#include "eval/run.h"

namespace reckon {
namespace {

TEST(Method, EveryNameParsesBackAndAnUnknownOneIsRefused) {
  for (Method m : AllMethods()) {
    Method parsed = m == Method::kGps ? Method::kDr : Method::kGps;
    ASSERT_TRUE(ParseMethod(ToString(m), &parsed)) << ToString(m);
    EXPECT_EQ(parsed, m);
  }
  EXPECT_EQ(ToString(Method::kSmoother), "smoother");
  Method untouched = Method::kDcdr;
  EXPECT_FALSE(ParseMethod("Smoother", &untouched));  // Names are case-sensitive, as on the command line.
  EXPECT_FALSE(ParseMethod("", &untouched));
  EXPECT_EQ(untouched, Method::kDcdr);
}

TEST(Method, TheOtherChoicesParseBack) {
  for (SmootherPriorFit f : {SmootherPriorFit::kDisplacement, SmootherPriorFit::kRegression}) {
    SmootherPriorFit parsed{};
    ASSERT_TRUE(ParseSmootherPriorFit(ToString(f), &parsed));
    EXPECT_EQ(parsed, f);
  }
  for (TrackSelection t : {TrackSelection::kNone, TrackSelection::kTable, TrackSelection::kAll}) {
    TrackSelection parsed = TrackSelection::kNone;
    ASSERT_TRUE(ParseTrackSelection(ToString(t), &parsed));
    EXPECT_EQ(parsed, t);
  }
  // The track formats: tests/core/io/track_export_test.cc.
  TrackSelection tracks = TrackSelection::kAll;
  EXPECT_FALSE(ParseTrackSelection("some", &tracks));
  EXPECT_EQ(tracks, TrackSelection::kAll);
}

// A straight walk north at 1 m/s: epochs of 2 s with VeDBA 1 g and heading 0, and a fix every 60 s.
PreparedDeployment StraightWalk() {
  PreparedDeployment p;
  p.id = "walk";
  for (int k = 0; k < 90; ++k) {
    Epoch e;
    e.t_s = 2.0 * k;
    e.dt_s = 2.0;
    e.vedba_g = 1.0;
    e.heading_rad = 0.0;
    p.epochs.push_back(e);
  }
  return p;
}

std::vector<LocalFix> FixesEveryMinute() {
  std::vector<LocalFix> fixes;
  for (int k = 0; k <= 3; ++k) {
    LocalFix f;
    f.t_s = 60.0 * k;
    f.east_m = 0.5 * k;  // A little drift for DCDR to correct.
    f.north_m = 60.0 * k;
    f.h_acc_m = 5.0;
    fixes.push_back(f);
  }
  return fixes;
}

void ExpectSameTrack(const Track& a, const Track& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].t_s, b.points[i].t_s);
    EXPECT_EQ(a.points[i].east_m, b.points[i].east_m);
    EXPECT_EQ(a.points[i].north_m, b.points[i].north_m);
  }
}

TEST(Method, RunMethodRunsTheMethodItNames) {
  const PreparedDeployment p = StraightWalk();
  const std::vector<LocalFix> fixes = FixesEveryMinute();
  SpeedModel model;
  model.m_mps_per_g = 1.0;
  const SmootherOptions options;
  ExpectSameTrack(RunMethod(Method::kGps, p, fixes, &model, options, nullptr), GpsAlone(fixes));
  ExpectSameTrack(RunMethod(Method::kDr, p, fixes, &model, options, nullptr),
                  DeadReckon(p.epochs, model, fixes.front()));
  ExpectSameTrack(RunMethod(Method::kDcdr, p, fixes, &model, options, nullptr),
                  Dcdr(p.epochs, model, fixes, nullptr, p.id));
  SmootherResult smoothed;
  const Track track = RunMethod(Method::kSmoother, p, fixes, &model, options, &smoothed);
  ExpectSameTrack(track, Smooth(p.epochs, fixes, options, &model).track);
  EXPECT_TRUE(smoothed.track.points.empty());  // Moved into the returned track, not copied.
  EXPECT_FALSE(smoothed.fixes.empty());
  EXPECT_FALSE(track.points.empty());
}

}  // namespace
}  // namespace reckon
