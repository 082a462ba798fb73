// Tabor calibration — history matching: implausibility measures.
#include "tabor/calibration/history_matching.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tabor::calibration {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// distance / scale with the limits made explicit: 0/0 → 0 (an exact match with no uncertainty
/// is plausible), d/0 → +∞ for d > 0 (any mismatch with no uncertainty is implausible).
double ratio(double distance, double scale) {
    if (std::isnan(distance) || std::isnan(scale)) return std::numeric_limits<double>::quiet_NaN();
    if (distance == 0.0) return 0.0;
    if (scale == 0.0) return kInf;
    return distance / scale;
}

}  // namespace

/// Implausibility of a parameter set x for one observable (Craig, Goldstein, Seheult & Smith 1997,
/// "Pressure matching for hydrocarbon reservoirs", Case Studies in Bayesian Statistics III;
/// Vernon, Goldstein & Bower 2010, Bayesian Analysis 5(4), eq. 3):
///   point value:  I(x) = |z − E[f(x)]| / √(σ_obs² + σ_disc² + Var[f(x)])
///   interval [a, b] (ends exact, either may be ±∞):
///                 I(x) = d(E[f(x)], [a, b]) / √(σ_disc² + Var[f(x)]),
///                 d(m, [a, b]) = max(a − m, m − b, 0)   (so I = 0 inside the interval).
/// E[f(x)] = p.mean and Var[f(x)] = p.variance come from the emulator (latent function, noise not
/// included — the measurement's own uncertainty is σ_obs). A negative p.variance (round-off in an
/// emulator) is treated as 0. Limits: a zero distance gives 0 and a positive distance with a zero
/// denominator gives +∞. A NaN mean or variance gives NaN (which fails any test I ≤ cut-off).
/// Throws std::invalid_argument for sd < 0, discrepancy_sd < 0, non-finite sd/discrepancy/value,
/// or an interval with lower > upper or a NaN end.
double implausibility(const Measurement& z, const Prediction& p) {
    if (!(z.discrepancy_sd >= 0.0) || !std::isfinite(z.discrepancy_sd))
        throw std::invalid_argument("implausibility: discrepancy_sd must be finite and ≥ 0");
    const double v = p.variance < 0.0 ? 0.0 : p.variance;
    const double disc2 = z.discrepancy_sd * z.discrepancy_sd;
    if (z.interval) {
        if (std::isnan(z.lower) || std::isnan(z.upper) || z.lower > z.upper)
            throw std::invalid_argument("implausibility: interval needs lower ≤ upper");
        if (std::isnan(p.mean)) return std::numeric_limits<double>::quiet_NaN();
        const double distance = std::max({z.lower - p.mean, p.mean - z.upper, 0.0});
        return ratio(distance, std::sqrt(disc2 + v));
    }
    if (!(z.sd >= 0.0) || !std::isfinite(z.sd)) throw std::invalid_argument("implausibility: sd must be finite and ≥ 0");
    if (!std::isfinite(z.value)) throw std::invalid_argument("implausibility: value must be finite");
    return ratio(std::abs(z.value - p.mean), std::sqrt(z.sd * z.sd + disc2 + v));
}

/// Joint implausibility over observables j (Vernon, Goldstein & Bower 2010, Bayesian Analysis 5(4),
/// eqs. 4–5):  I_M(x) = max_j I_j(x)  (rule max);  I_2M(x) = the second largest I_j(x)
/// (rule second_max: robust to one badly emulated or mis-specified observable); with a single
/// observable second_max returns that observable's I. If any entry is NaN the result is NaN.
/// Throws std::invalid_argument for an empty vector (no evidence at all is not "plausible").
double joint_implausibility(const std::vector<double>& per_observable, JointRule rule) {
    if (per_observable.empty()) throw std::invalid_argument("joint_implausibility: no observables");
    double first = -kInf, second = -kInf;
    for (const double value : per_observable) {
        if (std::isnan(value)) return std::numeric_limits<double>::quiet_NaN();
        if (value > first) {
            second = first;
            first = value;
        } else if (value > second) {
            second = value;
        }
    }
    if (rule == JointRule::max || per_observable.size() == 1) return first;
    return second;
}

}  // namespace tabor::calibration
