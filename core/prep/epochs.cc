// Streaming epoch computation: one pass over the accelerometer and magnetometer columns with two cursors each.
#include "core/prep/epochs.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

#include <Eigen/Core>

#include "core/error.h"
#include "core/io/time_parse.h"
#include "core/io/csv.h"
#include "core/pages.h"
#include "core/parallel.h"
#include "core/prep/gps_prep.h"
#include "core/prep/heading.h"

namespace reckon {
namespace {

// The collar's epoch spacing may differ from options.epoch_s by this fraction (clock rounding) before it is an
// error.
constexpr double kCollarSpacingRelTolerance = 0.01;

// Samples [begin, end) of a series that fall in [start, end_t), found by advancing monotone cursors.
struct Cursor {
  std::size_t begin = 0;
  std::size_t end = 0;
  void Advance(const std::vector<double>& t, double start, double end_t) {
    while (begin < t.size() && t[begin] < start) ++begin;
    if (end < begin) end = begin;
    while (end < t.size() && t[end] < end_t) ++end;
  }
  std::size_t count() const { return end - begin; }
};

// Whether the samples [begin, end) cover [start, end_t) densely enough and without a gap.
bool Covered(const std::vector<double>& t, const Cursor& c, double start, double end_t, double expected,
             const EpochOptions& options) {
  if (c.count() == 0 || static_cast<double>(c.count()) < options.min_coverage * expected) return false;
  double longest = std::max(t[c.begin] - start, end_t - t[c.end - 1]);
  for (std::size_t i = c.begin + 1; i < c.end; ++i) longest = std::max(longest, t[i] - t[i - 1]);
  return longest <= options.gap_s;
}

Eigen::Vector3d Mean(const Vec3Series& s, const Cursor& c) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = c.begin; i < c.end; ++i) sum += Eigen::Vector3d(s.x[i], s.y[i], s.z[i]);
  return sum / static_cast<double>(c.count());
}

// VeDBA with the window mean removed per axis (paper, Methods); two passes over the window for accuracy.
double Vedba(const Vec3Series& s, const Cursor& c, const Eigen::Vector3d& mean) {
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (std::size_t i = c.begin; i < c.end; ++i) {
    sum_sq += (Eigen::Vector3d(s.x[i], s.y[i], s.z[i]) - mean).cwiseAbs2();
  }
  return std::sqrt(sum_sq.sum() / static_cast<double>(c.count()));
}

void CheckOptions(const EpochOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("epoch options: " + error);
}

}  // namespace

bool EpochOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(epoch_s > 0.0)) return fail("epoch_s must be > 0 s");
  if (!(stationary_vedba_g >= 0.0)) return fail("stationary_vedba_g must be >= 0 g");
  if (!(gap_s > 0.0)) return fail("gap_s must be > 0 s");
  if (!(min_coverage > 0.0 && min_coverage <= 1.0)) return fail("min_coverage must be in (0, 1]");
  return true;
}

std::vector<Epoch> ComputeEpochs(const Vec3Series& accel_g, const Vec3Series& mag_raw, const MagCalibration& cal,
                                 const EpochOptions& options, EpochSummary* summary) {
  CheckOptions(options);
  assert(accel_g.x.size() == accel_g.size() && accel_g.y.size() == accel_g.size() &&
         accel_g.z.size() == accel_g.size());
  assert(mag_raw.x.size() == mag_raw.size() && mag_raw.y.size() == mag_raw.size() &&
         mag_raw.z.size() == mag_raw.size());
  EpochSummary local;
  std::vector<Epoch> epochs;
  if (accel_g.empty()) {
    if (summary != nullptr) *summary = local;
    return epochs;
  }
  local.accel_rate_hz = DetectRateHz(accel_g.t_s);
  local.accel_coverage = MeasureCoverage(accel_g.t_s, options.gap_s);
  const bool have_mag = !mag_raw.empty();
  if (have_mag) {
    local.mag_rate_hz = DetectRateHz(mag_raw.t_s);
    local.mag_coverage = MeasureCoverage(mag_raw.t_s, options.gap_s);
  }
  // A single sample has no rate: it then needs only itself to cover its window.
  const double accel_expected = std::isfinite(local.accel_rate_hz) ? options.epoch_s * local.accel_rate_hz : 1.0;
  const double mag_expected = std::isfinite(local.mag_rate_hz) ? options.epoch_s * local.mag_rate_hz : 1.0;

  const std::vector<double>& ta = accel_g.t_s;
  const double t0 = std::floor(ta.front());
  const auto window_of = [&](double t) {
    auto k = static_cast<long long>(std::floor((t - t0) / options.epoch_s));
    while (t0 + static_cast<double>(k + 1) * options.epoch_s <= t) ++k;  // rounding at a window edge
    while (k > 0 && t0 + static_cast<double>(k) * options.epoch_s > t) --k;
    return k;
  };
  const long long last_window = window_of(ta.back());
  // Every epoch holds at least one sample, so the sample count bounds the epochs; the time span does not (one far
  // stamp would make it astronomically large).
  epochs.reserve(std::min(static_cast<std::size_t>(last_window + 1), ta.size()));

  Cursor ca, cm;
  long long k = 0;
  while (k <= last_window) {
    const double start = t0 + static_cast<double>(k) * options.epoch_s;
    const double end = t0 + static_cast<double>(k + 1) * options.epoch_s;
    ca.Advance(ta, start, end);
    if (ca.count() == 0) {  // inside a gap: jump to the window of the next sample
      const long long next = window_of(ta[ca.begin]);
      local.windows_skipped += static_cast<std::size_t>(std::max(1LL, next - k));
      k = std::max(k + 1, next);
      continue;
    }
    if (have_mag) cm.Advance(mag_raw.t_s, start, end);
    const bool accel_covered = Covered(ta, ca, start, end, accel_expected, options);
    if (!accel_covered || (have_mag && !Covered(mag_raw.t_s, cm, start, end, mag_expected, options))) {
      ++(accel_covered ? local.windows_short_mag : local.windows_short_accel);
      ++local.windows_skipped;
      ++k;
      continue;
    }
    Epoch epoch;
    epoch.t_s = start;
    epoch.dt_s = options.epoch_s;
    const Eigen::Vector3d mean_acc = Mean(accel_g, ca);
    epoch.vedba_g = Vedba(accel_g, ca, mean_acc);
    epoch.stationary = epoch.vedba_g < options.stationary_vedba_g;
    epoch.heading_rad =
        have_mag ? StoredHeading(TiltCompensatedHeading(mean_acc, cal.Apply(Mean(mag_raw, cm)))) : kNaNf;
    if (std::isnan(epoch.heading_rad)) ++local.heading_undefined;
    epochs.push_back(epoch);
    ++k;
  }
  local.epochs = epochs.size();
  if (summary != nullptr) *summary = local;
  return epochs;
}

namespace {

// The median spacing of on-collar epochs must be the description's epoch_s. The intervals are taken from the
// epochs themselves: a copy of their times would be another 8 bytes per epoch at the read's peak.
void CheckCollarSpacing(const std::vector<CollarEpoch>& collar, const EpochOptions& options) {
  if (collar.size() < 2) return;
  std::vector<double> intervals_s(collar.size() - 1);
  for (std::size_t i = 1; i < collar.size(); ++i) intervals_s[i - 1] = collar[i].t_s - collar[i - 1].t_s;
  const double spacing_s = 1.0 / RateOfIntervalsHz(std::move(intervals_s));
  if (!(std::fabs(spacing_s - options.epoch_s) <= kCollarSpacingRelTolerance * options.epoch_s)) {
    std::ostringstream message;
    message << "on-collar epochs are " << spacing_s << " s apart (median) but epoch_s is " << options.epoch_s
            << " s: set epoch_s = " << spacing_s << " in the deployment description";
    throw InputError(message.str());
  }
  // Each epoch spans epoch_s from its time, so the next may not start inside it (the reader has dropped repeated
  // times already). Found here, with the row's time, rather than as an overlap deep in a method.
  for (std::size_t i = 1; i < collar.size(); ++i) {
    const double step_s = collar[i].t_s - collar[i - 1].t_s;
    if (step_s >= (1.0 - kCollarSpacingRelTolerance) * options.epoch_s) continue;
    std::ostringstream message;
    message << "on-collar epochs: the epoch at " << FormatIso8601(collar[i].t_s) << " (t = " << std::fixed
            << std::setprecision(3) << collar[i].t_s << " s, data row " << i + 1 << ") starts " << step_s
            << " s after the one before, inside its " << options.epoch_s
            << " s window: on-collar epochs may not overlap; fix or drop that row or the one before it in the "
               "epochs file";
    throw InputError(message.str());
  }
}

// One on-collar epoch calibrated, or false for a row without a finite VeDBA or time (skipped and counted).
bool CalibrateOne(const CollarEpoch& c, const MagCalibration& cal, const EpochOptions& options, Epoch* epoch) {
  if (!std::isfinite(c.vedba_g) || !std::isfinite(c.t_s)) return false;
  epoch->t_s = c.t_s;
  epoch->dt_s = options.epoch_s;
  epoch->vedba_g = c.vedba_g;
  epoch->stationary = c.vedba_g < options.stationary_vedba_g;
  epoch->heading_rad = StoredHeading(
      TiltCompensatedHeading(Eigen::Vector3d(c.mean_acc_g.x, c.mean_acc_g.y, c.mean_acc_g.z),
                             cal.Apply(Eigen::Vector3d(c.mean_mag.x, c.mean_mag.y, c.mean_mag.z))));
  return true;
}

// Calibrates every epoch of `collar`, a slab of kSlabEpochs at a time, `threads` slabs at once (each epoch on its
// own, so the epochs do not depend on the thread count); with `release` (the caller owns `collar` and frees it
// next) the pages of each slab are given back once it is calibrated, so that the on-collar and the calibrated
// epochs (40 + 32 bytes per epoch) are not both resident whole.
std::vector<Epoch> CalibrateCollar(const std::vector<CollarEpoch>& collar, const MagCalibration& cal,
                                   const EpochOptions& options, EpochSummary* summary, bool release,
                                   unsigned threads) {
  CheckOptions(options);
  CheckCollarSpacing(collar, options);
  constexpr std::size_t kSlabEpochs = std::size_t{1} << 16;
  threads = std::max(1u, threads);
  // Two slabs per thread even out their speeds; the batch's epochs wait in `slabs` for their turn to be appended.
  const std::size_t batch_slabs = threads == 1 ? 1 : 2 * static_cast<std::size_t>(threads);
  std::vector<std::vector<Epoch>> slabs(batch_slabs);
  // Reserved on this thread: a worker that grew them would keep their memory in its own heap arena after it ends.
  for (std::vector<Epoch>& slab : slabs) slab.reserve(kSlabEpochs);
  std::vector<std::size_t> skipped(batch_slabs);
  EpochSummary local;
  std::vector<Epoch> epochs;
  // In 2 MB pages where the kernel allows it: a year's 757 MB of fresh epochs otherwise takes 185,000 page faults
  // on the thread that appends (docs/performance.md, "Reading and preparing on the cores").
  ReserveInHugePages(&epochs, collar.size());
  // Appended on this thread: the pages are faulted in ahead on another (core/pages.h).
  PagesAhead ahead(epochs.data(), collar.size() * sizeof(Epoch), threads > 1);
  const std::size_t slab_count = (collar.size() + kSlabEpochs - 1) / kSlabEpochs;
  for (std::size_t first_slab = 0; first_slab < slab_count; first_slab += batch_slabs) {
    const std::size_t count = std::min(batch_slabs, slab_count - first_slab);
    ParallelFor(count, threads, nullptr, [&](std::size_t j) {
      const std::size_t lo = (first_slab + j) * kSlabEpochs;
      const std::size_t hi = std::min(collar.size(), lo + kSlabEpochs);
      std::vector<Epoch>& out = slabs[j];
      out.clear();
      skipped[j] = 0;
      for (std::size_t i = lo; i < hi; ++i) {
        Epoch epoch;
        if (CalibrateOne(collar[i], cal, options, &epoch)) {
          out.push_back(epoch);
        } else {
          ++skipped[j];
        }
      }
      if (release) ReleasePages(&collar[lo], (hi - lo) * sizeof(CollarEpoch));
    });
    for (std::size_t j = 0; j < count; ++j) {
      local.windows_skipped += skipped[j];
      for (const Epoch& e : slabs[j]) local.heading_undefined += std::isnan(e.heading_rad) ? 1 : 0;
      epochs.insert(epochs.end(), slabs[j].begin(), slabs[j].end());
    }
    ahead.FilledTo(epochs.data() + epochs.size());
  }
  // The slabs' memory may stay with the allocator when they go: given back here, it is not resident later.
  for (const std::vector<Epoch>& slab : slabs) ReleasePages(slab.data(), slab.capacity() * sizeof(Epoch));
  local.epochs = epochs.size();
  if (summary != nullptr) *summary = local;
  return epochs;
}

}  // namespace

std::vector<Epoch> EpochsFromCollar(const std::vector<CollarEpoch>& collar, const MagCalibration& cal,
                                    const EpochOptions& options, EpochSummary* summary) {
  return CalibrateCollar(collar, cal, options, summary, false, 1);
}

std::vector<Epoch> EpochsFromCollar(std::vector<CollarEpoch>&& collar, const MagCalibration& cal,
                                    const EpochOptions& options, EpochSummary* summary, unsigned threads) {
  std::vector<CollarEpoch> owned = std::move(collar);  // Freed on return, also when a check throws.
  return CalibrateCollar(owned, cal, options, summary, true, threads);
}

Vec3Series CollarEpochMeansAsSeries(const std::vector<CollarEpoch>& collar) {
  Vec3Series s;
  s.reserve(collar.size());
  for (const CollarEpoch& c : collar) s.push_back(c.t_s, c.mean_mag.x, c.mean_mag.y, c.mean_mag.z);
  return s;
}

}  // namespace reckon
