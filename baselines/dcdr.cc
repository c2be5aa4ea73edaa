// DCDR: the Appendix's linear drift correction of dead reckoning between consecutive GPS fixes.
#include "baselines/dcdr.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "baselines/gps_alone.h"
#include "core/error.h"
#include "core/pages.h"
#include "core/time.h"
#include "core/track.h"

namespace reckon {
namespace {

// DR boundaries this close to a fix time are the fix's own point (avoids near-duplicate times in the track).
constexpr double kMergeSlack_s = 1e-9;

}  // namespace

std::string DcdrSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "DCDR: " << fixes << " fixes, " << segments << " segments";
  if (corrected) {
    os << ", correction |c| mean " << mean_correction_m << " m, max " << max_correction_m << " m, drift "
       << drift_rate_mps << " m/s";
  } else {
    os << ", uncorrected";
  }
  os << ", " << points << " points";
  for (const std::string& n : notes) os << "; " << n;
  return os.str();
}

namespace {

// The summary's notes on the tail after the last fix, gaps, fixes past the epochs and epochs held over.
void AddNotes(const std::vector<LocalFix>& fixes, double last_dr_t_s, DcdrSummary* s) {
  if (last_dr_t_s > fixes.back().t_s) {
    s->uncorrected_tail_s = last_dr_t_s - fixes.back().t_s;
    std::ostringstream os;
    os << "dead reckoning continues uncorrected for " << s->uncorrected_tail_s << " s after the last fix";
    s->notes.push_back(os.str());
  }
  if (s->dead_reckoning.gaps > 0) {
    std::ostringstream os;
    os << s->dead_reckoning.gaps << " gaps without epochs (" << s->dead_reckoning.gap_s
       << " s): position held by DR, corrected linearly";
    s->notes.push_back(os.str());
  }
  const std::size_t fixes_after_epochs = static_cast<std::size_t>(std::count_if(
      fixes.begin(), fixes.end(), [&](const LocalFix& f) { return f.t_s > last_dr_t_s + kMergeSlack_s; }));
  if (fixes_after_epochs > 0) {
    s->notes.push_back(std::to_string(fixes_after_epochs) +
                       " fixes after the last epoch: joined by straight lines there (DR holds position)");
  }
  if (s->dead_reckoning.epochs_not_finite > 0) {
    s->notes.push_back(std::to_string(s->dead_reckoning.epochs_not_finite) +
                       " epochs with NaN VeDBA or heading held over");
  }
}

// Dcdr for epochs kept (const&) or given up (&&): DeadReckon's overload, chosen by the forwarding, decides whether
// their pages go back as DR passes them. The DR points the correction has passed are given back a slab at a time,
// so that a year's DR track (32 bytes per epoch, 0.5 GB) is not resident beside the corrected one; everything after
// the newest point read stays, as the next fix's interpolation starts there (InterpolateTrack with `first`).
template <typename Epochs>
Track DcdrOf(Epochs&& epochs, const SpeedModel& model, const std::vector<LocalFix>& fixes, DcdrSummary* summary,
             const std::string& deployment_id, unsigned threads) {
  const auto started = std::chrono::steady_clock::now();
  const std::string who = deployment_id.empty() ? std::string("deployment") : "deployment " + deployment_id;
  if (fixes.empty()) {
    throw InputError(who +
                     ": no GPS fix to correct dead reckoning with (DCDR needs at least one to anchor the path); "
                     "check the GPS file and the accuracy filter (max_h_acc_m)");
  }
  CheckFixes(fixes, who);
  DcdrSummary s;
  s.fixes = fixes.size();
  const Track dr = DeadReckon(std::forward<Epochs>(epochs), model, fixes.front(), &s.dead_reckoning, threads);
  const std::vector<TrackPoint>& pt = dr.points;
  const double last_dr_t_s = pt.back().t_s;
  ReleaseBehind<TrackPoint> consumed(pt.data(), 0, pt.size(), true);  // DR's points passed, given back.

  Track out;
  out.method = "dcdr";
  ReserveInHugePages(&out.points, pt.size() + fixes.size());
  PagesAhead ahead(out.points.data(), out.points.capacity() * sizeof(TrackPoint), threads > 1);
  std::size_t j = 0;  // next DR point to consider
  double sum_c = 0.0;
  double sum_dt = 0.0;
  for (std::size_t i = 0; i + 1 < fixes.size(); ++i) {
    const LocalFix& a = fixes[i];
    const LocalFix& b = fixes[i + 1];
    // pt[j - 1] is before a (the previous segment stopped short of it), so the search from there is the whole one.
    const std::size_t from = j > 0 ? j - 1 : 0;
    consumed.Passed(from);
    const TrackPoint pa = InterpolateTrack(pt, a.t_s, from);
    const TrackPoint pb = InterpolateTrack(pt, b.t_s, from);
    const double vx = a.east_m - pa.east_m;
    const double vy = a.north_m - pa.north_m;
    const double cx = b.east_m - (pb.east_m + vx);
    const double cy = b.north_m - (pb.north_m + vy);
    const double span = b.t_s - a.t_s;
    const double c_norm = std::hypot(cx, cy);
    s.max_correction_m = std::max(s.max_correction_m, c_norm);
    sum_c += c_norm;
    sum_dt += span;

    out.points.push_back(TrackPoint{a.t_s, pa.east_m + vx, pa.north_m + vy, kNaN});
    while (j < pt.size() && pt[j].t_s <= a.t_s + kMergeSlack_s) ++j;
    for (; j < pt.size() && pt[j].t_s < b.t_s - kMergeSlack_s; ++j) {
      const double f = (pt[j].t_s - a.t_s) / span;
      out.points.push_back(TrackPoint{pt[j].t_s, pt[j].east_m + vx + f * cx, pt[j].north_m + vy + f * cy, kNaN});
    }
    ahead.FilledTo(out.points.data() + out.points.size());
  }
  s.segments = fixes.size() - 1;
  s.corrected = s.segments > 0;
  if (s.corrected) {
    s.mean_correction_m = sum_c / static_cast<double>(s.segments);
    s.drift_rate_mps = sum_c / sum_dt;
  } else {
    s.notes.push_back("a single fix: dead reckoning from it, no drift correction");
  }

  // The last fix, then DR carried on uncorrected from it.
  const LocalFix& last = fixes.back();
  const std::size_t from = j > 0 ? j - 1 : 0;
  const TrackPoint pl = InterpolateTrack(pt, last.t_s, from);
  const double vx = last.east_m - pl.east_m;
  const double vy = last.north_m - pl.north_m;
  out.points.push_back(TrackPoint{last.t_s, pl.east_m + vx, pl.north_m + vy, kNaN});
  while (j < pt.size() && pt[j].t_s <= last.t_s + kMergeSlack_s) ++j;
  for (; j < pt.size(); ++j) {
    out.points.push_back(TrackPoint{pt[j].t_s, pt[j].east_m + vx, pt[j].north_m + vy, kNaN});
    ahead.FilledTo(out.points.data() + out.points.size());
    consumed.Passed(j);
  }
  AddNotes(fixes, last_dr_t_s, &s);
  s.points = out.points.size();
  s.wall_s = Seconds(started);
  if (summary != nullptr) *summary = s;
  return out;
}

}  // namespace

Track Dcdr(const std::vector<Epoch>& epochs, const SpeedModel& model, const std::vector<LocalFix>& fixes,
           DcdrSummary* summary, const std::string& deployment_id, unsigned threads) {
  return DcdrOf(epochs, model, fixes, summary, deployment_id, threads);
}

Track Dcdr(std::vector<Epoch>&& epochs, const SpeedModel& model, const std::vector<LocalFix>& fixes,
           DcdrSummary* summary, const std::string& deployment_id, unsigned threads) {
  return DcdrOf(std::move(epochs), model, fixes, summary, deployment_id, threads);
}

}  // namespace reckon
