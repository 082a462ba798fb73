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

/// The mismatch of a mean m with z: |z − m| for a value, d(m, [a, b]) = max(a − m, m − b, 0) for an interval.
double mismatch(const Measurement& z, double mean) {
    return z.interval ? std::max({z.lower - mean, mean - z.upper, 0.0}) : std::abs(z.value - mean);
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
        return ratio(mismatch(z, p.mean), std::sqrt(disc2 + v));
    }
    if (!(z.sd >= 0.0) || !std::isfinite(z.sd)) throw std::invalid_argument("implausibility: sd must be finite and ≥ 0");
    if (!std::isfinite(z.value)) throw std::invalid_argument("implausibility: value must be finite");
    return ratio(mismatch(z, p.mean), std::sqrt(z.sd * z.sd + disc2 + v));
}

/// Solves I(σ_disc) = c of implausibility() for σ_disc (header); validation as there.
double discrepancy_needed(const Measurement& z, const Prediction& p, double cutoff) {
    Measurement none = z;
    none.discrepancy_sd = 0.0;
    const double at_zero = implausibility(none, p);  // validates z
    if (std::isnan(at_zero)) return std::numeric_limits<double>::quiet_NaN();
    if (at_zero <= cutoff) return 0.0;
    const double v = p.variance < 0.0 ? 0.0 : p.variance;
    const double rest = z.interval ? v : z.sd * z.sd + v;
    const double q = mismatch(z, p.mean) / cutoff;
    return std::sqrt(std::max(0.0, q * q - rest));
}

double uncertainty_unit(const Measurement& z) {
    if (!z.interval) return z.sd;
    if (std::isfinite(z.lower) && std::isfinite(z.upper)) return (z.upper - z.lower) / std::sqrt(12.0);
    return std::numeric_limits<double>::quiet_NaN();
}

/// Minima over the candidates as documented in the header. NaN entries count as ruled out.
LeastDiscrepancy least_discrepancy(const std::vector<std::vector<double>>& implaus, const std::vector<std::vector<double>>& needed,
                                   const std::vector<double>& units, double cutoff) {
    const std::size_t n = implaus.size();
    if (needed.size() != n || units.size() != n) throw std::invalid_argument("least_discrepancy: one row of each per observable");
    const std::size_t nc = n ? implaus.front().size() : 0;
    for (std::size_t i = 0; i < n; ++i)
        if (implaus[i].size() != nc || needed[i].size() != nc) throw std::invalid_argument("least_discrepancy: rows of different lengths");
    LeastDiscrepancy out;
    out.per_observable.assign(n, kInf);
    out.per_observable_at.assign(n, 0);
    auto plausible = [&](std::size_t j, std::size_t k) { return implaus[j][k] <= cutoff; };  // false for NaN
    for (std::size_t k = 0; k < nc; ++k) {
        std::size_t bad = 0, which = 0;
        for (std::size_t j = 0; j < n; ++j)
            if (!plausible(j, k)) ++bad, which = j;
        // candidate k can be rescued by observable i's discrepancy only if every other is plausible there
        for (std::size_t i = 0; i < n; ++i) {
            if (bad > 1 || (bad == 1 && which != i)) continue;
            const double d = needed[i][k];
            if (d < out.per_observable[i]) out.per_observable[i] = d, out.per_observable_at[i] = k;
        }
        double f = 0.0;
        for (std::size_t i = 0; i < n && f < kInf; ++i) {
            const double d = needed[i][k];
            if (!(d >= 0.0)) f = kInf;  // NaN: ruled out
            else if (d > 0.0) f = std::max(f, units[i] > 0.0 ? d / units[i] : kInf);
        }
        if (f < out.uniform_factor) out.uniform_factor = f, out.uniform_at = k;
    }
    return out;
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
