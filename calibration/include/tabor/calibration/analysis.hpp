// Tabor calibration — from the readouts of a design to emulators: each observable's training set
// (seed means and the variance of each mean from the pooled seed scatter), the region ruled out
// because its nearest design point had no readout, and the curve along which an emulator matches
// a measurement. Shared by calibration (calibrate.hpp) and the gap diagnosis (diagnose.hpp).
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "tabor/calibration/design.hpp"
#include "tabor/calibration/emulator.hpp"
#include "tabor/calibration/history_matching.hpp"

namespace tabor::calibration {

/// One observable over a design: per point the seed values, their mean and the variance of the
/// mean (the nugget); the points without a readout and why.
struct ObservableData {
    TrainingSet train;
    std::vector<std::size_t> with, without;             ///< design point indices
    std::vector<std::vector<double>> seed_values;        ///< per design point (empty: none)
    std::map<std::string, int> reasons;                  ///< why points have no readout, with counts
    double pooled_seed_variance = std::numeric_limits<double>::quiet_NaN();
};

/// The training set of one observable from its seed values at each design point (an empty list:
/// no readout there). The variance of a point's mean is the seed-to-seed variance pooled over all
/// points with two or more seeds, divided by the point's seed count (a point's own two seeds
/// estimate it poorly). With one seed everywhere no scatter is measured: the nugget is then 1e-6
/// of the variance of the means, which keeps the emulator well conditioned.
ObservableData assemble_observable(const std::vector<std::vector<double>>& points, std::vector<std::vector<double>> seed_values);

/// |a − b|² in the unit cube.
double squared_distance(const std::vector<double>& a, const std::vector<double>& b);

/// For each candidate, whether its nearest design point had no readout for the observable: the
/// region that cannot match (a heap that built a column, a bed that fell apart), ruled out.
std::vector<char> no_readout_region(const std::vector<std::vector<double>>& candidates, const std::vector<std::vector<double>>& points,
                                    const ObservableData& d);

/// The value a matched curve follows: the measured value; for an interval its midpoint, for a
/// one-sided bound the bound.
double matched_target(const Measurement& m);

/// The points (physical values of parameters 0 and 1) where the emulator mean crosses the matched
/// target, on an 80 × 200 grid of the unit square of parameters 0 and 1; any further parameters
/// held at `fixed_unit` (unit-cube coordinates, all of them; entries 0 and 1 are ignored). Empty
/// for fewer than 2 parameters.
std::vector<std::vector<double>> matched_curve(const Emulator& e, const Measurement& m, const std::vector<ParameterScale>& scales,
                                               const std::vector<double>& fixed_unit);

}  // namespace tabor::calibration
