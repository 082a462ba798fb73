// Tabor calibration — tests of the Gaussian-process emulator on functions with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tabor/calibration/design.hpp"
#include "tabor/calibration/emulator.hpp"
#include "calibration_test_support.hpp"

using namespace tabor::calibration;
using tabor::calibration::testing::PortableNormal;
using tabor::calibration::testing::Stopwatch;

namespace {

/// Branin–Hoo function (Branin 1972, "Widely convergent method for finding multiple solutions of
/// simultaneous nonlinear equations", IBM J. Res. Dev. 16(5); in the form of Dixon & Szegö 1978,
/// "Towards Global Optimisation 2", and of Surjanovic & Bingham, Virtual Library of Simulation
/// Experiments, https://www.sfu.ca/~ssurjano/branin.html):
///   f(x1, x2) = a (x2 − b x1² + c x1 − r)² + s (1 − t) cos x1 + s,
///   a = 1, b = 5.1/(4π²), c = 5/π, r = 6, s = 10, t = 1/(8π),  x1 ∈ [−5, 10], x2 ∈ [0, 15];
/// here on the unit cube: x1 = −5 + 15 u0, x2 = 15 u1. Range ≈ [0.398, 308].
double branin(const std::vector<double>& u) {
    const double pi = std::numbers::pi;
    const double x1 = -5.0 + 15.0 * u[0], x2 = 15.0 * u[1];
    const double b = 5.1 / (4.0 * pi * pi), c = 5.0 / pi, t = 1.0 / (8.0 * pi);
    const double q = x2 - b * x1 * x1 + c * x1 - 6.0;
    return q * q + 10.0 * (1.0 - t) * std::cos(x1) + 10.0;
}

std::string join(const std::vector<double>& v) {
    std::ostringstream out;
    out.precision(3);
    for (std::size_t i = 0; i < v.size(); ++i) out << (i ? " " : "") << v[i];
    return out.str();
}

/// Squared-exponential and Matérn-5/2 correlations as documented in emulator.cpp.
double correlation(const std::string& model, const std::vector<double>& a, const std::vector<double>& b,
                   const std::vector<double>& theta) {
    double r2 = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) r2 += (a[k] - b[k]) * (a[k] - b[k]) / (theta[k] * theta[k]);
    if (model == "squared_exponential") return std::exp(-0.5 * r2);
    const double r = std::sqrt(r2), s5 = std::sqrt(5.0);
    return (1.0 + s5 * r + 5.0 * r2 / 3.0) * std::exp(-s5 * r);
}

/// Dense Cholesky factorisation A = L Lᵀ and solves, for the closed-form check (n ≤ ~50).
struct Cholesky {
    std::size_t n;
    std::vector<double> l;  // row-major lower triangle
    explicit Cholesky(const std::vector<std::vector<double>>& a) : n(a.size()), l(n * n, 0.0) {
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j <= i; ++j) {
                double s = a[i][j];
                for (std::size_t k = 0; k < j; ++k) s -= l[i * n + k] * l[j * n + k];
                if (i == j) {
                    if (!(s > 0.0)) throw std::runtime_error("Cholesky: not positive definite");
                    l[i * n + i] = std::sqrt(s);
                } else {
                    l[i * n + j] = s / l[j * n + j];
                }
            }
    }
    std::vector<double> solve(std::vector<double> b) const {  // A⁻¹ b
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t k = 0; k < i; ++k) b[i] -= l[i * n + k] * b[k];
            b[i] /= l[i * n + i];
        }
        for (std::size_t i = n; i-- > 0;) {
            for (std::size_t k = i + 1; k < n; ++k) b[i] -= l[k * n + i] * b[k];
            b[i] /= l[i * n + i];
        }
        return b;
    }
    double log_det() const {
        double s = 0.0;
        for (std::size_t i = 0; i < n; ++i) s += 2.0 * std::log(l[i * n + i]);
        return s;
    }
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

}  // namespace

// Branin, 30-point Sobol design, noise sd 1 (variance 1, i.e. ≈ 2 % of the output's sd ≈ 51 —
// "small"). Held-out check: 200 further Sobol points (indices 30…229, so none is a training
// point); the fraction of noise-free true values inside m ± 2σ, σ² = v + τ², must be ≥ 0.90.
// Reason for 0.90: a calibrated Gaussian predictive gives P(|Z| ≤ 2) = 0.954; with 200 correlated
// held-out points and hyperparameters estimated from 30 points some under-coverage is normal, and
// 0.90 is the level below which the emulator's σ would be misleading for history matching
// (the I ≤ 3 cut-off relies on σ not being too small). LOO: `passed` (coverage ≥ 0.8, max |e| ≤ 4).
TEST(Emulator, BraninHeldOutCoverageAndLeaveOneOut) {
    const double noise_var = 1.0;
    TrainingSet training;
    training.x = sobol_points(30, 2);
    PortableNormal normal(20240501);
    for (const auto& x : training.x) {
        training.y.push_back(branin(x) + std::sqrt(noise_var) * normal());
        training.noise_variance.push_back(noise_var);
    }
    Stopwatch fit_clock;
    const Emulator emulator = Emulator::fit(training);
    const double fit_s = fit_clock.seconds();
    const auto held = sobol_points(200, 2, 30);
    Stopwatch predict_clock;
    const auto predictions = emulator.predict(held);
    const double predict_s = predict_clock.seconds();
    std::size_t inside = 0;
    double max_z = 0.0, sum_sq = 0.0;
    for (std::size_t i = 0; i < held.size(); ++i) {
        const double truth = branin(held[i]);
        const double sigma = std::sqrt(predictions[i].variance + noise_var);
        const double z = (truth - predictions[i].mean) / sigma;
        if (std::abs(z) <= 2.0) ++inside;
        max_z = std::max(max_z, std::abs(z));
        sum_sq += (truth - predictions[i].mean) * (truth - predictions[i].mean);
    }
    const double coverage = static_cast<double>(inside) / static_cast<double>(held.size());
    Stopwatch loo_clock;
    const LooValidation loo = emulator.leave_one_out();
    const double loo_s = loo_clock.seconds();
    std::cout << "[Branin] describe: " << emulator.describe().dump() << "\n"
              << "[Branin] held-out coverage(|z|<=2) = " << coverage << ", max |z| = " << max_z
              << ", held-out rmse = " << std::sqrt(sum_sq / static_cast<double>(held.size())) << "\n"
              << "[Branin] LOO e = " << join(loo.standardised_errors) << "\n"
              << "[Branin] LOO coverage = " << loo.coverage_2sigma << ", rmse = " << loo.rmse
              << ", max|e| = " << loo.max_abs_standardised << ", passed = " << loo.passed << "\n"
              << "[Branin] time: fit " << fit_s << " s, predict(200) " << predict_s << " s, LOO " << loo_s << " s\n";
    RecordProperty("held_out_coverage", std::to_string(coverage));
    RecordProperty("loo_coverage", std::to_string(loo.coverage_2sigma));
    RecordProperty("loo_max_abs_e", std::to_string(loo.max_abs_standardised));
    RecordProperty("loo_errors", join(loo.standardised_errors));
    EXPECT_GE(coverage, 0.90);
    EXPECT_TRUE(loo.passed);
    EXPECT_EQ(loo.standardised_errors.size(), 30u);
}

// 1-D smooth function f(x) = sin(2πx) on 12 equally spaced points in [0, 1] (ends included),
// essentially noise-free (τ² = 1e-10, τ = 1e-5: a numerical nugget). Accuracy required: max
// |m − f| ≤ 1e-3 (0.1 % of the amplitude) on a 201-point grid. Reason: a GP with a smooth kernel
// and ≥ 5 points per half-period reproduces an analytic function to far better than 1e-3 (the
// measured error is printed); 1e-3 is well below the noise of any DEM readout it will emulate, so
// a failure means a broken fit (e.g. length scale stuck at a bound), not a marginal one.
// Also: the predictive sd is honest — the true error is within 3√v + 3τ at every grid point.
TEST(Emulator, OneDimensionalSineReproduced) {
    TrainingSet training;
    const std::size_t n = 12;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i) / static_cast<double>(n - 1);
        training.x.push_back({x});
        training.y.push_back(std::sin(2.0 * std::numbers::pi * x));
        training.noise_variance.push_back(1e-10);
    }
    const Emulator emulator = Emulator::fit(training);
    double max_err = 0.0, max_ratio = 0.0;
    for (int i = 0; i <= 200; ++i) {
        const double x = i / 200.0;
        const Prediction p = emulator.predict(std::vector<double>{x});
        const double err = std::abs(p.mean - std::sin(2.0 * std::numbers::pi * x));
        max_err = std::max(max_err, err);
        max_ratio = std::max(max_ratio, err / (3.0 * std::sqrt(p.variance) + 3.0e-5));
    }
    const LooValidation loo = emulator.leave_one_out();
    std::cout << "[sin] describe: " << emulator.describe().dump() << "\n"
              << "[sin] max |m - f| on 201 points = " << max_err
              << ", max err/(3 sd + 3 tau) = " << max_ratio << "\n"
              << "[sin] LOO e = " << join(loo.standardised_errors) << " passed = " << loo.passed << "\n";
    RecordProperty("max_abs_error", std::to_string(max_err));
    EXPECT_LE(max_err, 1e-3);
    EXPECT_LE(max_ratio, 1.0);
}

// Pure noise: y_i = c + τ z_i, c = 2, τ = 0.1, 30 Sobol points in 2-D, noise_variance = τ².
// Bounds that hold for the exact posterior with nugget τ² whatever σ and θ the optimiser picks
// (a sanity check of the noise handling; the sharp check of the per-point nugget is
// HeteroscedasticNuggetMatchesClosedForm below):
//   v(x_i) ≥ τ²/n   — with g ≡ 0 the posterior variance of f = β is (1ᵀC⁻¹1)⁻¹ = τ²/n, and adding a
//                     GP component with positive prior variance cannot lower a posterior variance
//                     (posterior precision = prior precision + data precision, Loewner order);
//   v(x_i) ≤ τ²     — y_i alone gives f(x_i) a posterior variance τ² (β flat ⇒ f(x_i) flat a priori),
//                     and conditioning on more data cannot raise it.
// Relative slack 1e-6 for round-off (OpenTURNS adds a 1e-12 nugget factor to the kernel).
// The mean is only printed, not asserted: the maximum-likelihood σ̂ need not be ~0 for one noise
// realisation (the optimiser may find spurious structure), and for σ̂ > 0 there is no bound on
// |m − c| as sharp as the τ/√n of the constant-only model that would not be a guess.
TEST(Emulator, PureNoiseVarianceBounds) {
    const double c = 2.0, tau = 0.1;
    TrainingSet training;
    training.x = sobol_points(30, 2);
    PortableNormal normal(7);
    for (std::size_t i = 0; i < training.x.size(); ++i) {
        training.y.push_back(c + tau * normal());
        training.noise_variance.push_back(tau * tau);
    }
    const Emulator emulator = Emulator::fit(training);
    const auto predictions = emulator.predict(training.x);
    const double n = static_cast<double>(training.x.size());
    double v_min = 1e300, v_max = 0.0, sum_sq = 0.0;
    for (const auto& p : predictions) {
        v_min = std::min(v_min, p.variance);
        v_max = std::max(v_max, p.variance);
        sum_sq += (p.mean - c) * (p.mean - c);
    }
    std::cout << "[noise] describe: " << emulator.describe().dump() << "\n"
              << "[noise] v at design in [" << v_min << ", " << v_max << "], bounds [" << tau * tau / n << ", "
              << tau * tau << "], rms(m - c) = " << std::sqrt(sum_sq / n) << " (tau/sqrt(n) = " << tau / std::sqrt(n)
              << ")\n";
    EXPECT_GE(v_min, tau * tau / n * (1.0 - 1e-6));
    EXPECT_LE(v_max, tau * tau * (1.0 + 1e-6));
}

// Heteroscedastic nugget, checked against an independent closed-form computation: with the
// hyperparameters reported by describe(), the kriging equations (R&W 2006 eqs. 2.25–2.26, 2.42;
// see emulator.cpp) with C = σ²R + diag(τ_i²) must reproduce predict() and the reported
// log-likelihood ℓ = −(n/2) ln 2π − ½ ln det C − ½ rᵀC⁻¹r, r = y − β̂1. τ_i² spans a factor 100
// (0.0004 … 0.04), so a nugget that were homoscedastic or scaled would not match.
// Tolerances: β, ℓ and m to 1e-8 relative (double round-off through two Cholesky factorisations of
// a 20 × 20 matrix with condition number ≲ 1e6 is ~1e-10; describe() carries full double precision;
// OpenTURNS adds a relative 1e-12 nugget to the kernel). v is a difference of terms of size σ², so
// its round-off scales with σ², not with v (near a design point v ≪ σ²): |Δv| ≤ 1e-8 σ².
TEST(Emulator, HeteroscedasticNuggetMatchesClosedForm) {
    TrainingSet training;
    training.x = sobol_points(20, 2);
    PortableNormal normal(99);
    for (std::size_t i = 0; i < training.x.size(); ++i) {
        const auto& x = training.x[i];
        const double tau2 = 0.0004 * std::pow(100.0, x[0]);  // 0.0004 … 0.04 across the cube
        training.y.push_back(std::sin(3.0 * x[0]) + x[1] * x[1] + std::sqrt(tau2) * normal());
        training.noise_variance.push_back(tau2);
    }
    const Emulator emulator = Emulator::fit(training);
    const nlohmann::json d = emulator.describe();
    const std::string model = d["covariance_model"];
    const std::vector<double> theta = d["length_scales"];
    const double sigma = d["amplitude"];
    const double beta_reported = d["trend_coefficient"];
    const std::size_t n = training.x.size();
    std::vector<std::vector<double>> cov(n, std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
            cov[i][j] = sigma * sigma * correlation(model, training.x[i], training.x[j], theta) +
                        (i == j ? training.noise_variance[i] : 0.0);
    const Cholesky chol(cov);
    const std::vector<double> ones(n, 1.0);
    const std::vector<double> c_inv_1 = chol.solve(ones);
    const double one_c_one = dot(ones, c_inv_1);
    const double beta = dot(c_inv_1, training.y) / one_c_one;
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = training.y[i] - beta;
    const std::vector<double> c_inv_r = chol.solve(r);
    const double ll = -0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi) - 0.5 * chol.log_det() -
                      0.5 * dot(r, c_inv_r);
    EXPECT_NEAR(beta, beta_reported, 1e-8 * std::max(1.0, std::abs(beta)));
    EXPECT_NEAR(ll, d["log_likelihood_original_units"].get<double>(), 1e-8 * std::max(1.0, std::abs(ll)));

    const auto probes = sobol_points(10, 2, 100);
    std::vector<std::vector<double>> points = probes;
    points.push_back(training.x[3]);  // at a design point as well
    const auto predictions = emulator.predict(points);
    double max_rel_mean = 0.0, max_var_over_s2 = 0.0;
    for (std::size_t p = 0; p < points.size(); ++p) {
        std::vector<double> k(n);
        for (std::size_t i = 0; i < n; ++i) k[i] = sigma * sigma * correlation(model, training.x[i], points[p], theta);
        const std::vector<double> c_inv_k = chol.solve(k);
        const double mean = beta + dot(k, c_inv_r);
        const double u = 1.0 - dot(ones, c_inv_k);
        const double var = sigma * sigma - dot(k, c_inv_k) + u * u / one_c_one;
        max_rel_mean = std::max(max_rel_mean, std::abs(mean - predictions[p].mean) / std::max(1.0, std::abs(mean)));
        max_var_over_s2 = std::max(max_var_over_s2, std::abs(var - predictions[p].variance) / (sigma * sigma));
        EXPECT_NEAR(predictions[p].mean, mean, 1e-8 * std::max(1.0, std::abs(mean)));
        EXPECT_NEAR(predictions[p].variance, var, 1e-8 * sigma * sigma);
    }
    std::cout << "[hetero] describe: " << d.dump() << "\n[hetero] hand ll = " << ll << ", max rel diff mean "
              << max_rel_mean << ", max |dv|/sigma^2 " << max_var_over_s2 << "\n";
}

TEST(Emulator, RejectsBadInput) {
    TrainingSet two{{{0.1}, {0.9}}, {1.0, 2.0}, {0.0, 0.0}};
    EXPECT_THROW((void)Emulator::fit(two), std::invalid_argument);
    TrainingSet mismatch{{{0.1}, {0.5}, {0.9}}, {1.0, 2.0}, {0.0, 0.0, 0.0}};
    EXPECT_THROW((void)Emulator::fit(mismatch), std::invalid_argument);
    TrainingSet negative{{{0.1}, {0.5}, {0.9}}, {1.0, 2.0, 3.0}, {0.0, -1.0, 0.0}};
    EXPECT_THROW((void)Emulator::fit(negative), std::invalid_argument);
    TrainingSet ragged{{{0.1}, {0.5, 0.5}, {0.9}}, {1.0, 2.0, 3.0}, {0.0, 0.0, 0.0}};
    EXPECT_THROW((void)Emulator::fit(ragged), std::invalid_argument);
    const Emulator unfitted;
    EXPECT_THROW((void)unfitted.predict(std::vector<double>{0.5}), std::logic_error);
    TrainingSet ok{{{0.1}, {0.5}, {0.9}}, {1.0, 2.0, 1.5}, {0.01, 0.01, 0.01}};
    const Emulator e = Emulator::fit(ok);
    EXPECT_THROW((void)e.predict(std::vector<double>{0.5, 0.5}), std::invalid_argument);
}

// Outputs that the design does not move (a readout no parameter acts on): the emulator is the
// constant trend alone. Reference: the GLS estimate of a constant from independent noisy values,
// β̂ = Σ(yᵢ/τᵢ²)/Σ(1/τᵢ²) with variance 1/Σ(1/τᵢ²) (every yᵢ equal: β̂ = y), the σ → 0 limit of
// the kriging predictor (R&W 2006 eq. 2.42).
TEST(Emulator, ConstantOutputsGiveTheConstant) {
    TrainingSet t{{{0.1, 0.2}, {0.5, 0.9}, {0.9, 0.4}, {0.3, 0.6}}, {1.4e-10, 1.4e-10, 1.4e-10, 1.4e-10}, {1e-22, 1e-22, 2e-22, 4e-22}};
    const Emulator e = Emulator::fit(t);
    const double v = 1.0 / (1e22 + 1e22 + 0.5e22 + 0.25e22);
    for (const auto& x : std::vector<std::vector<double>>{{0.0, 0.0}, {0.5, 0.9}, {1.0, 0.3}}) {
        const Prediction p = e.predict(x);
        EXPECT_EQ(p.mean, 1.4e-10);
        EXPECT_NEAR(p.variance, v, 1e-12 * v);
    }
    const LooValidation loo = e.leave_one_out();
    EXPECT_TRUE(loo.passed);
    EXPECT_EQ(loo.max_abs_standardised, 0.0);
    EXPECT_EQ(e.describe().at("trend_coefficient").get<double>(), 1.4e-10);
    // noise-free: the constant is known exactly
    TrainingSet exact{{{0.1}, {0.5}, {0.9}}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    const Prediction p = Emulator::fit(exact).predict(std::vector<double>{0.3});
    EXPECT_EQ(p.mean, 0.0);
    EXPECT_EQ(p.variance, 0.0);
}
