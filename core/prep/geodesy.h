// Geodesy: the deployment's local frame (core/local_frame.h) at its first good fix, and the GPS quality filter
// that goes with it (paper, Methods "Data collection": local level coordinates; fixes > 10 m SD dropped).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/local_frame.h"
#include "core/types.h"

namespace reckon {

/// What the quality filter did to one GPS stream.
struct GpsFilterSummary {
  std::size_t kept = 0;              ///< Fixes handed on (including those with unknown accuracy).
  std::size_t dropped_accuracy = 0;  ///< Fixes with h_acc_m above the threshold.
  std::size_t missing_accuracy = 0;  ///< Kept fixes whose accuracy is unknown (NaN).
};

/// The frame at the first fix that passes the quality filter (h_acc_m <= max_h_acc_m, or unknown accuracy).
/// Throws InputError naming deployment_id when no fix passes (or there is no fix at all).
LocalFrame FrameAtFirstGoodFix(const std::vector<GpsFix>& fixes, double max_h_acc_m,
                               const std::string& deployment_id);

/// The fixes that pass the quality filter (paper: accuracy estimate > 10 m SD removed), in local metres. A fix with
/// unknown (NaN) accuracy is kept and counted in summary->missing_accuracy. Fixes with a non-finite latitude or
/// longitude are not expected here (readers drop them). summary may be null.
std::vector<LocalFix> ToLocalFixes(const std::vector<GpsFix>& fixes, const LocalFrame& frame, double max_h_acc_m,
                                   GpsFilterSummary* summary);

}  // namespace reckon
