// Tests of tabor::dem::SizeDistribution: sampled moments and quantiles against analytic values
// (tolerances from the sampling standard error), bin fractions, volume->number conversion,
// input validation and bitwise determinism.
#include "tabor/dem/size_distribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace tabor;
using namespace tabor::dem;

namespace {

constexpr int kN = 200000;
constexpr double kUm = 1e-6;

struct Moments {
    double mean, var, m4;  // sample mean, variance, fourth central moment
};

Moments moments(const std::vector<double>& x) {
    double s = 0.0;
    for (double v : x) s += v;
    const double m = s / static_cast<double>(x.size());
    double s2 = 0.0, s4 = 0.0;
    for (double v : x) {
        const double d = v - m;
        s2 += d * d;
        s4 += d * d * d * d;
    }
    const double n = static_cast<double>(x.size());
    return {m, s2 / (n - 1.0), s4 / n};
}

std::vector<double> draw(const SizeDistribution& sd, std::uint64_t seed, int n = kN) {
    std::mt19937_64 rng(seed);
    std::vector<double> x(static_cast<std::size_t>(n));
    for (double& v : x) v = sd.sample_diameter(rng);
    return x;
}

double sample_quantile(std::vector<double> x, double p) {
    const auto k = static_cast<std::size_t>(p * static_cast<double>(x.size()));
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
    return x[k];
}

template <class F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no exception)";
}

}  // namespace

TEST(SizeDistribution, UniformAndMt19937Portable) {
    // The C++ standard fixes the 10000th output of a default-constructed mt19937_64.
    std::mt19937_64 rng;
    rng.discard(9999);
    EXPECT_EQ(rng(), 9981545732273789042ULL);
    std::mt19937_64 r2(7);
    for (int i = 0; i < 1000; ++i) {
        const double u = uniform_open01(r2);
        EXPECT_GT(u, 0.0);
        EXPECT_LT(u, 1.0);
    }
    // u = ((x >> 11) + 0.5) 2^-53: check against the raw draw of an identical engine.
    std::mt19937_64 r3(11), r4(11);
    EXPECT_EQ(uniform_open01(r3), (static_cast<double>(r4() >> 11) + 0.5) * 0x1.0p-53);
}

TEST(SizeDistribution, NormalQuantileInvertsCdf) {
    for (double p : {1e-300, 1e-100, 1e-20, 1e-8, 0.001, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999, 1.0 - 1e-12}) {
        const double x = normal_quantile(p);
        // Compare on the tail side that is accurate: Phi(x) for p <= 0.5, Phi(-x) = 1 - p above.
        if (p <= 0.5) {
            EXPECT_NEAR(normal_cdf(x) / p, 1.0, 1e-13) << "p = " << p;
        } else {
            EXPECT_NEAR(normal_cdf(-x) / (1.0 - p), 1.0, 1e-11) << "p = " << p;
        }
    }
    EXPECT_DOUBLE_EQ(normal_quantile(0.9), kNormalZ90);
    EXPECT_EQ(normal_quantile(0.5), 0.0);
    EXPECT_THROW(normal_quantile(0.0), std::domain_error);
    EXPECT_THROW(normal_quantile(1.0), std::domain_error);
}

TEST(SizeDistribution, TruncatedGaussianSeedStudyMoments) {
    // Seed study (Lupo et al. 2021): N(55 um, (10 um)^2) cut to [25, 95] um.
    const auto sd = SizeDistribution::truncated_gaussian(55 * kUm, 10 * kUm, 25 * kUm, 95 * kUm);
    // Truncated normal on [lo, hi], a = (lo - m)/s, b = (hi - m)/s, Z = Phi(b) - Phi(a):
    //   E[D]   = m + s (phi(a) - phi(b)) / Z
    //   Var[D] = s^2 [1 + (a phi(a) - b phi(b)) / Z - ((phi(a) - phi(b)) / Z)^2]
    // Evaluated here independently of the library with std::erf.
    const double m = 55 * kUm, s = 10 * kUm, a = -3.0, b = 4.0;
    auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); };
    auto Phi = [](double x) { return 0.5 * (1.0 + std::erf(x / std::numbers::sqrt2)); };
    const double Z = Phi(b) - Phi(a);
    const double mean = m + s * (phi(a) - phi(b)) / Z;
    const double r = (phi(a) - phi(b)) / Z;
    const double var = s * s * (1.0 + (a * phi(a) - b * phi(b)) / Z - r * r);
    EXPECT_NEAR(sd.mean_diameter() / mean, 1.0, 1e-13);
    EXPECT_NEAR(sd.diameter_variance() / var, 1.0, 1e-12);
    EXPECT_NEAR(mean / kUm, 55.04304, 1e-4);  // hand value: 55 + 10 * 0.0042980 / 0.9986184

    const auto x = draw(sd, 12345);
    const Moments mo = moments(x);
    // Standard errors: SE(mean) = sqrt(var/N); SE(var) = sqrt((mu4 - var^2)/N). Tolerance 5 SE.
    const double se_mean = std::sqrt(var / kN);
    const double se_var = std::sqrt((mo.m4 - var * var) / kN);
    EXPECT_NEAR(mo.mean, mean, 5.0 * se_mean);
    EXPECT_NEAR(mo.var, var, 5.0 * se_var);
    EXPECT_GE(*std::min_element(x.begin(), x.end()), 25 * kUm);
    EXPECT_LE(*std::max_element(x.begin(), x.end()), 95 * kUm);
    EXPECT_EQ(sd.min_diameter(), 25 * kUm);
    EXPECT_EQ(sd.max_diameter(), 95 * kUm);
    EXPECT_NE(sd.describe().find("truncated_gaussian"), std::string::npos);
}

TEST(SizeDistribution, TruncatedGaussianFarUpperTailWindow) {
    // Window [m + 6 s, m + 7 s]: Phi-based inverse CDF would cancel; the Q-based one must not.
    const double m = 50 * kUm, s = 5 * kUm;
    const auto sd = SizeDistribution::truncated_gaussian(m, s, m + 6 * s, m + 7 * s);
    const auto x = draw(sd, 99, 50000);
    const Moments mo = moments(x);
    EXPECT_NEAR(mo.mean, sd.mean_diameter(), 5.0 * std::sqrt(sd.diameter_variance() / 50000));
    EXPECT_GE(*std::min_element(x.begin(), x.end()), m + 6 * s);
    EXPECT_LE(*std::max_element(x.begin(), x.end()), m + 7 * s);
    // Most mass sits just above the lower cut: mean ~ lo + s/6.
    EXPECT_NEAR((sd.mean_diameter() - (m + 6 * s)) / s, 1.0 / 6.0, 0.03);
}

TEST(SizeDistribution, LognormalFitPa6) {
    const auto f = SizeDistribution::fit_lognormal(25 * kUm, 55 * kUm, 95 * kUm);
    EXPECT_DOUBLE_EQ(f.mu, std::log(55 * kUm));
    EXPECT_NEAR(f.sigma, std::log(95.0 / 25.0) / (2.0 * 1.2815515655446004), 1e-15);
    // The two tail residuals are equal: (ln d10 + ln d90)/2 - ln d50 = ln(sqrt(25*95)/55).
    const double res = std::log(std::sqrt(25.0 * 95.0) / 55.0);
    EXPECT_NEAR(f.residual_ln_d10, res, 1e-12);
    EXPECT_NEAR(f.residual_ln_d90, res, 1e-12);
    EXPECT_NEAR(res, -0.12096, 1e-5);  // ln(48.734/55)
    EXPECT_NEAR(f.d10_fit_m / kUm, 55.0 * std::sqrt(25.0 / 95.0), 1e-9);   // 28.215 um
    EXPECT_NEAR(f.d90_fit_m / kUm, 55.0 * std::sqrt(95.0 / 25.0), 1e-9);   // 107.21 um
}

TEST(SizeDistribution, LognormalSampleQuantilesPa6) {
    // PA6 d10/d50/d90 = 25/55/95 um, untruncated. A lognormal has one shape parameter, so it
    // matches d50 exactly and misses d10/d90 by the fit residual (-12 % in ln d, see above):
    // the samples must reproduce the FITTED quantiles (28.2/55/107.2 um) within sampling error.
    const auto sd = SizeDistribution::lognormal_from_quantiles(25 * kUm, 55 * kUm, 95 * kUm);
    const auto f = SizeDistribution::fit_lognormal(25 * kUm, 55 * kUm, 95 * kUm);
    EXPECT_EQ(sd.min_diameter(), 0.0);
    EXPECT_TRUE(std::isinf(sd.max_diameter()));
    EXPECT_NE(sd.describe().find("untruncated"), std::string::npos);
    EXPECT_NEAR(sd.quantile(0.5) / (55 * kUm), 1.0, 1e-14);
    EXPECT_NEAR(sd.quantile(0.1) / f.d10_fit_m, 1.0, 1e-13);
    EXPECT_NEAR(sd.quantile(0.9) / f.d90_fit_m, 1.0, 1e-13);

    const auto x = draw(sd, 2024);
    for (double p : {0.1, 0.5, 0.9}) {
        const double q = sd.quantile(p);
        // pdf of a lognormal: phi(z) / (d sigma), z = (ln d - mu)/sigma; quantile SE
        // sqrt(p (1 - p) / N) / pdf(q).
        const double z = (std::log(q) - f.mu) / f.sigma;
        const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi) / (q * f.sigma);
        const double se = std::sqrt(p * (1.0 - p) / kN) / pdf;
        EXPECT_NEAR(sample_quantile(x, p), q, 5.0 * se) << "p = " << p;
        if (p != 0.5) {
            // And the measured PA6 value is NOT within sampling error of the fit (known gap).
            const double measured = p < 0.5 ? 25 * kUm : 95 * kUm;
            EXPECT_GT(std::abs(sample_quantile(x, p) - measured), 20.0 * se) << "p = " << p;
        }
    }
    // Mean exp(mu + sigma^2/2) against the sample mean.
    const Moments mo = moments(x);
    EXPECT_NEAR(sd.mean_diameter(), std::exp(f.mu + 0.5 * f.sigma * f.sigma), 1e-18);
    EXPECT_NEAR(mo.mean, sd.mean_diameter(), 5.0 * std::sqrt(sd.diameter_variance() / kN));
}

TEST(SizeDistribution, LognormalTruncated) {
    const auto sd = SizeDistribution::lognormal_from_quantiles(25 * kUm, 55 * kUm, 95 * kUm, 20 * kUm, 150 * kUm);
    const auto x = draw(sd, 5);
    const Moments mo = moments(x);
    EXPECT_GE(*std::min_element(x.begin(), x.end()), 20 * kUm);
    EXPECT_LE(*std::max_element(x.begin(), x.end()), 150 * kUm);
    EXPECT_NEAR(mo.mean, sd.mean_diameter(), 5.0 * std::sqrt(sd.diameter_variance() / kN));
    const double se_var = std::sqrt((mo.m4 - mo.var * mo.var) / kN);
    EXPECT_NEAR(mo.var, sd.diameter_variance(), 5.0 * se_var);
    // Truncated median: F(median) = 0.5 by the library's own cdf.
    EXPECT_NEAR(sd.cdf(sd.quantile(0.5)), 0.5, 1e-12);
}

TEST(SizeDistribution, BinsNumberFractionsReproduced) {
    std::vector<SizeBin> bins = {{10 * kUm, 20 * kUm, 0.2}, {20 * kUm, 40 * kUm, 0.5}, {40 * kUm, 50 * kUm, 0.0},
                                 {60 * kUm, 80 * kUm, 0.3}};
    const auto sd = SizeDistribution::bins(bins, BinBasis::number);
    const auto x = draw(sd, 77);
    std::vector<int> count(bins.size(), 0);
    for (double d : x) {
        bool found = false;
        for (std::size_t i = 0; i < bins.size(); ++i) {
            if (d >= bins[i].lower_m && d <= bins[i].upper_m) {
                ++count[i];
                found = true;
                break;
            }
        }
        EXPECT_TRUE(found) << d;
    }
    for (std::size_t i = 0; i < bins.size(); ++i) {
        const double p = bins[i].fraction;
        const double se = std::sqrt(p * (1.0 - p) / kN);
        EXPECT_NEAR(count[i] / double(kN), p, 5.0 * se + 1e-12) << "bin " << i;
    }
    EXPECT_EQ(count[2], 0);
    // Uniform within a bin: mean 0.2*15 + 0.5*30 + 0.3*70 um.
    EXPECT_NEAR(sd.mean_diameter() / kUm, 0.2 * 15 + 0.5 * 30 + 0.3 * 70, 1e-9);
    const Moments mo = moments(x);
    EXPECT_NEAR(mo.mean, sd.mean_diameter(), 5.0 * std::sqrt(sd.diameter_variance() / kN));
    EXPECT_EQ(sd.min_diameter(), 10 * kUm);
    EXPECT_EQ(sd.max_diameter(), 80 * kUm);
    EXPECT_NEAR(sd.cdf(30 * kUm), 0.2 + 0.25, 1e-12);
}

TEST(SizeDistribution, BinsVolumeToNumberByHand) {
    // Two bins [10, 20] and [20, 40] um, volume fractions 0.5 / 0.5. Number density uniform in d
    // within a bin, so the mean particle volume ∝ <d^3> = (u^4 - l^4) / (4 (u - l)):
    //   bin 1: (20^4 - 10^4) / 40 = 150000 / 40 = 3750 um^3
    //   bin 2: (40^4 - 20^4) / 80 = 2400000 / 80 = 30000 um^3
    // n ∝ 0.5/3750 : 0.5/30000 = 8 : 1  ->  number fractions 8/9, 1/9.
    const auto sd = SizeDistribution::bins({{10 * kUm, 20 * kUm, 0.5}, {20 * kUm, 40 * kUm, 0.5}}, BinBasis::volume);
    ASSERT_EQ(sd.number_bins().size(), 2u);
    EXPECT_NEAR(sd.number_bins()[0].fraction, 8.0 / 9.0, 1e-14);
    EXPECT_NEAR(sd.number_bins()[1].fraction, 1.0 / 9.0, 1e-14);

    // Second hand case: [1, 2] and [2, 3] um with volume fractions 0.25 / 0.75.
    //   <d^3>: (16 - 1)/4 = 3.75 ; (81 - 16)/4 = 16.25
    //   n ∝ 0.25/3.75 = 1/15 ; 0.75/16.25 = 3/65  ->  n1 = (1/15)/(1/15 + 3/65) = 13/22.
    const auto sd2 = SizeDistribution::bins({{1 * kUm, 2 * kUm, 0.25}, {2 * kUm, 3 * kUm, 0.75}}, BinBasis::volume);
    EXPECT_NEAR(sd2.number_bins()[0].fraction, 13.0 / 22.0, 1e-14);
    EXPECT_NEAR(sd2.number_bins()[1].fraction, 9.0 / 22.0, 1e-14);

    // The samples reproduce the volume fractions: sum of d^3 in bin 1 / total -> 0.5.
    const auto x = draw(sd, 3);
    double v1 = 0.0, v = 0.0;
    for (double d : x) {
        v += d * d * d;
        if (d < 20 * kUm) v1 += d * d * d;
    }
    EXPECT_NEAR(v1 / v, 0.5, 0.01);  // ratio estimator; SE about 0.002 at N = 200k
}

TEST(SizeDistribution, Mono) {
    const auto sd = SizeDistribution::mono(50 * kUm);
    std::mt19937_64 a(1), b(1);
    EXPECT_EQ(sd.sample_diameter(a), 50 * kUm);
    b();  // one draw consumed, as for every kind
    EXPECT_EQ(a(), b());
    EXPECT_EQ(sd.mean_diameter(), 50 * kUm);
    EXPECT_EQ(sd.diameter_variance(), 0.0);
    EXPECT_EQ(sd.min_diameter(), sd.max_diameter());
}

TEST(SizeDistribution, DeterministicBitwise) {
    const std::vector<SizeDistribution> all = {
        SizeDistribution::truncated_gaussian(55 * kUm, 10 * kUm, 25 * kUm, 95 * kUm),
        SizeDistribution::lognormal_from_quantiles(25 * kUm, 55 * kUm, 95 * kUm),
        SizeDistribution::bins({{10 * kUm, 20 * kUm, 0.5}, {20 * kUm, 40 * kUm, 0.5}}, BinBasis::volume),
        SizeDistribution::mono(1e-5)};
    for (const auto& sd : all) {
        const auto x = draw(sd, 42, 1000);
        const auto y = draw(sd, 42, 1000);
        EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << sd.describe();
        const auto z = draw(sd, 43, 1000);
        if (sd.kind() != SizeDistributionKind::mono) {
            EXPECT_NE(x, z);
        }
    }
    // Interleaved use of one rng: sample k depends only on draw k.
    const auto& g = all[0];
    std::mt19937_64 r1(9), r2(9);
    r2.discard(5);
    for (int i = 0; i < 5; ++i) g.sample_diameter(r1);
    EXPECT_EQ(g.sample_diameter(r1), g.sample_diameter(r2));
}

TEST(SizeDistribution, ValidationMessagesNameTheKey) {
    EXPECT_EQ(message_of([] { SizeDistribution::truncated_gaussian(55e-6, -1, 25e-6, 95e-6); }),
              "size_distribution.sigma_m must be > 0, got -1");
    EXPECT_NE(message_of([] { SizeDistribution::truncated_gaussian(55e-6, 1e-5, 95e-6, 25e-6); })
                  .find("size_distribution.max_m must be > min_m"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::truncated_gaussian(55e-6, 1e-5, 0.0, 95e-6); })
                  .find("size_distribution.min_m must be > 0"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::truncated_gaussian(55e-6, 1e-6, 1.0, 2.0, "powder.psd"); })
                  .find("powder.psd: window"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::truncated_gaussian(NAN, 1e-6, 1.0, 2.0); })
                  .find("size_distribution.mean_m must be finite"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::lognormal_from_quantiles(55e-6, 25e-6, 95e-6); })
                  .find("size_distribution.d50_m must be > d10_m"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::lognormal(std::log(5e-5), 0.0); })
                  .find("size_distribution.sigma must be > 0"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::bins({}, BinBasis::number); }).find("size_distribution.bins"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::bins({{1e-5, 2e-5, 50.0}, {2e-5, 3e-5, 50.0}}, BinBasis::number); })
                  .find("fractions must sum to 1"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::bins({{1e-5, 2e-5, 0.5}, {1.5e-5, 3e-5, 0.5}}, BinBasis::number); })
                  .find("size_distribution.bins[1].lower_m"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::bins({{1e-5, 2e-5, -0.5}, {2e-5, 3e-5, 1.5}}, BinBasis::number); })
                  .find("size_distribution.bins[0].fraction must be >= 0"),
              std::string::npos);
    EXPECT_NE(message_of([] { SizeDistribution::mono(0.0); }).find("size_distribution.diameter_m must be > 0"),
              std::string::npos);
}
