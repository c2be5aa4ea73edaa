// gnuplot as a separate process: the one place a figure writer leaves the program. The scripts it runs are made
// by eval/figures.cc.
#pragma once

#include <string>

#include "eval/figures.h"

namespace reckon {

/// The temporary name gnuplot draws `image` under; RunGnuplot renames it once the image is complete.
std::string PartialImage(const std::string& image);

/// Runs options.gnuplot on `script` inside `dir`; fills summary->ok and message; every summary->images must then
/// exist and be non-empty.
void RunGnuplot(const std::string& dir, const std::string& script, const FigureOptions& options,
                FigureSummary* summary);

}  // namespace reckon
