// Tabor calibration — Gaussian-process emulators of one observable over the scaled parameters
// (the unit cube), built on OpenTURNS' KrigingAlgorithm, and their leave-one-out validation.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

namespace tabor::calibration {

/// Training data of one observable: design points in the unit cube, the mean readout over the
/// seeds run at each point, and the variance of that mean (the seed-to-seed scatter divided by
/// the seed count): the nugget of the emulator at that point.
struct TrainingSet {
    std::vector<std::vector<double>> x;
    std::vector<double> y;
    std::vector<double> noise_variance;
};

/// The emulator at one point: mean and variance of the latent function (the noise not included).
struct Prediction {
    double mean = 0.0;
    double variance = 0.0;
};

/// Leave-one-out validation: each training point predicted by the emulator fitted to the others
/// (the hyperparameters of the full fit kept), standardised error e = (y − m)/√(v + noise).
struct LooValidation {
    std::vector<double> standardised_errors;
    double coverage_2sigma = 0.0;   ///< fraction with |e| ≤ 2
    double rmse = 0.0;              ///< root mean square of y − m (units of the observable)
    double max_abs_standardised = 0.0;
    /// coverage_2sigma ≥ 0.8 and max |e| ≤ 4 (a Gaussian gives 95 % and rarely > 3.5)
    bool passed = false;
};

class Emulator {
public:
    /// Fit: constant trend, squared-exponential (or Matérn 5/2) covariance with one length scale
    /// per parameter, amplitude and length scales by maximum marginal likelihood; the nugget is
    /// the given noise variance. Throws std::invalid_argument for fewer than 3 points or
    /// inconsistent sizes.
    static Emulator fit(const TrainingSet& training);
    Prediction predict(const std::vector<double>& x) const;
    std::vector<Prediction> predict(const std::vector<std::vector<double>>& xs) const;
    LooValidation leave_one_out() const;
    /// covariance model, length scales, amplitude, trend; for calibration.json
    nlohmann::json describe() const;

    Emulator();
    ~Emulator();
    Emulator(Emulator&&) noexcept;
    Emulator& operator=(Emulator&&) noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tabor::calibration
