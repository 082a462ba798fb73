// Tabor DEM — particle size distributions. See size_distribution.hpp for the formulas.
#include "tabor/dem/size_distribution.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace tabor::dem {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Shortest round-trip text of a double (std::to_chars), for error messages: -1 -> "-1".
std::string num(double v) {
    std::array<char, 64> buf{};
    auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return std::string(buf.data(), res.ptr);
}

/// A length in micrometres with 6 significant digits, for describe().
std::string um(double v_m) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v_m * 1e6);
    return buf;
}

[[noreturn]] void fail(std::string_view key, std::string_view field, const std::string& what) {
    throw std::invalid_argument(std::string(key) + "." + std::string(field) + " " + what);
}

/// Throws unless v is finite.
void require_finite(double v, std::string_view key, std::string_view field) {
    if (!std::isfinite(v)) fail(key, field, "must be finite, got " + num(v));
}

/// Standard normal density phi(x) = exp(-x^2/2) / sqrt(2 pi); 0 at +-inf.
double normal_pdf(double x) {
    if (std::isinf(x)) return 0.0;
    return std::exp(-0.5 * x * x) * (0.5 * std::numbers::inv_sqrtpi * std::numbers::sqrt2);
}

/// Upper tail Q(x) = 1 - Phi(x) = erfc(x / sqrt 2) / 2, accurate for large x.
double normal_sf(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }

/// Phi(b) - Phi(a) computed on the side where it does not cancel.
double normal_mass(double a, double b) {
    if (a >= 0.0) return normal_sf(a) - normal_sf(b);
    if (b <= 0.0) return normal_cdf(b) - normal_cdf(a);
    return 1.0 - normal_cdf(a) - normal_sf(b);
}

/// Acklam's initial approximation of Phi^-1(p) for 0 < p <= 0.5.
double acklam_lower(double p) {
    static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                   1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
    static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                   6.680131188771972e+01,  -1.328068155288572e+01};
    static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                   -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
    static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                   3.754408661907416e+00};
    if (p < 0.02425) {
        const double q = std::sqrt(-2.0 * std::log(p));
        return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
               ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    }
    const double q = p - 0.5;
    const double r = q * q;
    return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
           (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

}  // namespace

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double normal_quantile(double p) {
    if (!(p > 0.0 && p < 1.0)) throw std::domain_error("normal_quantile: p must be in (0, 1), got " + num(p));
    if (p > 0.5) return -normal_quantile(1.0 - p);  // 1 - p is exact here (Sterbenz)
    double x = acklam_lower(p);
    // One Halley step on f(x) = Phi(x) - p (Acklam's refinement): cubic convergence from 1e-9.
    const double e = normal_cdf(x) - p;
    const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
    x -= u / (1.0 + 0.5 * x * u);
    return x;
}

double uniform_open01(std::mt19937_64& rng) {
    return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

// ---------------------------------------------------------------------------------------------
// Factories

SizeDistribution SizeDistribution::truncated_gaussian(double mean_m, double sigma_m, double min_m, double max_m,
                                                      std::string_view key) {
    require_finite(mean_m, key, "mean_m");
    require_finite(sigma_m, key, "sigma_m");
    require_finite(min_m, key, "min_m");
    require_finite(max_m, key, "max_m");
    if (!(sigma_m > 0.0)) fail(key, "sigma_m", "must be > 0, got " + num(sigma_m));
    if (!(min_m > 0.0)) fail(key, "min_m", "must be > 0, got " + num(min_m));
    if (!(max_m > min_m)) fail(key, "max_m", "must be > min_m (" + num(min_m) + "), got " + num(max_m));
    SizeDistribution s;
    s.kind_ = SizeDistributionKind::truncated_gaussian;
    s.mu_ = mean_m;
    s.sigma_ = sigma_m;
    s.lo_ = min_m;
    s.hi_ = max_m;
    s.a_ = (min_m - mean_m) / sigma_m;
    s.b_ = (max_m - mean_m) / sigma_m;
    s.mass_ = normal_mass(s.a_, s.b_);
    s.upper_tail_ = s.a_ > 0.0;
    if (!(s.mass_ > 0.0))
        throw std::invalid_argument(std::string(key) + ": window [min_m, max_m] = [" + num(min_m) + ", " +
                                    num(max_m) + "] holds no probability of N(" + num(mean_m) + ", " +
                                    num(sigma_m) + "^2)");
    return s;
}

SizeDistribution SizeDistribution::lognormal(double mu, double sigma, double min_m, double max_m,
                                             std::string_view key) {
    require_finite(mu, key, "mu");
    require_finite(sigma, key, "sigma");
    if (!(sigma > 0.0)) fail(key, "sigma", "must be > 0, got " + num(sigma));
    require_finite(min_m, key, "min_m");
    if (!(min_m >= 0.0)) fail(key, "min_m", "must be >= 0 (0: no lower cut), got " + num(min_m));
    if (std::isnan(max_m) || !(max_m > min_m))
        fail(key, "max_m", "must be > min_m (" + num(min_m) + ") or +inf (no upper cut), got " + num(max_m));
    SizeDistribution s;
    s.kind_ = SizeDistributionKind::lognormal;
    s.mu_ = mu;
    s.sigma_ = sigma;
    s.lo_ = min_m;
    s.hi_ = max_m;
    s.a_ = min_m > 0.0 ? (std::log(min_m) - mu) / sigma : -kInf;
    s.b_ = std::isinf(max_m) ? kInf : (std::log(max_m) - mu) / sigma;
    s.mass_ = normal_mass(s.a_, s.b_);
    s.upper_tail_ = s.a_ > 0.0;
    if (!(s.mass_ > 0.0))
        throw std::invalid_argument(std::string(key) + ": window [min_m, max_m] = [" + num(min_m) + ", " +
                                    num(max_m) + "] holds no probability of the lognormal (mu " + num(mu) +
                                    ", sigma " + num(sigma) + ")");
    return s;
}

LognormalFit SizeDistribution::fit_lognormal(double d10_m, double d50_m, double d90_m, std::string_view key) {
    require_finite(d10_m, key, "d10_m");
    require_finite(d50_m, key, "d50_m");
    require_finite(d90_m, key, "d90_m");
    if (!(d10_m > 0.0)) fail(key, "d10_m", "must be > 0, got " + num(d10_m));
    if (!(d50_m > d10_m)) fail(key, "d50_m", "must be > d10_m (" + num(d10_m) + "), got " + num(d50_m));
    if (!(d90_m > d50_m)) fail(key, "d90_m", "must be > d50_m (" + num(d50_m) + "), got " + num(d90_m));
    LognormalFit f;
    f.mu = std::log(d50_m);
    f.sigma = (std::log(d90_m) - std::log(d10_m)) / (2.0 * kNormalZ90);
    f.d10_fit_m = std::exp(f.mu - kNormalZ90 * f.sigma);
    f.d90_fit_m = std::exp(f.mu + kNormalZ90 * f.sigma);
    f.residual_ln_d10 = std::log(d10_m) - (f.mu - kNormalZ90 * f.sigma);
    f.residual_ln_d90 = std::log(d90_m) - (f.mu + kNormalZ90 * f.sigma);
    return f;
}

SizeDistribution SizeDistribution::lognormal_from_quantiles(double d10_m, double d50_m, double d90_m, double min_m,
                                                            double max_m, std::string_view key) {
    const LognormalFit f = fit_lognormal(d10_m, d50_m, d90_m, key);
    SizeDistribution s = lognormal(f.mu, f.sigma, min_m, max_m, key);
    s.fitted_ = true;
    s.d10_ = d10_m;
    s.d50_ = d50_m;
    s.d90_ = d90_m;
    return s;
}

SizeDistribution SizeDistribution::bins(std::vector<SizeBin> bins, BinBasis basis, std::string_view key) {
    if (bins.empty()) fail(key, "bins", "must hold at least one bin");
    double sum = 0.0;
    for (std::size_t i = 0; i < bins.size(); ++i) {
        const std::string field = "bins[" + std::to_string(i) + "]";
        const SizeBin& b = bins[i];
        require_finite(b.lower_m, key, field + ".lower_m");
        require_finite(b.upper_m, key, field + ".upper_m");
        require_finite(b.fraction, key, field + ".fraction");
        if (!(b.lower_m > 0.0)) fail(key, field + ".lower_m", "must be > 0, got " + num(b.lower_m));
        if (!(b.upper_m > b.lower_m))
            fail(key, field + ".upper_m", "must be > lower_m (" + num(b.lower_m) + "), got " + num(b.upper_m));
        if (!(b.fraction >= 0.0)) fail(key, field + ".fraction", "must be >= 0, got " + num(b.fraction));
        if (i > 0 && b.lower_m < bins[i - 1].upper_m)
            fail(key, field + ".lower_m",
                 "must be >= the previous bin's upper_m (" + num(bins[i - 1].upper_m) +
                     "): bins sorted, not overlapping; got " + num(b.lower_m));
        sum += b.fraction;
    }
    if (!(std::abs(sum - 1.0) <= 0.01))
        fail(key, "bins", "fractions must sum to 1 (within 0.01; give fractions, not percent), got " + num(sum));
    if (basis == BinBasis::volume) {
        // n_i ∝ v_i / <d^3>_i, <d^3>_i = (u^4 - l^4) / (4 (u - l)) = (u + l)(u^2 + l^2) / 4.
        for (SizeBin& b : bins) {
            const double l = b.lower_m, u = b.upper_m;
            const double mean_d3 = (u + l) * (u * u + l * l) / 4.0;
            b.fraction /= mean_d3;
        }
        sum = 0.0;
        for (const SizeBin& b : bins) sum += b.fraction;
    }
    SizeDistribution s;
    s.kind_ = SizeDistributionKind::bins;
    s.basis_ = basis;
    double cum = 0.0;
    for (SizeBin& b : bins) {
        b.fraction /= sum;
        cum += b.fraction;
        s.cum_.push_back(cum);
    }
    s.cum_.back() = 1.0;
    s.bins_ = std::move(bins);
    // Extent over bins that carry particles.
    s.lo_ = kInf;
    s.hi_ = 0.0;
    for (const SizeBin& b : s.bins_) {
        if (b.fraction > 0.0) {
            s.lo_ = std::min(s.lo_, b.lower_m);
            s.hi_ = std::max(s.hi_, b.upper_m);
        }
    }
    return s;
}

SizeDistribution SizeDistribution::mono(double d_m, std::string_view key) {
    require_finite(d_m, key, "diameter_m");
    if (!(d_m > 0.0)) fail(key, "diameter_m", "must be > 0, got " + num(d_m));
    SizeDistribution s;
    s.kind_ = SizeDistributionKind::mono;
    s.d_mono_ = d_m;
    s.lo_ = s.hi_ = d_m;
    return s;
}

// ---------------------------------------------------------------------------------------------
// Evaluation

double SizeDistribution::normal_quantile_in_window(double p) const {
    double x;
    if (upper_tail_) {
        // Q(x) = Q(b) + (1 - p) Z, x = Q^-1(.) = -Phi^-1(.): no cancellation far in the upper tail.
        x = -normal_quantile(normal_sf(b_) + (1.0 - p) * mass_);
    } else {
        x = normal_quantile(normal_cdf(a_) + p * mass_);
    }
    return std::clamp(x, a_, b_);
}

double SizeDistribution::quantile(double p) const {
    if (!(p > 0.0 && p < 1.0)) throw std::domain_error("SizeDistribution::quantile: p must be in (0, 1), got " + num(p));
    switch (kind_) {
        case SizeDistributionKind::truncated_gaussian:
            return std::clamp(mu_ + sigma_ * normal_quantile_in_window(p), lo_, hi_);
        case SizeDistributionKind::lognormal:
            return std::clamp(std::exp(mu_ + sigma_ * normal_quantile_in_window(p)), lo_, hi_);
        case SizeDistributionKind::bins: {
            // First bin whose cumulative fraction exceeds p (zero-fraction bins are skipped).
            auto it = std::upper_bound(cum_.begin(), cum_.end(), p);
            if (it == cum_.end()) --it;
            const std::size_t i = static_cast<std::size_t>(it - cum_.begin());
            const SizeBin& b = bins_[i];
            const double below = i == 0 ? 0.0 : cum_[i - 1];
            const double t = b.fraction > 0.0 ? (p - below) / b.fraction : 0.5;
            return std::clamp(b.lower_m + std::clamp(t, 0.0, 1.0) * (b.upper_m - b.lower_m), b.lower_m, b.upper_m);
        }
        case SizeDistributionKind::mono:
            return d_mono_;
    }
    return d_mono_;  // unreachable
}

double SizeDistribution::sample_diameter(std::mt19937_64& rng) const { return quantile(uniform_open01(rng)); }

double SizeDistribution::cdf(double d_m) const {
    switch (kind_) {
        case SizeDistributionKind::truncated_gaussian:
        case SizeDistributionKind::lognormal: {
            if (d_m <= lo_) return 0.0;
            if (d_m >= hi_) return 1.0;
            const double x = kind_ == SizeDistributionKind::lognormal ? (std::log(d_m) - mu_) / sigma_
                                                                        : (d_m - mu_) / sigma_;
            return std::clamp(normal_mass(a_, x) / mass_, 0.0, 1.0);
        }
        case SizeDistributionKind::bins: {
            double f = 0.0;
            for (const SizeBin& b : bins_) {
                if (d_m >= b.upper_m) {
                    f += b.fraction;
                } else if (d_m > b.lower_m) {
                    f += b.fraction * (d_m - b.lower_m) / (b.upper_m - b.lower_m);
                }
            }
            return std::min(f, 1.0);
        }
        case SizeDistributionKind::mono:
            return d_m >= d_mono_ ? 1.0 : 0.0;
    }
    return 0.0;
}

double SizeDistribution::mean_diameter() const {
    switch (kind_) {
        case SizeDistributionKind::truncated_gaussian:
            return mu_ + sigma_ * (normal_pdf(a_) - normal_pdf(b_)) / mass_;
        case SizeDistributionKind::lognormal:
            return std::exp(mu_ + 0.5 * sigma_ * sigma_) * normal_mass(a_ - sigma_, b_ - sigma_) / mass_;
        case SizeDistributionKind::bins: {
            double m = 0.0;
            for (const SizeBin& b : bins_) m += b.fraction * 0.5 * (b.lower_m + b.upper_m);
            return m;
        }
        case SizeDistributionKind::mono:
            return d_mono_;
    }
    return d_mono_;
}

double SizeDistribution::diameter_variance() const {
    switch (kind_) {
        case SizeDistributionKind::truncated_gaussian: {
            const double pa = normal_pdf(a_), pb = normal_pdf(b_);
            const double r = (pa - pb) / mass_;
            return sigma_ * sigma_ * (1.0 + (a_ * pa - b_ * pb) / mass_ - r * r);
        }
        case SizeDistributionKind::lognormal: {
            const double m1 = mean_diameter();
            const double m2 = std::exp(2.0 * mu_ + 2.0 * sigma_ * sigma_) *
                              normal_mass(a_ - 2.0 * sigma_, b_ - 2.0 * sigma_) / mass_;
            return std::max(0.0, m2 - m1 * m1);
        }
        case SizeDistributionKind::bins: {
            double m2 = 0.0;
            for (const SizeBin& b : bins_) {
                const double l = b.lower_m, u = b.upper_m;
                m2 += b.fraction * (l * l + l * u + u * u) / 3.0;
            }
            const double m1 = mean_diameter();
            return std::max(0.0, m2 - m1 * m1);
        }
        case SizeDistributionKind::mono:
            return 0.0;
    }
    return 0.0;
}

double SizeDistribution::min_diameter() const { return lo_; }
double SizeDistribution::max_diameter() const { return hi_; }

std::string SizeDistribution::describe() const {
    switch (kind_) {
        case SizeDistributionKind::truncated_gaussian:
            return "truncated_gaussian(number-based; mean " + um(mu_) + " um, sigma " + um(sigma_) + " um, [" +
                   um(lo_) + ", " + um(hi_) + "] um; mean after truncation " + um(mean_diameter()) + " um)";
        case SizeDistributionKind::lognormal: {
            std::string s = "lognormal(number-based; ";
            if (fitted_) {
                const LognormalFit f = fit_lognormal(d10_, d50_, d90_);
                s += "fitted to d10/d50/d90 = " + um(d10_) + "/" + um(d50_) + "/" + um(d90_) + " um, fit d10/d90 = " +
                     um(f.d10_fit_m) + "/" + um(f.d90_fit_m) + " um; ";
            }
            char buf[96];
            std::snprintf(buf, sizeof buf, "median %s um, sigma(ln d) %.6g, ", um(std::exp(mu_)).c_str(), sigma_);
            s += buf;
            if (lo_ == 0.0 && std::isinf(hi_)) {
                s += "untruncated";
            } else {
                s += "[" + um(lo_) + ", " + (std::isinf(hi_) ? std::string("inf") : um(hi_)) + "] um";
            }
            return s + "; mean " + um(mean_diameter()) + " um)";
        }
        case SizeDistributionKind::bins: {
            std::string s = "bins(" + std::to_string(bins_.size()) + " bins given by " +
                            (basis_ == BinBasis::volume ? "volume" : "number") +
                            ", uniform in diameter within a bin; [" + um(lo_) + ", " + um(hi_) + "] um; number mean " +
                            um(mean_diameter()) + " um)";
            return s;
        }
        case SizeDistributionKind::mono:
            return "mono(" + um(d_mono_) + " um)";
    }
    return "?";
}

}  // namespace tabor::dem
