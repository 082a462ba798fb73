// Tabor calibration — space-filling designs in the unit cube (OpenTURNS), and the map between
// the unit cube and the parameters' physical ranges (linear or logarithmic).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tabor::calibration {

/// The first n points of the Sobol sequence in [0, 1]^dim after `skip` points (OpenTURNS
/// SobolSequence): deterministic, the same points on every machine.
std::vector<std::vector<double>> sobol_points(std::size_t n, std::size_t dim, std::size_t skip = 0);

/// An optimised Latin hypercube of n points in [0, 1]^dim (OpenTURNS LHSExperiment with simulated
/// annealing on the C2 discrepancy), reproducible from `seed`.
std::vector<std::vector<double>> optimal_lhs(std::size_t n, std::size_t dim, std::uint64_t seed);

/// A parameter's range: u ∈ [0, 1] ↔ value, linear or logarithmic (log needs 0 < lo < hi).
struct ParameterScale {
    double lo = 0.0, hi = 1.0;
    bool log = false;
    double to_value(double u) const;
    double to_unit(double value) const;
};

}  // namespace tabor::calibration
