// Tabor calibration — Gaussian-process emulators (OpenTURNS KrigingAlgorithm) and their
// leave-one-out validation.
//
// Model (Rasmussen & Williams 2006, "Gaussian Processes for Machine Learning", MIT Press, ch. 2
// and §5.4; Santner, Williams & Notz 2003, "The Design and Analysis of Computer Experiments",
// ch. 3 — universal kriging with a constant trend):
//   y_i = f(x_i) + ε_i,   ε_i ~ N(0, τ_i²)  (τ_i² = TrainingSet::noise_variance[i], heteroscedastic)
//   f(x) = β + g(x),      g ~ GP(0, σ² ρ(x, x')),  β with a flat prior (estimated by GLS)
//   squared exponential:  ρ(x, x') = exp(−½ Σ_k r_k²),                 r_k = (x_k − x'_k)/θ_k
//   Matérn 5/2:           ρ(x, x') = (1 + √5 r + 5r²/3) exp(−√5 r),     r = ‖(x − x')/θ‖
// (the OpenTURNS 1.20 conventions of SquaredExponential and MaternModel(ν = 2.5)).
// The outputs are standardised before fitting, ỹ = (y − ȳ)/s_y and τ̃_i² = τ_i²/s_y², and every
// prediction is mapped back: m = ȳ + s_y m̃, v = s_y² ṽ. Because the model is invariant under this
// affine map (σ = s_y σ̃, β = ȳ + s_y β̃), predictions equal those of the same model fitted in the
// original units; only the optimiser's bounds and starting values are expressed in s_y units.

#include "tabor/calibration/emulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <openturns/OT.hxx>

#include "ot_guard.hpp"

namespace tabor::calibration {

namespace {

// Optimisation box for the hyperparameters, in the unit cube and in units of s_y.
constexpr double kScaleLower = 0.01;       // θ_k: below ~1/3 of the spacing of 100 points in 1-D
constexpr double kScaleUpper = 10.0;       // θ_k: 10 × the cube's side, i.e. effectively flat in x_k
constexpr double kAmplitudeLower = 1e-3;   // σ̃: the latent sd down to 0.1 % of the data sd
constexpr double kAmplitudeUpper = 100.0;  // σ̃: large amplitudes occur with long length scales
constexpr double kScaleStart = 0.3;        // first starting point: θ_k = 0.3, σ̃ = 1
constexpr std::size_t kExtraStarts = 3;    // further starting points from a Sobol set (below);
// measured: 3 → 7 extra starts doubles the fit time (5-D, n = 100: 3.3 s → 6.2 s per observable)
// for a gain of ≤ 0.16 in the log-likelihood on the test problems.

enum class Kernel { squared_exponential, matern_5_2 };

const char* kernel_name(Kernel k) {
    return k == Kernel::squared_exponential ? "squared_exponential" : "matern_5_2";
}

OT::CovarianceModel make_kernel(Kernel kernel, const OT::Point& scale, double amplitude) {
    if (kernel == Kernel::squared_exponential) return OT::SquaredExponential(scale, OT::Point(1, amplitude));
    return OT::MaternModel(scale, OT::Point(1, amplitude), 2.5);
}

struct KrigingFit {
    OT::KrigingResult result;
    double log_likelihood = std::numeric_limits<double>::quiet_NaN();
};

/// One OpenTURNS kriging fit with the per-point nugget `noise` (standardised units).
/// optimise = true: scales and amplitude maximise the profile log-likelihood (β at its GLS value)
///   ℓ(θ, σ) = −(n/2) ln 2π − ½ ln det C − ½ (ỹ − β̂1)ᵀ C⁻¹ (ỹ − β̂1),   C = σ²R(θ) + diag(τ̃²)
/// (R&W 2006 eq. 2.30 with the trend of §2.7), by TNC from the model's current parameters.
/// optimise = false: the model's parameters are used as given (only β is re-estimated).
///
/// OpenTURNS 1.20 pitfall (GeneralLinearModelAlgorithm.cxx): whether the amplitude is profiled
/// analytically (σ̂² = ρᵀR⁻¹ρ/(n − p), valid only without noise) is decided in
/// setCovarianceModel(), which runs in the constructor — before setNoise() can be called — and
/// setNoise() does not revisit it. The fit then maximises over C = σ²(R + diag(τ̃²)), i.e. with
/// the nugget silently multiplied by σ². Measured (probe, 20 points, 1-D, τ̃² = 0.25): the returned
/// model says σ = 1.138 yet its variance at a design point is 0.0634, whereas the same model with
/// the stated noise gives 0.0512. Toggling setOptimizeParameters(false) → (true) after setNoise()
/// re-runs setCovarianceModel() with the noise known, so the amplitude becomes an ordinary
/// optimised parameter (then the optimiser works on d + 1 parameters: θ_1..θ_d, σ); the check on
/// the bounds' dimension below guards against this behaviour changing in another version.
KrigingFit fit_kriging(const OT::Sample& x, const OT::Sample& y, const OT::Point& noise,
                       const OT::CovarianceModel& model, bool optimise) {
    const OT::UnsignedInteger dim = x.getDimension();
    OT::KrigingAlgorithm algo(x, y, model, OT::ConstantBasisFactory(dim).build());
    algo.setNoise(noise);
    algo.setOptimizeParameters(false);
    if (optimise) {
        algo.setOptimizeParameters(true);
        if (algo.getOptimizationBounds().getDimension() != dim + 1)
            throw std::runtime_error("Emulator: OpenTURNS did not expose the amplitude as an optimised parameter "
                                     "with a per-point noise (expected d + 1 hyperparameters)");
        OT::Point lower(dim + 1, kScaleLower), upper(dim + 1, kScaleUpper);
        lower[dim] = kAmplitudeLower;
        upper[dim] = kAmplitudeUpper;
        algo.setOptimizationBounds(OT::Interval(lower, upper));
    }
    algo.run();
    KrigingFit fit;
    fit.result = algo.getResult();
    if (optimise) fit.log_likelihood = algo.getOptimizationAlgorithm().getResult().getOptimalValue()[0];
    return fit;
}

struct Candidate {
    Kernel kernel;
    KrigingFit fit;
};

/// Maximum-likelihood fit of one kernel by multi-start TNC: starts at θ_k = 0.3, σ̃ = 1, then at
/// kExtraStarts points of a (d + 1)-D Sobol set mapped log-uniformly to θ_k ∈ [0.05, 2],
/// σ̃ ∈ [0.3, 3]; keeps the highest log-likelihood. (A local optimiser on a multimodal
/// likelihood — R&W 2006 §5.4.1 — needs several starts; these are deterministic.)
Candidate fit_kernel(Kernel kernel, const OT::Sample& x, const OT::Sample& y, const OT::Point& noise) {
    const OT::UnsignedInteger dim = x.getDimension();
    std::vector<std::pair<OT::Point, double>> starts;
    starts.emplace_back(OT::Point(dim, kScaleStart), 1.0);
    const OT::Sample sobol = OT::SobolSequence(dim + 1).generate(kExtraStarts);
    for (OT::UnsignedInteger s = 0; s < kExtraStarts; ++s) {
        OT::Point scale(dim);
        for (OT::UnsignedInteger k = 0; k < dim; ++k)
            scale[k] = std::exp(std::log(0.05) + sobol(s, k) * (std::log(2.0) - std::log(0.05)));
        starts.emplace_back(scale, std::exp(std::log(0.3) + sobol(s, dim) * (std::log(3.0) - std::log(0.3))));
    }
    Candidate best{kernel, {}};
    bool have = false;
    std::string last_error;
    for (const auto& [scale, amplitude] : starts) {
        try {
            KrigingFit fit = fit_kriging(x, y, noise, make_kernel(kernel, scale, amplitude), true);
            if (std::isfinite(fit.log_likelihood) && (!have || fit.log_likelihood > best.fit.log_likelihood)) {
                best.fit = std::move(fit);
                have = true;
            }
        } catch (const OT::Exception& e) {
            last_error = e.what();
        }
    }
    if (!have) throw std::runtime_error("Emulator::fit: every likelihood optimisation failed: " + last_error);
    return best;
}

OT::Sample to_sample(const std::vector<std::vector<double>>& rows, std::size_t dim) {
    OT::Sample sample(rows.size(), dim);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (rows[i].size() != dim) throw std::invalid_argument("Emulator: point of dimension " + std::to_string(rows[i].size()) +
                                                               ", expected " + std::to_string(dim));
        for (std::size_t k = 0; k < dim; ++k) sample(i, k) = rows[i][k];
    }
    return sample;
}

}  // namespace

struct Emulator::Impl {
    TrainingSet training;
    std::size_t dim = 0;
    double y_mean = 0.0, y_scale = 1.0;  // ỹ = (y − y_mean)/y_scale
    Kernel kernel = Kernel::squared_exponential;
    OT::CovarianceModel model;  // fitted, standardised units
    OT::KrigingResult result;
    double log_likelihood = 0.0;  // the optimiser's ℓ, standardised units
    std::vector<std::pair<Kernel, double>> candidates;
    /// Every training output is the same number (an observable the design does not move, e.g. a
    /// readout no parameter acts on): no GP is fitted; see Emulator::fit.
    bool constant = false;
    double constant_variance = 0.0;  // variance of the constant's estimate, 1/Σ(1/τᵢ²)

    OT::Sample x_sample() const { return to_sample(training.x, dim); }
    OT::Sample y_standardised() const {
        OT::Sample y(training.y.size(), 1);
        for (std::size_t i = 0; i < training.y.size(); ++i) y(i, 0) = (training.y[i] - y_mean) / y_scale;
        return y;
    }
    OT::Point noise_standardised() const {
        OT::Point noise(training.noise_variance.size());
        for (std::size_t i = 0; i < noise.getSize(); ++i) noise[i] = training.noise_variance[i] / (y_scale * y_scale);
        return noise;
    }
};

Emulator::Emulator() = default;
Emulator::~Emulator() = default;
Emulator::Emulator(Emulator&&) noexcept = default;
Emulator& Emulator::operator=(Emulator&&) noexcept = default;

/// Fit both kernels (squared exponential and Matérn 5/2, each by maximum likelihood, see
/// fit_kernel) and keep the one with the larger maximised log-likelihood; both have d + 1
/// hyperparameters, so this is also the AIC/BIC choice (R&W 2006 §5.4: model selection by the
/// marginal likelihood). Standardisation: ȳ = mean(y), s_y = sample sd of y (if 0: √mean(τ²), or 1).
/// Throws std::invalid_argument for fewer than 3 points, dim 0, inconsistent sizes, non-finite y
/// or a negative / non-finite noise variance; std::runtime_error if OpenTURNS fails.
Emulator Emulator::fit(const TrainingSet& training) {
    const std::size_t n = training.x.size();
    if (n < 3) throw std::invalid_argument("Emulator::fit: need at least 3 training points");
    if (training.y.size() != n || training.noise_variance.size() != n)
        throw std::invalid_argument("Emulator::fit: x, y and noise_variance must have the same length");
    const std::size_t dim = training.x.front().size();
    if (dim == 0) throw std::invalid_argument("Emulator::fit: points of dimension 0");
    for (std::size_t i = 0; i < n; ++i) {
        if (training.x[i].size() != dim) throw std::invalid_argument("Emulator::fit: points of unequal dimension");
        for (const double v : training.x[i])
            if (!std::isfinite(v)) throw std::invalid_argument("Emulator::fit: non-finite coordinate");
        if (!std::isfinite(training.y[i])) throw std::invalid_argument("Emulator::fit: non-finite y");
        if (!(training.noise_variance[i] >= 0.0) || !std::isfinite(training.noise_variance[i]))
            throw std::invalid_argument("Emulator::fit: noise_variance must be finite and ≥ 0");
    }

    detail::QuietOpenTurns quiet;
    Emulator emulator;
    emulator.impl_ = std::make_unique<Impl>();
    Impl& impl = *emulator.impl_;
    impl.training = training;
    impl.dim = dim;
    impl.y_mean = std::accumulate(training.y.begin(), training.y.end(), 0.0) / static_cast<double>(n);
    double ss = 0.0;
    for (const double v : training.y) ss += (v - impl.y_mean) * (v - impl.y_mean);
    impl.y_scale = std::sqrt(ss / static_cast<double>(n - 1));
    if (!(impl.y_scale > 0.0)) {
        const double mean_noise = std::accumulate(training.noise_variance.begin(), training.noise_variance.end(), 0.0) /
                                  static_cast<double>(n);
        impl.y_scale = mean_noise > 0.0 ? std::sqrt(mean_noise) : 1.0;
    }

    if (ss == 0.0) {
        // Outputs all equal: the maximum-likelihood GP amplitude is 0 and OpenTURNS' optimiser
        // has nothing to fit (it fails on an all-zero standardised sample). The model is then the
        // constant trend alone: m(x) = ȳ, v(x) = the variance of the GLS estimate of the constant,
        // 1/Σ(1/τᵢ²) (0 if any τᵢ = 0), the limit σ → 0 of the predictor below.
        impl.constant = true;
        double precision = 0.0;
        bool exact = false;
        for (const double t : training.noise_variance) {
            if (t == 0.0) exact = true;
            else precision += 1.0 / t;
        }
        impl.constant_variance = exact ? 0.0 : 1.0 / precision;
        return emulator;
    }
    const OT::Sample x = impl.x_sample();
    const OT::Sample y = impl.y_standardised();
    const OT::Point noise = impl.noise_standardised();
    try {
        bool have = false;
        for (const Kernel kernel : {Kernel::squared_exponential, Kernel::matern_5_2}) {
            Candidate c = fit_kernel(kernel, x, y, noise);
            impl.candidates.emplace_back(kernel, c.fit.log_likelihood);
            if (!have || c.fit.log_likelihood > impl.log_likelihood) {
                impl.kernel = kernel;
                impl.result = c.fit.result;
                impl.model = c.fit.result.getCovarianceModel();
                impl.log_likelihood = c.fit.log_likelihood;
                have = true;
            }
        }
    } catch (const OT::Exception& e) {
        throw std::runtime_error(std::string("Emulator::fit: OpenTURNS: ") + e.what());
    }
    return emulator;
}

/// Kriging predictor of the latent f (R&W 2006 eqs. 2.25–2.26 with the explicit-basis terms of
/// eq. 2.42; Santner et al. 2003 §3.2), C = σ²R + diag(τ²), k(x) = σ²ρ(X, x), h = 1:
///   m(x) = β̂ + k(x)ᵀ C⁻¹ (y − β̂ 1),         β̂ = (1ᵀC⁻¹1)⁻¹ 1ᵀC⁻¹y
///   v(x) = σ² − k(x)ᵀ C⁻¹ k(x) + (1 − 1ᵀC⁻¹k(x))² / (1ᵀC⁻¹1)
/// (OT::KrigingResult::getConditionalMean / getConditionalMarginalVariance, on standardised
/// data, mapped back). The noise τ² is not in v; a round-off-negative v is returned as 0.
Prediction Emulator::predict(const std::vector<double>& x) const {
    const auto all = predict(std::vector<std::vector<double>>{x});
    return all.front();
}

std::vector<Prediction> Emulator::predict(const std::vector<std::vector<double>>& xs) const {
    if (!impl_) throw std::logic_error("Emulator::predict: emulator not fitted");
    if (xs.empty()) return {};
    std::vector<Prediction> out(xs.size());
    if (impl_->constant) {
        for (Prediction& p : out) p = {impl_->y_mean, impl_->constant_variance};
        return out;
    }
    detail::QuietOpenTurns quiet;
    const OT::Sample sample = to_sample(xs, impl_->dim);
    try {
        const OT::Sample mean = impl_->result.getConditionalMean(sample);
        const OT::Sample variance = impl_->result.getConditionalMarginalVariance(sample);
        for (std::size_t i = 0; i < xs.size(); ++i) {
            out[i].mean = impl_->y_mean + impl_->y_scale * mean(i, 0);
            out[i].variance = impl_->y_scale * impl_->y_scale * std::max(variance(i, 0), 0.0);
        }
    } catch (const OT::Exception& e) {
        throw std::runtime_error(std::string("Emulator::predict: OpenTURNS: ") + e.what());
    }
    return out;
}

/// Leave-one-out cross-validation (R&W 2006 §5.4.2; Bastos & O'Hagan 2009, Technometrics 51(4),
/// "Diagnostics for Gaussian process emulators"): for each i the kriging predictor of the other
/// n − 1 points, with the covariance hyperparameters (θ, σ) and the standardisation of the full
/// fit kept (β is the GLS estimate of those n − 1 points, as part of the predictor), gives
/// m₋ᵢ, v₋ᵢ at xᵢ and
///   eᵢ = (yᵢ − m₋ᵢ) / √(v₋ᵢ + τᵢ²)           (~ N(0, 1) if the emulator is adequate)
///   coverage = #{|eᵢ| ≤ 2}/n,  rmse = √(Σ (yᵢ − m₋ᵢ)²/n),  max |eᵢ|,
///   passed = coverage ≥ 0.8 and max |eᵢ| ≤ 4.
/// A zero denominator gives eᵢ = 0 for an exact match, ±∞ otherwise.
LooValidation Emulator::leave_one_out() const {
    if (!impl_) throw std::logic_error("Emulator::leave_one_out: emulator not fitted");
    const Impl& impl = *impl_;
    const std::size_t n = impl.training.x.size();
    if (impl.constant) {  // every left-out output equals the constant of the others: eᵢ = 0
        LooValidation loo;
        loo.standardised_errors.assign(n, 0.0);
        loo.coverage_2sigma = 1.0;
        loo.passed = true;
        return loo;
    }
    detail::QuietOpenTurns quiet;
    const OT::Sample x = impl.x_sample();
    const OT::Sample y = impl.y_standardised();
    const OT::Point noise = impl.noise_standardised();
    LooValidation loo;
    loo.standardised_errors.resize(n);
    double sum_sq = 0.0;
    std::size_t inside = 0;
    try {
        for (std::size_t i = 0; i < n; ++i) {
            OT::Sample xi(0, impl.dim), yi(0, 1);
            OT::Point ni;
            for (std::size_t j = 0; j < n; ++j) {
                if (j == i) continue;
                xi.add(x[j]);
                yi.add(y[j]);
                ni.add(noise[j]);
            }
            const KrigingFit fit = fit_kriging(xi, yi, ni, impl.model, false);
            const double m = impl.y_mean + impl.y_scale * fit.result.getConditionalMean(x[i])[0];
            const double v = impl.y_scale * impl.y_scale * std::max(fit.result.getConditionalMarginalVariance(x[i]), 0.0);
            const double residual = impl.training.y[i] - m;
            const double sd = std::sqrt(v + impl.training.noise_variance[i]);
            const double e = residual == 0.0 ? 0.0 : (sd > 0.0 ? residual / sd : std::copysign(std::numeric_limits<double>::infinity(), residual));
            loo.standardised_errors[i] = e;
            sum_sq += residual * residual;
            if (std::abs(e) <= 2.0) ++inside;
            loo.max_abs_standardised = std::max(loo.max_abs_standardised, std::abs(e));
        }
    } catch (const OT::Exception& ex) {
        throw std::runtime_error(std::string("Emulator::leave_one_out: OpenTURNS: ") + ex.what());
    }
    loo.coverage_2sigma = static_cast<double>(inside) / static_cast<double>(n);
    loo.rmse = std::sqrt(sum_sq / static_cast<double>(n));
    loo.passed = loo.coverage_2sigma >= 0.8 && loo.max_abs_standardised <= 4.0;
    return loo;
}

/// JSON summary, in the units of the observable unless said otherwise:
///   covariance_model   "squared_exponential" | "matern_5_2" (formulas at the top of emulator.cpp)
///   length_scales      θ_k in the unit cube;  amplitude  σ (sd of the latent GP, = s_y σ̃)
///   trend_coefficient  β (= ȳ + s_y β̃);  n_points;  y_mean ȳ and y_scale s_y (standardisation)
///   log_likelihood     the optimiser's maximised profile log-likelihood ℓ (see fit_kriging) of
///                      the standardised data ỹ (what OpenTURNS maximised);
///   log_likelihood_original_units = ℓ − n ln s_y (the same density expressed for y);
///   candidates         each kernel tried with its maximised ℓ (standardised).
nlohmann::json Emulator::describe() const {
    if (!impl_) throw std::logic_error("Emulator::describe: emulator not fitted");
    const Impl& impl = *impl_;
    if (impl.constant)
        return {{"covariance_model", "none: every training output is the same"}, {"length_scales", nlohmann::json::array()},
                {"amplitude", 0.0}, {"trend", "constant"}, {"trend_coefficient", impl.y_mean},
                {"trend_variance", impl.constant_variance}, {"n_points", impl.training.x.size()}, {"y_mean", impl.y_mean},
                {"y_scale", impl.y_scale}, {"log_likelihood", nullptr}, {"log_likelihood_original_units", nullptr},
                {"candidates", nlohmann::json::array()}};
    const OT::Point scale = impl.model.getScale();
    std::vector<double> scales(scale.begin(), scale.end());
    const double beta = impl.result.getTrendCoefficients()[0][0];
    nlohmann::json candidates = nlohmann::json::array();
    for (const auto& [kernel, ll] : impl.candidates)
        candidates.push_back({{"covariance_model", kernel_name(kernel)}, {"log_likelihood", ll}});
    const auto n = static_cast<double>(impl.training.x.size());
    return {
        {"covariance_model", kernel_name(impl.kernel)},
        {"length_scales", scales},
        {"amplitude", impl.y_scale * impl.model.getAmplitude()[0]},
        {"trend", "constant"},
        {"trend_coefficient", impl.y_mean + impl.y_scale * beta},
        {"n_points", impl.training.x.size()},
        {"y_mean", impl.y_mean},
        {"y_scale", impl.y_scale},
        {"log_likelihood", impl.log_likelihood},
        {"log_likelihood_original_units", impl.log_likelihood - n * std::log(impl.y_scale)},
        {"candidates", candidates},
    };
}

}  // namespace tabor::calibration
