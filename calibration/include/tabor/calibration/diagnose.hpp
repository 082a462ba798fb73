// Tabor calibration — diagnosing the sim-to-real gap. Where it lies: which observables' matched
// sets fail to meet (pairwise and jointly), the least model discrepancy that would reconcile them,
// where the conflict is least and in which regime the residuals grow. Which effect: each
// candidate unmodelled effect of the campaign's catalogue (data: its switches and extra
// parameters) is re-calibrated and scored by how well the extended model predicts each
// observable from the others (leave-one-observable-out). How far: the joint misfit before and
// after, the shrink, and the held-out predictions against the measurements.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/calibration/calibrate.hpp"
#include "tabor/calibration/campaign.hpp"

namespace tabor::calibration {

/// How one model (the base or an extended one) explains the measurements, from its emulators'
/// predictions at the candidates (uniform prior over the unit cube).
///
/// Per observable j and candidate c the log-likelihood ℓ_j(c) is, for a value z ± σ with model
/// discrepancy δ and emulator variance v, log of the normal density of z about m(c) with
/// s² = σ² + δ² + v, times σ (dimensionless: −0.919 for m = z, v = δ = 0); for an interval
/// [a, b], log P(a ≤ f ≤ b) with f ~ N(m, δ² + v); −∞ where the candidate is ruled out for j (its
/// nearest design point had no readout).
///
/// Held out: lpd_loo_j = log Σ_c e^{ℓ_j(c)} w_{−j}(c) with w_{−j} ∝ exp Σ_{i≠j} ℓ_i, the
/// posterior predictive of observable j given all the others (leave-one-observable-out).
/// In sample: lpd_in_j with w ∝ exp Σ_i ℓ_i. The model's score elpd = Σ_j lpd_loo_j, its
/// effective number of parameters p_loo = Σ_j (lpd_in_j − lpd_loo_j) (Vehtari, Gelman & Gabry,
/// Stat. Comput. 27 (2017) 1413: the optimism of the in-sample fit). elpd already carries the
/// penalty: a parameter that lets the model fit one observable without constraining it from the
/// others spreads that observable's held-out prediction and lowers its lpd_loo.
struct ModelEvaluation {
    double misfit = 0.0;          ///< least joint implausibility over the candidates (the campaign's rule)
    std::size_t argmin = 0;       ///< candidate where it is reached
    std::vector<double> lpd_loo, lpd_in;
    std::vector<double> heldout_mean, heldout_sd;  ///< of observable j's emulated value under w_{−j}
    double elpd = 0.0, p_loo = 0.0;
};

/// preds[j][c], ruled_out[j][c] for observables j and candidates c.
ModelEvaluation evaluate_model(const std::vector<Measurement>& measurements, const std::vector<std::vector<Prediction>>& preds,
                               const std::vector<std::vector<char>>& ruled_out, JointRule rule);

/// The comparison of an extended model with the base: the gain in held-out score and its standard
/// error √(n · var_j(d_j)) over the per-observable differences d_j = lpd_loo_j(effect) −
/// lpd_loo_j(base) (n observables; Vehtari et al. 2017, eq. 24: crude for a handful of them).
/// An infinite gain (one model gives an observable zero density, the other not) has se 0; NaN
/// when both give it zero density.
struct ScoreGain {
    double gain = 0.0, se = 0.0;
};
ScoreGain score_gain(const ModelEvaluation& effect, const ModelEvaluation& base);

struct DiagnoseOptions {
    std::filesystem::path out_dir = "out/diagnosis";
    /// the run cache shared by the base and every effect (empty: the campaign's run.cache_dir, else
    /// OUT/cache)
    std::filesystem::path cache_dir;
    std::vector<std::string> only_effects;  ///< empty: every effect of the catalogue
    int jobs = 1;
    RunFunction run = run_scenario_request;
    bool progress = true;
    /// run nothing: a model whose runs are not all in the cache is skipped (the effect is listed
    /// in effects_skipped; for the base model it is an error). Regenerates a committed diagnosis.
    bool cached_only = false;
    /// Parameter values (physical units, by name) at which each model whose parameters they all
    /// name also reports its emulated joint implausibility (`at_truth`): the self-check's truth.
    std::map<std::string, double> truth;
};

/// Re-calibrate the base model and each effect (resumable: every run is cached), evaluate them,
/// rank the effects and write OUT/diagnosis.json (atomically) and each calibration's
/// OUT/base/calibration.json, OUT/effects/NAME/calibration.json. Returns diagnosis.json. Throws as
/// calibrate() does, ConfigError for an unknown name in only_effects or a model whose runs the
/// scenario reader refuses; with cached_only, NotCachedError when the base model's runs are not
/// cached (an effect whose first wave is not cached is skipped; one whose later refocusing wave
/// is not is reported from the waves before it).
class NotCachedError : public RunsUnavailableError {
public:
    using RunsUnavailableError::RunsUnavailableError;
};
nlohmann::json diagnose(const Campaign& campaign, const DiagnoseOptions& options);

}  // namespace tabor::calibration
