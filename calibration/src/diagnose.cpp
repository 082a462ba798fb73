// The gap diagnosis (diagnose.hpp).
#include "tabor/calibration/diagnose.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "tabor/calibration/analysis.hpp"
#include "tabor/calibration/design.hpp"
#include "tabor/core/config.hpp"
#include "tabor/core/files.hpp"
#include "tabor/core/stderr_log.hpp"

namespace tabor::calibration {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLogSqrt2Pi = 0.91893853320467274178;

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

/// log Σ exp(a_i), −∞ for an empty or all −∞ list.
double log_sum_exp(const std::vector<double>& a) {
    double m = -kInf;
    for (double x : a) m = std::max(m, x);
    if (!std::isfinite(m)) return -kInf;
    double s = 0.0;
    for (double x : a) s += std::exp(x - m);
    return m + std::log(s);
}

/// log P(a ≤ f ≤ b) for f ~ N(m, t²) (t = 0: 0 inside, −∞ outside).
double log_interval_probability(double a, double b, double m, double t) {
    if (!(t > 0.0)) return (m >= a && m <= b) ? 0.0 : -kInf;
    const double pa = 0.5 * std::erfc(-(a - m) / (t * std::sqrt(2.0)));
    const double pb = 0.5 * std::erfc(-(b - m) / (t * std::sqrt(2.0)));
    const double p = pb - pa;
    if (p > 1e-300) return std::log(p);
    // far outside: the log of the nearer tail, from its asymptotic form
    const double d = m < a ? (a - m) / t : (m - b) / t;
    return -0.5 * d * d - std::log(d) - kLogSqrt2Pi;
}

/// ℓ_j(c) of evaluate_model().
double log_likelihood(const Measurement& z, const Prediction& p) {
    const double v = std::max(0.0, p.variance) + z.discrepancy_sd * z.discrepancy_sd;
    if (z.interval) return log_interval_probability(z.lower, z.upper, p.mean, std::sqrt(v));
    const double s2 = z.sd * z.sd + v;
    const double e = z.value - p.mean;
    return 0.5 * std::log(z.sd * z.sd / s2) - 0.5 * e * e / s2 - kLogSqrt2Pi;
}

/// (z − m) over the combined sd; for an interval the signed distance to it (0 inside).
double standardised_residual(const Measurement& z, double mean, double model_variance) {
    const double v = model_variance + z.discrepancy_sd * z.discrepancy_sd;
    if (z.interval) {
        const double d = mean < z.lower ? z.lower - mean : (mean > z.upper ? z.upper - mean : 0.0);
        return d == 0.0 ? 0.0 : d / std::sqrt(std::max(v, 1e-300));
    }
    return (z.value - mean) / std::sqrt(z.sd * z.sd + v);
}

std::vector<Measurement> measurements_of(const Campaign& c) {
    std::vector<Measurement> m;
    for (const Observable& o : c.observables) m.push_back(o.measurement);
    return m;
}

/// A model's emulators rebuilt from its calibration.json (the design and each point's seed
/// values), with their predictions at the candidates and the regions ruled out.
struct Fitted {
    std::vector<std::vector<double>> points, candidates;
    std::vector<ObservableData> data;
    std::vector<Emulator> emulators;
    std::vector<std::vector<Prediction>> preds;
    std::vector<std::vector<char>> ruled_out;
};

Fitted refit(const Campaign& c, const nlohmann::json& cal) {
    Fitted f;
    for (const auto& p : cal.at("design_points")) f.points.push_back(p.at("unit").get<std::vector<double>>());
    f.candidates = sobol_points(static_cast<std::size_t>(c.design.candidates), c.parameters.size(), 4096);
    for (const Observable& ob : c.observables) {
        std::vector<std::vector<double>> values;
        for (const auto& p : cal.at("design_points")) values.push_back(p.at("observed").at(ob.name).get<std::vector<double>>());
        f.data.push_back(assemble_observable(f.points, std::move(values)));
        if (f.data.back().train.x.size() < 3)
            throw std::runtime_error(fmt::format("observable '{}' has a readout at only {} design points (3 needed)", ob.name, f.data.back().train.x.size()));
        f.emulators.push_back(Emulator::fit(f.data.back().train));
        f.preds.push_back(f.emulators.back().predict(f.candidates));
        f.ruled_out.push_back(no_readout_region(f.candidates, f.points, f.data.back()));
    }
    return f;
}

}  // namespace

ModelEvaluation evaluate_model(const std::vector<Measurement>& measurements, const std::vector<std::vector<Prediction>>& preds,
                               const std::vector<std::vector<char>>& ruled_out, JointRule rule) {
    const std::size_t n = measurements.size();
    if (n == 0 || preds.size() != n || ruled_out.size() != n) throw std::invalid_argument("evaluate_model: one prediction row and one ruled-out row per measurement");
    const std::size_t nc = preds[0].size();
    ModelEvaluation ev;
    std::vector<std::vector<double>> ll(n, std::vector<double>(nc));
    std::vector<double> total(nc, 0.0);
    ev.misfit = kInf;
    for (std::size_t c = 0; c < nc; ++c) {
        std::vector<double> per(n);
        for (std::size_t j = 0; j < n; ++j) {
            ll[j][c] = ruled_out[j][c] ? -kInf : log_likelihood(measurements[j], preds[j][c]);
            per[j] = ruled_out[j][c] ? kInf : implausibility(measurements[j], preds[j][c]);
            total[c] += ll[j][c];
        }
        const double joint = joint_implausibility(per, rule);
        if (joint < ev.misfit) ev.misfit = joint, ev.argmin = c;
    }
    const double lse_all = log_sum_exp(total);
    std::vector<double> a(nc), b(nc);
    for (std::size_t j = 0; j < n; ++j) {
        // others: Σ_{i≠j} ℓ_i, summed afresh (total − ℓ_j is NaN where ℓ_j = −∞)
        for (std::size_t c = 0; c < nc; ++c) {
            double others = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                if (i != j) others += ll[i][c];
            a[c] = others;
            b[c] = others + ll[j][c];
        }
        const double lse_others = log_sum_exp(a);
        ev.lpd_loo.push_back(std::isfinite(lse_others) ? log_sum_exp(b) - lse_others : -kInf);
        for (std::size_t c = 0; c < nc; ++c) b[c] = total[c] + ll[j][c];
        ev.lpd_in.push_back(std::isfinite(lse_all) ? log_sum_exp(b) - lse_all : -kInf);
        // the held-out prediction: mean and sd of the emulated value under w_{−j} (candidates
        // ruled out for j left out)
        double wsum = 0.0, m1 = 0.0, m2 = 0.0;
        if (std::isfinite(lse_others))
            for (std::size_t c = 0; c < nc; ++c) {
                if (ruled_out[j][c]) continue;
                const double w = std::exp(a[c] - lse_others);
                wsum += w;
                m1 += w * preds[j][c].mean;
                m2 += w * (std::max(0.0, preds[j][c].variance) + preds[j][c].mean * preds[j][c].mean);
            }
        const double mean = wsum > 0.0 ? m1 / wsum : std::numeric_limits<double>::quiet_NaN();
        ev.heldout_mean.push_back(mean);
        ev.heldout_sd.push_back(wsum > 0.0 ? std::sqrt(std::max(0.0, m2 / wsum - mean * mean)) : std::numeric_limits<double>::quiet_NaN());
    }
    ev.elpd = std::accumulate(ev.lpd_loo.begin(), ev.lpd_loo.end(), 0.0);
    ev.p_loo = 0.0;
    for (std::size_t j = 0; j < n; ++j) ev.p_loo += ev.lpd_in[j] - ev.lpd_loo[j];
    if (!std::isfinite(ev.p_loo)) ev.p_loo = std::numeric_limits<double>::quiet_NaN();
    return ev;
}

ScoreGain score_gain(const ModelEvaluation& effect, const ModelEvaluation& base) {
    ScoreGain g;
    const std::size_t n = base.lpd_loo.size();
    std::vector<double> d(n);
    for (std::size_t j = 0; j < n; ++j) d[j] = effect.lpd_loo[j] - base.lpd_loo[j];
    g.gain = std::accumulate(d.begin(), d.end(), 0.0);
    if (std::isinf(g.gain)) {  // one model predicts an observable the other cannot reach at all
        g.se = 0.0;
        return g;
    }
    if (!std::isfinite(g.gain)) {
        g.se = std::numeric_limits<double>::quiet_NaN();
        return g;
    }
    const double m = g.gain / static_cast<double>(n);
    double v = 0.0;
    for (double x : d) v += (x - m) * (x - m);
    g.se = n > 1 ? std::sqrt(static_cast<double>(n) * v / static_cast<double>(n - 1)) : 0.0;
    return g;
}

namespace {

/// One model of the diagnosis: its campaign, calibration.json, emulators and evaluation.
struct Model {
    std::string name;
    Campaign campaign;
    nlohmann::json calibration;
    Fitted fit;
    ModelEvaluation eval;
    double wall_time_s = 0.0;
};

/// The held-out predictions, misfit and cost of a model, for diagnosis.json.
/// The model's emulated implausibilities at given parameter values (physical units, by name):
/// null unless every parameter of the model is named. A point outside a parameter's range is
/// clamped to it (the emulators are fitted on the unit cube).
nlohmann::json at_point(const Model& m, const std::map<std::string, double>& values) {
    const Campaign& c = m.campaign;
    std::vector<double> u;
    for (const Parameter& p : c.parameters) {
        const auto it = values.find(p.name);
        if (it == values.end()) return nullptr;
        u.push_back(std::clamp(p.scale.to_unit(it->second), 0.0, 1.0));
    }
    std::vector<double> per;
    nlohmann::json obs = nlohmann::json::object();
    for (std::size_t j = 0; j < c.observables.size(); ++j) {
        const Prediction p = m.fit.emulators[j].predict(u);
        per.push_back(implausibility(c.observables[j].measurement, p));
        obs[c.observables[j].name] = {{"mean", p.mean}, {"sd", std::sqrt(std::max(0.0, p.variance))}, {"implausibility", finite_or_null(per.back())}};
    }
    const double joint = joint_implausibility(per, c.design.joint_rule);
    return {{"parameters", values}, {"joint_implausibility", finite_or_null(joint)}, {"observables", obs}};
}

/// The best match among the runs themselves, no emulator: each design point's readouts (the mean
/// over its seeds, with the variance of that mean, 0 for one seed, in place of an emulator's)
/// against the measurements, joined by the campaign's rule. A point without a readout of an
/// observable (no heap, no strength plateau) is ruled out for it. Beside the emulated misfit it
/// says whether a match was run or only emulated between runs.
nlohmann::json run_match_json(const Model& m) {
    const Campaign& c = m.campaign;
    double best = kInf;
    nlohmann::json at = nullptr, observed = nullptr;
    std::size_t n_points = 0;
    for (const auto& p : m.calibration.at("design_points")) {
        ++n_points;
        std::vector<double> per;
        nlohmann::json obs = nlohmann::json::object();
        for (const Observable& o : c.observables) {
            const std::vector<double> v = p.at("observed").at(o.name).get<std::vector<double>>();
            if (v.empty()) {
                per.push_back(kInf);
                obs[o.name] = nullptr;
                continue;
            }
            double mean = 0.0, var = 0.0;
            for (double x : v) mean += x / static_cast<double>(v.size());
            for (double x : v) var += (x - mean) * (x - mean);
            var = v.size() > 1 ? var / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()) : 0.0;
            per.push_back(implausibility(o.measurement, {mean, var}));
            obs[o.name] = {{"mean", mean}, {"implausibility", finite_or_null(per.back())}};
        }
        const double joint = joint_implausibility(per, c.design.joint_rule);
        if (joint < best || at.is_null()) {
            best = joint;
            at = p.at("parameters");
            observed = obs;
        }
    }
    return {{"least_joint_implausibility", finite_or_null(best)}, {"at", at}, {"observed", observed}, {"design_points", n_points},
            {"matched", best <= kImplausibilityCutoff}};
}

nlohmann::json model_json(const Model& m, std::size_t base_parameters, const std::map<std::string, double>& truth) {
    const Campaign& c = m.campaign;
    nlohmann::json heldout = nlohmann::json::array();
    for (std::size_t j = 0; j < c.observables.size(); ++j) {
        const Measurement& z = c.observables[j].measurement;
        const double mean = m.eval.heldout_mean[j], sd = m.eval.heldout_sd[j];
        heldout.push_back({{"observable", c.observables[j].name},
                           {"measurement", measurement_json(z)},
                           {"mean", finite_or_null(mean)},
                           {"sd", finite_or_null(sd)},
                           {"standardised_error", std::isfinite(mean) ? finite_or_null(standardised_residual(z, mean, sd * sd)) : nlohmann::json(nullptr)},
                           {"lpd_loo", finite_or_null(m.eval.lpd_loo[j])},
                           {"lpd_in", finite_or_null(m.eval.lpd_in[j])}});
    }
    // matched curves in the plane of the first two (base) parameters, any further ones held at
    // the least joint misfit
    nlohmann::json curves = nlohmann::json::object();
    const std::vector<double>& at = m.fit.candidates[m.eval.argmin];
    for (std::size_t j = 0; j < c.observables.size(); ++j)
        curves[c.observables[j].name] = matched_curve(m.fit.emulators[j], c.observables[j].measurement, parameter_scales(c), at);
    nlohmann::json extra = nlohmann::json::array();
    for (std::size_t k = base_parameters; k < c.parameters.size(); ++k)
        extra.push_back({{"name", c.parameters[k].name}, {"min", c.parameters[k].scale.lo}, {"max", c.parameters[k].scale.hi},
                         {"scale", c.parameters[k].scale.log ? "log" : "linear"}, {"at_least_misfit", c.parameters[k].scale.to_value(at[k])}});
    nlohmann::json emulated = nlohmann::json::object();
    // the observables whose emulator is less sure at the least misfit than the measurement is
    // (emulator sd above the measurement's combined sd, or above half the width of an interval): a misfit
    // reached there rests on the emulators' doubt, and only runs there (a refocusing wave) test it
    nlohmann::json unsure = nlohmann::json::array();
    for (std::size_t j = 0; j < c.observables.size(); ++j) {
        const Prediction& p = m.fit.preds[j][m.eval.argmin];
        const double sd = std::sqrt(std::max(0.0, p.variance));
        emulated[c.observables[j].name] = {{"mean", p.mean}, {"sd", sd}, {"ruled_out", m.fit.ruled_out[j][m.eval.argmin] != 0}};
        const Measurement& z = c.observables[j].measurement;
        const double scale = z.interval ? 0.5 * (z.upper - z.lower) : std::hypot(z.sd, z.discrepancy_sd);
        if (std::isfinite(scale) && sd > scale) unsure.push_back(c.observables[j].name);
    }
    const nlohmann::json& runs = m.calibration.at("runs");
    return {{"misfit", finite_or_null(m.eval.misfit)},
            {"argmin", parameter_values_json(c, at)},
            {"run_match", run_match_json(m)},
            {"emulated_at_argmin", emulated},
            {"unsure_at_argmin", unsure},
            {"joint_empty", m.calibration.at("joint").at("empty")},
            {"emulators_trusted", m.calibration.at("emulators_trusted")},
            {"elpd_loo", finite_or_null(m.eval.elpd)},
            {"p_loo", finite_or_null(m.eval.p_loo)},
            {"heldout_prediction", heldout},
            {"extra_parameters", extra},
            {"design_points", m.calibration.at("design_points").size()},
            {"waves_planned", c.design.waves},
            {"waves_run", m.calibration.at("waves").size() - 1},
            {"waves_not_run", m.calibration.value("waves_not_run", nlohmann::json(nullptr))},
            {"runs", runs.at("distinct")},
            {"failed_runs", runs.at("failed")},
            {"run_cpu_time_s", runs.value("run_cpu_time_s_all", 0.0)},
            {"run_wall_time_s", runs.value("run_wall_time_s_all", 0.0)},
            {"matched_curves", curves},
            {"at_truth", truth.empty() ? nlohmann::json(nullptr) : at_point(m, truth)}};
}

/// Where the gap lies, from the base model: the conflicting pairs, the discrepancy needed, the
/// least joint misfit and the residuals there grouped by regime.
nlohmann::json where_json(const Model& base) {
    const Campaign& c = base.campaign;
    nlohmann::json conflicting = nlohmann::json::array();
    for (const auto& p : base.calibration.at("pairs"))
        if (p.at("min_implausibility").is_null() || p.at("min_implausibility").get<double>() > kImplausibilityCutoff) conflicting.push_back(p);
    nlohmann::json residuals = nlohmann::json::object();
    std::map<std::string, std::vector<std::string>> by_regime;
    std::map<std::string, double> worst;
    for (std::size_t j = 0; j < c.observables.size(); ++j) {
        const Observable& o = c.observables[j];
        const Prediction& p = base.fit.preds[j][base.eval.argmin];
        const double r = base.fit.ruled_out[j][base.eval.argmin] ? kInf : standardised_residual(o.measurement, p.mean, std::max(0.0, p.variance));
        residuals[o.name] = {{"regime", o.regime}, {"standardised_residual", finite_or_null(r)}, {"ruled_out", !std::isfinite(r)}};
        by_regime[o.regime].push_back(o.name);
        worst[o.regime] = std::max(worst[o.regime], std::fabs(r));
    }
    nlohmann::json regimes = nlohmann::json::array();
    std::string worst_regime;
    double worst_value = -1.0;
    for (const auto& [name, obs] : by_regime) {
        regimes.push_back({{"regime", name}, {"observables", obs}, {"max_abs_residual", finite_or_null(worst[name])}});
        if (worst[name] > worst_value) worst_value = worst[name], worst_regime = name;
    }
    const double misfit = base.eval.misfit;
    return {{"misfit", finite_or_null(misfit)},
            {"cutoff", kImplausibilityCutoff},
            {"gap", !(misfit <= kImplausibilityCutoff)},
            {"joint_empty", base.calibration.at("joint").at("empty")},
            {"least_conflict", parameter_values_json(c, base.fit.candidates[base.eval.argmin])},
            {"residuals_at_least_conflict", residuals},
            {"regimes", regimes},
            {"largest_residual_regime", worst_regime},
            {"conflicting_pairs", conflicting},
            {"pairs", base.calibration.at("pairs")},
            {"discrepancy_needed", base.calibration.at("discrepancy_needed")}};
}

Model calibrate_model(const std::string& name, Campaign c, const std::filesystem::path& out, const std::filesystem::path& cache, const DiagnoseOptions& opt) {
    Model m;
    m.name = name;
    c.run.cache_dir = cache;
    m.campaign = std::move(c);
    CalibrateOptions co;
    co.out_dir = out;
    co.jobs = opt.jobs;
    co.run = opt.run;
    co.progress = opt.progress;
    co.clean_work = !opt.cached_only;
    if (opt.cached_only)
        co.executor = [](const std::vector<RunRequest>& requests, const RunCache& run_cache,
                         const std::function<void(std::size_t, std::size_t, const RunRecord&)>&, ExecutionStats& stats) {
            std::set<std::string> keys, missing;
            for (const RunRequest& r : requests)
                if (keys.insert(r.key).second && !run_cache.has(r.key)) missing.insert(r.key);
            if (!missing.empty())
                throw NotCachedError(fmt::format("{} of its {} runs are not in the cache {}", missing.size(), keys.size(), run_cache.dir().string()));
            stats.cached += requests.size();
            return collect_records(requests, run_cache, "not cached");
        };
    const auto t0 = std::chrono::steady_clock::now();
    m.calibration = calibrate(m.campaign, co);
    m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m.fit = refit(m.campaign, m.calibration);
    m.eval = evaluate_model(measurements_of(m.campaign), m.fit.preds, m.fit.ruled_out, m.campaign.design.joint_rule);
    return m;
}

}  // namespace

nlohmann::json diagnose(const Campaign& campaign, const DiagnoseOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const std::string& e : opt.only_effects) {
        bool known = false;
        std::string names;
        for (const Effect& x : campaign.effects) {
            known = known || x.name == e;
            names += (names.empty() ? "" : ", ") + x.name;
        }
        if (!known) throw ConfigError(fmt::format("--effect: expected one of the campaign's effects ({}), got '{}'", names, e));
    }
    // before anything runs: every model's runs must resolve at the centre and at every corner of
    // its parameter ranges (an effect's switch, key path or range that the scenario reader refuses
    // is bad input, named with its effect and the parameter values)
    const auto preflight = [](const Campaign& c, const std::string& what) {
        const std::size_t dim = c.parameters.size();
        std::vector<std::vector<double>> points = {std::vector<double>(dim, 0.5)};
        for (std::size_t mask = 0; mask < (std::size_t{1} << std::min<std::size_t>(dim, 10)); ++mask) {
            std::vector<double> u(dim, 0.5);
            for (std::size_t k = 0; k < std::min<std::size_t>(dim, 10); ++k) u[k] = (mask >> k) & 1 ? 1.0 : 0.0;
            points.push_back(u);
        }
        for (const auto& u : points) {
            std::map<std::string, double> v;
            for (std::size_t k = 0; k < dim; ++k) v[c.parameters[k].name] = c.parameters[k].scale.to_value(u[k]);
            try {
                observable_requests(c, v, c.design.seed);
            } catch (const ConfigError& e) {
                throw ConfigError(fmt::format("{} at {}: {}", what, nlohmann::json(v).dump(), e.what()));
            }
        }
    };
    preflight(campaign, "the base model");
    for (const Effect& e : campaign.effects)
        if (opt.only_effects.empty() || std::find(opt.only_effects.begin(), opt.only_effects.end(), e.name) != opt.only_effects.end())
            preflight(extend(campaign, e), fmt::format("effect '{}'", e.name));
    const std::filesystem::path cache = !opt.cache_dir.empty() ? opt.cache_dir : (!campaign.run.cache_dir.empty() ? campaign.run.cache_dir : opt.out_dir / "cache");
    if (opt.progress) eprint("tabor diagnose: the base model\n");
    const Model base = calibrate_model("base", campaign, opt.out_dir / "base", cache, opt);
    const std::size_t nbase = campaign.parameters.size();
    const bool gap = !(base.eval.misfit <= kImplausibilityCutoff);

    nlohmann::json effects = nlohmann::json::array(), failed = nlohmann::json::array(), skipped = nlohmann::json::array();
    for (const Effect& e : campaign.effects) {
        if (!opt.only_effects.empty() && std::find(opt.only_effects.begin(), opt.only_effects.end(), e.name) == opt.only_effects.end()) continue;
        if (opt.progress) eprint("tabor diagnose: effect '{}'\n", e.name);
        // the extended model with `extra` waves beyond its planned ones (the earlier waves come from the cache)
        const auto calibrated = [&](int extra) {
            Campaign ce = extend(campaign, e);
            ce.design.waves += extra;
            return calibrate_model(e.name, ce, opt.out_dir / "effects" / e.name, cache, opt);
        };
        Model m;
        try {
            m = calibrated(0);
        } catch (const NotCachedError& ex) {
            skipped.push_back({{"name", e.name}, {"reason", std::string("not run yet: ") + ex.what()}});
            continue;
        } catch (const InterruptedError&) {
            throw;
        } catch (const ConfigError&) {
            throw;
        } catch (const std::exception& ex) {
            // an extended model whose emulators cannot be built (too few readouts) is reported, not fatal
            failed.push_back({{"name", e.name}, {"reason", ex.what()}});
            continue;
        }
        double wall_s = m.wall_time_s;
        const auto judged = [&](const Model& mm) {
            nlohmann::json j = model_json(mm, nbase, opt.truth);
            const ScoreGain g = score_gain(mm.eval, base.eval);
            j["name"] = e.name;
            j["category"] = e.category;
            j["description"] = e.description;
            j["switches"] = e.sets;
            j["readouts"] = e.readouts;
            j["misfit_before"] = finite_or_null(base.eval.misfit);
            j["misfit_after"] = finite_or_null(mm.eval.misfit);
            j["shrink_fraction"] = std::isfinite(base.eval.misfit) && base.eval.misfit > 0.0 ? finite_or_null(1.0 - mm.eval.misfit / base.eval.misfit) : nlohmann::json(nullptr);
            j["gap_closed"] = mm.eval.misfit <= kImplausibilityCutoff;
            j["penalty"] = finite_or_null(mm.eval.p_loo);
            j["score_gain"] = finite_or_null(g.gain);
            j["score_gain_se"] = finite_or_null(g.se);
            // helps: the base model has a gap and the effect's held-out predictive density beats the
            // base model's by more than the threshold (the gain is the log pseudo-Bayes factor; not
            // judged by its se across observables, which with a handful of them measures how evenly
            // the gain is spread: one observable carrying it gives gain/se = 1 for n = 4 whatever its
            // size); needed: it helps and its model closes the gap (a flexible wrong model can help
            // by widening its predictions without matching)
            const bool helps = gap && std::isfinite(g.gain) && g.gain > campaign.diagnosis.min_score_gain;
            j["helps"] = helps;
            j["needed"] = helps && mm.eval.misfit <= kImplausibilityCutoff;
            // needed, and not by the emulators' doubt alone at its match (unsure_at_argmin empty)
            j["needed_confirmed"] = j["needed"].get<bool>() && j["unsure_at_argmin"].empty();
            return j;
        };
        nlohmann::json j = judged(m);
        // confirmation waves: while needed but unconfirmed, one more wave where the conflict is least;
        // a wave that is not cached (--cached-only) ends them, reported through waves_not_run, and so
        // does a wave that adds no design point (every candidate where the conflict is least lies
        // within the design's spacing of a point already run: another wave would add none either)
        int confirm = 0;
        std::size_t points = m.calibration.at("design_points").size();
        while (j["needed"].get<bool>() && !j["needed_confirmed"].get<bool>() && confirm < campaign.diagnosis.confirm_waves &&
               m.calibration.value("waves_not_run", nlohmann::json(nullptr)).is_null() && !j.contains("confirm_waves_stopped")) {
            ++confirm;
            if (opt.progress) eprint("tabor diagnose: effect '{}' needed but unconfirmed: confirmation wave {} of at most {}\n", e.name, confirm,
                                     campaign.diagnosis.confirm_waves);
            try {
                m = calibrated(confirm);
            } catch (const InterruptedError&) {
                throw;
            } catch (const std::exception& ex) {
                // the earlier waves' judgement stands; the failure is reported with it
                j["confirm_wave_failed"] = ex.what();
                break;
            }
            wall_s += m.wall_time_s;
            j = judged(m);
            const std::size_t now = m.calibration.at("design_points").size();
            if (now == points) j["confirm_waves_stopped"] = "the last confirmation wave added no design point";
            points = now;
        }
        // the confirmation waves that ran (one that was not in the cache is not counted)
        j["confirm_waves_run"] = std::max(0, j["waves_run"].get<int>() - extend(campaign, e).design.waves);
        j["wall_time_s_this_invocation"] = wall_s;
        effects.push_back(std::move(j));
    }
    std::stable_sort(effects.begin(), effects.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
        const double ga = a["score_gain"].is_number() ? a["score_gain"].get<double>() : -kInf;
        const double gb = b["score_gain"].is_number() ? b["score_gain"].get<double>() : -kInf;
        return ga > gb;
    });
    nlohmann::json needed = nlohmann::json::array(), unconfirmed = nlohmann::json::array();
    for (std::size_t r = 0; r < effects.size(); ++r) {
        effects[r]["rank"] = r + 1;
        if (effects[r]["needed"].get<bool>()) needed.push_back(effects[r]["name"]);
        if (effects[r]["needed"].get<bool>() && !effects[r]["needed_confirmed"].get<bool>()) unconfirmed.push_back(effects[r]["name"]);
    }

    nlohmann::json d;
    d["tabor_version"] = TABOR_VERSION;
    d["campaign"] = campaign.name;
    d["campaign_file"] = campaign.file;
    d["notes"] = campaign.notes;
    nlohmann::json params = nlohmann::json::array();
    for (const Parameter& p : campaign.parameters) params.push_back({{"name", p.name}, {"min", p.scale.lo}, {"max", p.scale.hi}, {"scale", p.scale.log ? "log" : "linear"}});
    d["parameters"] = params;
    nlohmann::json obs = nlohmann::json::array();
    for (const Observable& o : campaign.observables) obs.push_back({{"name", o.name}, {"regime", o.regime}, {"measurement", measurement_json(o.measurement)}});
    d["observables"] = obs;
    d["criterion"] = {
        {"misfit", "the least joint implausibility over the candidates (rule of the campaign; cut-off 3)"},
        {"score", "elpd_loo: the sum over observables of the log posterior predictive density of each observable given all the others "
                  "(leave-one-observable-out), uniform prior over the parameters' unit cube, Gaussian emulators and measurement errors"},
        {"penalty", "p_loo: the sum over observables of the in-sample minus the held-out log predictive density (effective number of parameters)"},
        {"ranking", fmt::format("effects ranked by score_gain = elpd_loo(effect) - elpd_loo(base), the log pseudo-Bayes factor (nats); an "
                                "effect helps when the base model has a gap and score_gain > {:g} ([diagnosis] min_score_gain_nats), and is "
                                "needed when it helps and its model closes the gap (misfit <= cut-off), unconfirmed while some "
                                "emulator at its least misfit is less sure than the measurement (unsure_at_argmin); score_gain_se (the spread of the "
                                "per-observable gains) is reported, not used", campaign.diagnosis.min_score_gain)},
        {"min_score_gain_nats", campaign.diagnosis.min_score_gain}};
    d["where"] = where_json(base);
    nlohmann::json bj = model_json(base, nbase, opt.truth);
    bj["wall_time_s_this_invocation"] = base.wall_time_s;
    d["base"] = bj;
    d["effects"] = effects;
    d["effects_failed"] = failed;
    d["effects_skipped"] = skipped;
    d["verdict"] = {{"gap", gap}, {"needed", needed}, {"needed_unconfirmed", unconfirmed}, {"top", effects.empty() ? nlohmann::json(nullptr) : effects[0]["name"]}};
    d["wall_time_s_this_invocation"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    d["cache_dir"] = cache.string();
    std::filesystem::create_directories(opt.out_dir);
    write_text_file_atomic(opt.out_dir / "diagnosis.json", d.dump(1) + "\n");
    return d;
}

}  // namespace tabor::calibration
