// Tabor calibration — history matching: implausibility of parameter sets against measured
// observables (point values with a standard uncertainty, intervals, one-sided bounds).
#pragma once

#include <limits>
#include <vector>

#include "tabor/calibration/emulator.hpp"

namespace tabor::calibration {

/// What was measured. A value z with standard uncertainty σ_obs, or an interval [lower, upper]
/// (either end may be infinite: a one-sided bound) whose ends are taken as exact.
/// `discrepancy_sd` is the model discrepancy's standard deviation (0 by default; an input).
struct Measurement {
    bool interval = false;
    double value = 0.0, sd = 0.0;
    double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
    double discrepancy_sd = 0.0;
};

/// I(x) = |z − m(x)| / √(σ_obs² + σ_disc² + v(x)) for a value; for an interval the distance of m
/// to the interval in the same units, √(σ_disc² + v(x)) (0 inside it).
double implausibility(const Measurement& z, const Prediction& p);

/// The joint implausibility of several observables: the largest (rule max) or the second largest
/// (rule second_max, for many observables; with one observable it is the largest).
enum class JointRule { max, second_max };
double joint_implausibility(const std::vector<double>& per_observable, JointRule rule);

/// The conventional cut-off: 3 (Pukelsheim's three-sigma rule for unimodal distributions).
constexpr double kImplausibilityCutoff = 3.0;

/// The least model-discrepancy standard deviation that makes the prediction p non-implausible
/// (I ≤ cutoff) for z: solving implausibility() for σ_disc,
///   value:     σ_disc = √max(0, (|z − m| / c)² − σ_obs² − v)
///   interval:  σ_disc = √max(0, (d(m, [a, b]) / c)² − v)
/// It replaces z.discrepancy_sd (the total needed, not an increment); 0 where I ≤ c already.
/// NaN for a NaN mean. Throws as implausibility() does for an invalid measurement.
double discrepancy_needed(const Measurement& z, const Prediction& p, double cutoff = kImplausibilityCutoff);

/// The unit in which a discrepancy is stated for z: its standard uncertainty σ_obs for a value;
/// for a two-sided interval the standard deviation of a uniform distribution over it,
/// (b − a)/√12; NaN for a one-sided bound (no scale of its own).
double uncertainty_unit(const Measurement& z);

/// Where the gap lies, from the per-observable implausibilities and needed discrepancies of a set
/// of candidates (rows: observables; columns: candidates; +∞ where a candidate is ruled out for an
/// observable, e.g. no readout there). Rule max.
///  - per_observable[i]: the least discrepancy sd for observable i alone that makes the joint set
///    non-empty, every other observable as it is: the minimum of needed[i][k] over the candidates
///    k non-implausible for every j ≠ i (+∞ if there is none: the others conflict among
///    themselves), and the candidate where it is reached;
///  - uniform: the least factor f such that σ_disc,i = f·unit_i for every observable gives a
///    non-empty joint set, min_k max_i needed[i][k] / unit_i, and where (an observable without a
///    unit must then be non-implausible as it is).
struct LeastDiscrepancy {
    std::vector<double> per_observable;
    std::vector<std::size_t> per_observable_at;
    double uniform_factor = std::numeric_limits<double>::infinity();
    std::size_t uniform_at = 0;
};
LeastDiscrepancy least_discrepancy(const std::vector<std::vector<double>>& implausibility, const std::vector<std::vector<double>>& needed,
                                   const std::vector<double>& units, double cutoff = kImplausibilityCutoff);

}  // namespace tabor::calibration
