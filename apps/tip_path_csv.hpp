// A fingertip path from a CSV file (`--reference csv:PATH`, `tip.reference = "csv:PATH"`):
// a header row naming the columns t, x, y (others are ignored), then one row per sample, t [s]
// strictly increasing, x, y [m] in the finger base frame. The path is the natural cubic
// spline through the samples (it holds the last sample after the end).
#pragma once

#include <memory>
#include <string>

#include "softgrip/control/tip_reference.hpp"

namespace softgrip::apps {

/// @throw ConfigError naming path:line:column and the column for a missing column, a cell
/// that is not a finite number, a row of the wrong width, fewer than 2 samples, or time that
/// does not increase.
std::shared_ptr<TipReferenceGenerator> loadTipPathCsv(const std::string& path);

}  // namespace softgrip::apps
