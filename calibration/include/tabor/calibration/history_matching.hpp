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

}  // namespace tabor::calibration
