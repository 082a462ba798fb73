// Tabor DEM — particle size distributions (diameters in metres, SI).
//
// Every kind is sampled by the inverse-CDF method from one 53-bit uniform drawn from the raw
// output of std::mt19937_64 (whose sequence is fixed by the C++ standard), so a given rng state
// gives the same diameter on every standard library. The only platform dependence left is the
// last-ulp behaviour of libm's erfc/exp/log; on one platform the sequence is bitwise repeatable.
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace tabor::dem {

/// The four supported kinds; the names match the `kind` key of a size_distribution table.
enum class SizeDistributionKind { truncated_gaussian, lognormal, bins, mono };

/// What the fractions of measured bins count.
enum class BinBasis {
    number,  ///< fraction of the particle count in the bin
    volume,  ///< fraction of the particle volume (= mass, one solid density) in the bin
};

/// One measured bin: diameters in [lower_m, upper_m), fraction of the total (number or volume).
struct SizeBin {
    double lower_m = 0.0;
    double upper_m = 0.0;
    double fraction = 0.0;
};

/// Result of fitting a lognormal to d10/d50/d90 (see SizeDistribution::fit_lognormal).
struct LognormalFit {
    double mu = 0.0;            ///< ln of the median diameter [ln m]: mu = ln d50
    double sigma = 0.0;         ///< standard deviation of ln d: (ln d90 - ln d10) / (2 z90)
    double d10_fit_m = 0.0;     ///< d10 of the fitted (untruncated) law: exp(mu - z90 sigma)
    double d90_fit_m = 0.0;     ///< d90 of the fitted (untruncated) law: exp(mu + z90 sigma)
    double residual_ln_d10 = 0.0;  ///< ln d10(measured) - ln d10(fit)
    double residual_ln_d90 = 0.0;  ///< ln d90(measured) - ln d90(fit)
};

/// z90 = Phi^-1(0.9), the standard-normal 90 % quantile.
inline constexpr double kNormalZ90 = 1.2815515655446004;

/// Standard normal CDF Phi(x) = erfc(-x / sqrt 2) / 2 (accurate in the lower tail).
double normal_cdf(double x);

/// Inverse standard normal CDF Phi^-1(p) for p in (0, 1): Acklam's rational approximation
/// (relative error 1.15e-9) refined by one Halley step on erfc, giving close to double
/// precision; accurate relative to p in the lower tail. Throws std::domain_error outside (0,1).
double normal_quantile(double p);

/// Uniform double in the open interval (0, 1) from one draw: ((rng() >> 11) + 0.5) * 2^-53.
/// Portable: depends only on the standard-specified mt19937_64 sequence. Never 0 or 1, so an
/// inverse CDF is never evaluated at an infinite tail.
double uniform_open01(std::mt19937_64& rng);

/// A particle size distribution in diameter. Build with the static factories; each validates
/// its inputs and throws std::invalid_argument naming the offending key as `<key>.<field>`
/// (key defaults to "size_distribution"), e.g. "size_distribution.sigma_m must be > 0, got -1".
class SizeDistribution {
public:
    /// Number-based Gaussian in diameter, N(mean_m, sigma_m^2), restricted to [min_m, max_m]
    /// (the seed study: mean 55 um, sigma 10 um, cut at 25 and 95 um; Lupo et al., Processes 9
    /// (2021) 1715). Requires sigma_m > 0, 0 < min_m < max_m, and a window carrying probability.
    static SizeDistribution truncated_gaussian(double mean_m, double sigma_m, double min_m, double max_m,
                                               std::string_view key = "size_distribution");

    /// Number-based lognormal in diameter: ln d ~ N(mu, sigma^2), optionally truncated to
    /// [min_m, max_m]. min_m = 0 means no lower cut, max_m = +inf no upper cut (then
    /// max_diameter() is +inf: truncate above before sizing a neighbour grid).
    static SizeDistribution lognormal(double mu, double sigma, double min_m = 0.0,
                                      double max_m = std::numeric_limits<double>::infinity(),
                                      std::string_view key = "size_distribution");

    /// Lognormal fitted to number-based d10/d50/d90 (fit_lognormal), optionally truncated.
    /// Note the truncation moves the quantiles: d10/d50/d90 are those of the untruncated law.
    static SizeDistribution lognormal_from_quantiles(double d10_m, double d50_m, double d90_m,
                                                     double min_m = 0.0,
                                                     double max_m = std::numeric_limits<double>::infinity(),
                                                     std::string_view key = "size_distribution");

    /// Fit of a lognormal to d10/d50/d90: mu = ln d50 (the median is matched exactly), and sigma
    /// minimises the squared log residuals of the two tails with mu fixed,
    ///   S(sigma) = (ln d10 - mu + z90 sigma)^2 + (ln d90 - mu - z90 sigma)^2
    ///   => sigma = (ln d90 - ln d10) / (2 z90),  z90 = 1.2815515655446004.
    /// Both residuals then equal (ln d10 + ln d90)/2 - ln d50, the skewness a lognormal cannot
    /// carry (PA6 25/55/95 um: -0.121, i.e. the fit gives d10 = 28.2 um, d90 = 107.2 um).
    /// Requires 0 < d10 < d50 < d90.
    static LognormalFit fit_lognormal(double d10_m, double d50_m, double d90_m,
                                      std::string_view key = "size_distribution");

    /// Measured bins. Bins must have 0 < lower_m < upper_m, be sorted and not overlap (gaps are
    /// allowed), fractions >= 0 summing to 1 within 0.01 (they are then renormalised).
    /// Within a bin the NUMBER density is taken uniform in diameter. Volume fractions are
    /// converted to number fractions with that same assumption, by the bin's mean particle
    /// volume: n_i ∝ v_i / <d^3>_i with <d^3>_i = (u^4 - l^4) / (4 (u - l)) (the integral of
    /// d^3 uniformly in diameter over [l, u]), so the model reproduces the volume fractions.
    static SizeDistribution bins(std::vector<SizeBin> bins, BinBasis basis,
                                 std::string_view key = "size_distribution");

    /// All particles of diameter d_m (> 0). sample_diameter still consumes one rng draw.
    static SizeDistribution mono(double d_m, std::string_view key = "size_distribution");

    SizeDistributionKind kind() const { return kind_; }

    /// One diameter [m]: quantile(uniform_open01(rng)); exactly one rng() call for every kind.
    double sample_diameter(std::mt19937_64& rng) const;

    /// Number-based quantile d(p), p in (0, 1): the inverse of the (truncated) number CDF.
    double quantile(double p) const;

    /// Number-based CDF F(d) = P(D <= d).
    double cdf(double d_m) const;

    /// Analytic number-mean diameter E[D] [m].
    ///  truncated Gaussian: mean + sigma (phi(a) - phi(b)) / Z, a,b the standardised cuts,
    ///                      Z = Phi(b) - Phi(a);
    ///  lognormal:          exp(mu + s^2/2) [Phi(b - s) - Phi(a - s)] / Z (a,b in ln d);
    ///  bins:               sum_i n_i (l_i + u_i) / 2;   mono: d.
    double mean_diameter() const;

    /// Analytic number variance Var[D] [m^2].
    ///  truncated Gaussian: sigma^2 [1 + (a phi(a) - b phi(b))/Z - ((phi(a) - phi(b))/Z)^2];
    ///  lognormal:          E[D^2] - E[D]^2, E[D^k] = exp(k mu + k^2 s^2/2) Z_k / Z,
    ///                      Z_k = Phi(b - k s) - Phi(a - k s);
    ///  bins:               sum_i n_i (l^2 + l u + u^2)/3 - E[D]^2;   mono: 0.
    double diameter_variance() const;

    /// Smallest diameter that can be drawn [m] (0 for a lognormal without lower cut).
    double min_diameter() const;
    /// Largest diameter that can be drawn [m] (+inf for a lognormal without upper cut).
    double max_diameter() const;

    /// One line for logs, e.g. "truncated_gaussian(mean 55 um, sigma 10 um, [25, 95] um)".
    std::string describe() const;

    /// bins only: the bins as given, with fractions replaced by normalised NUMBER fractions.
    const std::vector<SizeBin>& number_bins() const { return bins_; }

    /// lognormal (and truncated_gaussian): parameters of the underlying normal, in ln d for a
    /// lognormal and in d for the Gaussian.
    double location() const { return mu_; }
    double scale() const { return sigma_; }

private:
    SizeDistribution() = default;
    double normal_quantile_in_window(double p) const;  // standardised value for p in (0,1)

    SizeDistributionKind kind_ = SizeDistributionKind::mono;
    double mu_ = 0.0, sigma_ = 0.0;  // Gaussian (in d) or lognormal (in ln d) parameters
    double lo_ = 0.0, hi_ = 0.0;     // cuts in metres
    double a_ = 0.0, b_ = 0.0;       // standardised cuts (may be +-inf for the lognormal)
    double mass_ = 1.0;              // Phi(b) - Phi(a)
    bool upper_tail_ = false;        // a > 0: sample with the complementary CDF for accuracy
    double d_mono_ = 0.0;
    std::vector<SizeBin> bins_;      // number fractions, normalised
    std::vector<double> cum_;        // cumulative number fractions at bin upper edges
    BinBasis basis_ = BinBasis::number;
    bool fitted_ = false;            // lognormal from quantiles: remember the inputs for describe
    double d10_ = 0.0, d50_ = 0.0, d90_ = 0.0;
};

}  // namespace tabor::dem
