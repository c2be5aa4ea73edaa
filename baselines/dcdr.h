// DCDR: dead reckoning with the linear drift correction of the paper's Appendix (after Symington and Trigoni
// 2012), kept exactly as published apart from the misprinted correction vector (docs/evaluation.md, "The baselines").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "baselines/dead_reckoning.h"
#include "core/types.h"

namespace reckon {

/// What one DCDR run did.
struct DcdrSummary {
  std::size_t fixes = 0;             ///< Fixes used (all that were given).
  std::size_t segments = 0;          ///< Corrected segments between consecutive fixes (fixes − 1).
  bool corrected = false;            ///< False with a single fix: the track is DR from it, uncorrected.
  double max_correction_m = 0.0;     ///< Largest |c| (a segment's end-point error), metres.
  double mean_correction_m = 0.0;    ///< Mean |c| over the segments, metres.
  double drift_rate_mps = kNaN;      ///< Σ|c| / Σ segment length: how fast DR drifts, m/s; NaN without segments.
  double uncorrected_tail_s = 0.0;   ///< Length of DR after the last fix (uncorrected), seconds.
  std::size_t points = 0;            ///< Points in the output track.
  double wall_s = 0.0;               ///< Wall time of the run (DR and correction), seconds.
  DeadReckonSummary dead_reckoning;  ///< The underlying DR run (from the first fix).
  std::vector<std::string> notes;    ///< Human-readable lines on what was handled and how.

  /// One line: fixes, segments, correction sizes, notes.
  std::string BriefReport() const;
};

/// The paper's DCDR (Appendix, "Linear drift-corrected dead reckoning"). P̃ is the DR path (DeadReckon) started at
/// the first fix. For each segment between fixes at t_i and t_{i+1} with positions X(t_i), X(t_{i+1}):
///   shift      v = X(t_i) − P̃(t_i),
///   correction c = X(t_{i+1}) − (P̃(t_{i+1}) + v)   (the Appendix prints X(t_{i+1}) + v − P̃(t_{i+1}), which
///                                                    misses the second fix unless v = 0; docs/evaluation.md),
///   P(t) = P̃(t) + v + (t − t_i)/(t_{i+1} − t_i)·c  for t_i ≤ t ≤ t_{i+1},
/// so the corrected path passes through every fix. The track "dcdr" has a point at every DR epoch boundary and
/// exactly at every fix time (boundaries within 1e-9 s of a fix are merged into it).
///
/// Handling the paper leaves open (docs/evaluation.md):
/// - before the first fix: nothing (the track starts at the first fix; DR has nowhere to start from);
/// - after the last fix: DR continues uncorrected from the last fix (P = P̃ + v_last) to the end of the epochs;
///   the evaluator scores only first..last fix anyway;
/// - missing epochs inside a segment: DR holds position over them (DeadReckon), so there the corrected path moves
///   in a straight line, at the constant rate c/(t_{i+1} − t_i); a segment with no epochs at all becomes the
///   straight line between its fixes, i.e. GPS alone;
/// - epochs with NaN VeDBA or heading are held over like missing ones;
/// - a single fix: DR from it, no correction, summary.corrected = false with a note.
///
/// `deployment_id` names the deployment in error messages. `threads` above 1 let a second thread fault the DR and
/// corrected tracks' pages in ahead of their filling (PagesAhead, core/pages.h); the track is the same. Throws
/// InputError when there are no fixes ("deployment X: no GPS fix ..."), and for the checks of GpsAlone's CheckFixes
/// and DeadReckon.
Track Dcdr(const std::vector<Epoch>& epochs, const SpeedModel& model, const std::vector<LocalFix>& fixes,
           DcdrSummary* summary, const std::string& deployment_id = "", unsigned threads = 1);
/// As above, giving the epochs up (`reckon run`, where nothing reads them after the method): DR gives their pages
/// back as it passes them, and `epochs` is left empty. The same track, bit for bit.
Track Dcdr(std::vector<Epoch>&& epochs, const SpeedModel& model, const std::vector<LocalFix>& fixes,
           DcdrSummary* summary, const std::string& deployment_id = "", unsigned threads = 1);

}  // namespace reckon
