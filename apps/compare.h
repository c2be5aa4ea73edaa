// `reckon compare` on the command line: the comparison (eval/compare.h) written into an output folder, printed,
// and recorded in run.json.
#pragma once

#include <cstddef>
#include <string>

#include "eval/compare.h"

namespace reckon::app {

/// What one comparison did.
struct CompareOutcome {
  std::size_t trials_scored = 0;
  /// Deployments (or deployment-rate pairs) left out with their reason (summary.json "failures"): one that cannot be
  /// read, trained on or scored never stops the study.
  std::size_t failures = 0;
  /// No (trial, rate) pair was scored (CompareResult::nothing_scored says why): the tables are empty.
  bool nothing_scored = false;
};

/// Runs the comparison on `study_path` and writes every output into `out_dir` (created if missing). Prints Table 1,
/// the sweep and a summary to standard output, and what was left out to standard error. Throws InputError only for
/// what stops the whole study (CompareStudy).
CompareOutcome RunCompare(const std::string& study_path, const std::string& out_dir, const CompareOptions& options);

}  // namespace reckon::app
