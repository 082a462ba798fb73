// A campaign from design to calibration.json (calibrate.hpp).
#include "tabor/calibration/calibrate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "tabor/calibration/analysis.hpp"
#include "tabor/calibration/design.hpp"
#include "tabor/calibration/emulator.hpp"
#include "tabor/calibration/history_matching.hpp"
#include "tabor/core/files.hpp"
#include "tabor/core/stderr_log.hpp"

namespace tabor::calibration {

std::map<std::string, double> parameter_values(const Campaign& c, const std::vector<double>& u) {
    std::map<std::string, double> v;
    for (std::size_t k = 0; k < c.parameters.size(); ++k) v[c.parameters[k].name] = c.parameters[k].scale.to_value(u[k]);
    return v;
}

nlohmann::json parameter_values_json(const Campaign& c, const std::vector<double>& u) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : parameter_values(c, u)) j[k] = v;
    return j;
}

std::vector<ParameterScale> parameter_scales(const Campaign& c) {
    std::vector<ParameterScale> s;
    for (const Parameter& p : c.parameters) s.push_back(p.scale);
    return s;
}

nlohmann::json measurement_json(const Measurement& m) {
    nlohmann::json j;
    if (m.interval) {
        j["lower"] = std::isfinite(m.lower) ? nlohmann::json(m.lower) : nlohmann::json(nullptr);
        j["upper"] = std::isfinite(m.upper) ? nlohmann::json(m.upper) : nlohmann::json(nullptr);
    } else {
        j["value"] = m.value;
        j["sd"] = m.sd;
    }
    j["discrepancy_sd"] = m.discrepancy_sd;
    return j;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The requests of design points: `index[p][o][s]` is the request of point p, observable o, seed s.
std::vector<RunRequest> requests_for(const Campaign& c, const std::vector<std::vector<double>>& points,
                                     std::vector<std::vector<std::vector<std::size_t>>>& index) {
    std::vector<RunRequest> out;
    index.assign(points.size(), {});
    for (std::size_t p = 0; p < points.size(); ++p) {
        std::vector<std::vector<RunRequest>> per = observable_requests(c, parameter_values(c, points[p]), c.design.seed);
        index[p].resize(c.observables.size());
        for (std::size_t o = 0; o < per.size(); ++o)
            for (RunRequest& r : per[o]) {
                index[p][o].push_back(out.size());
                out.push_back(std::move(r));
            }
    }
    return out;
}

}  // namespace

std::vector<std::vector<RunRequest>> observable_requests(const Campaign& c, const std::map<std::string, double>& values, std::uint64_t first_seed) {
    std::vector<std::vector<RunRequest>> out(c.observables.size());
    for (std::size_t o = 0; o < c.observables.size(); ++o) {
        const Observable& ob = c.observables[o];
        const Preset& pr = c.preset(ob.preset);
        for (int s = 0; s < ob.seeds; ++s) {
            RunRequest r;
            r.preset = pr.name;
            r.file = pr.file;
            r.overrides = pr.overrides;
            for (const Parameter& par : c.parameters)
                if (const auto keys = par.sets.find(pr.name); keys != par.sets.end())
                    for (const std::string& key : keys->second) r.overrides.push_back(fmt::format("{}={:.17g}", key, values.at(par.name)));
            r.overrides.insert(r.overrides.end(), ob.overrides.begin(), ob.overrides.end());
            r.seed = first_seed + static_cast<std::uint64_t>(s);
            r.overrides.push_back(fmt::format("run.seed={}", r.seed));
            r.parameters = values;
            r.threads = c.run.threads_per_run;
            r.key = resolve_key(r);
            out[o].push_back(std::move(r));
        }
    }
    return out;
}

std::optional<double> observed(const Observable& ob, const RunRecord& rec, std::string& why) {
    if (rec.status != "finished") {
        why = "run failed: " + rec.reason;
        return std::nullopt;
    }
    const nlohmann::json& r = rec.readout;
    if (r.contains("heap_ok") && r["heap_ok"].is_boolean() && !r["heap_ok"].get<bool>()) {
        why = "no heap: " + r.value("heap_failure", std::string("heap_ok = false"));
        return std::nullopt;
    }
    if (!r.contains(ob.readout) || !r[ob.readout].is_number()) {
        why = fmt::format("no {} in the readout", ob.readout);
        if (r.contains("plateau_failure") && r["plateau_failure"].is_string()) why += " (" + r["plateau_failure"].get<std::string>() + ")";
        if (r.contains("readout_error") && r["readout_error"].is_string()) why += " (" + r["readout_error"].get<std::string>() + ")";
        return std::nullopt;
    }
    const double v = r[ob.readout].get<double>();
    if (!std::isfinite(v)) {
        why = fmt::format("{} is not finite", ob.readout);
        return std::nullopt;
    }
    return ob.transform == Observable::Transform::one_minus ? 1.0 - v : v;
}

namespace {

/// One observable over the design (assemble_observable), from the runs' records.
ObservableData assemble(const Campaign& c, std::size_t o, const std::vector<std::vector<double>>& points,
                        const std::vector<std::vector<std::vector<std::size_t>>>& index, const std::vector<RunRecord>& records) {
    const Observable& ob = c.observables[o];
    std::vector<std::vector<double>> values(points.size());
    std::map<std::string, int> reasons;
    for (std::size_t p = 0; p < points.size(); ++p)
        for (std::size_t r : index[p][o]) {
            std::string why;
            if (auto v = observed(ob, records[r], why)) values[p].push_back(*v);
            else ++reasons[why];
        }
    ObservableData d = assemble_observable(points, std::move(values));
    d.reasons = std::move(reasons);
    return d;
}

/// The matched curve of an observable in the plane of the two parameters (none for more).
nlohmann::json matched_curve_json(const Campaign& c, const Emulator& e, const Measurement& m) {
    if (c.parameters.size() != 2) return nlohmann::json::array();
    return matched_curve(e, m, parameter_scales(c), {});
}

/// The progress line: wave, runs done of this wave, the campaign's wall time and an ETA from the
/// mean wall time of the runs done so far divided by the jobs.
class Progress {
public:
    Progress(bool on, int jobs) : on_(on), jobs_(std::max(1, jobs)), t0_(std::chrono::steady_clock::now()) {}
    void operator()(int wave, int waves, std::size_t done, std::size_t total, const RunRecord& r) {
        run_wall_ += r.wall_time_s;
        ++runs_;
        if (!on_) return;
        const double mean = run_wall_ / static_cast<double>(runs_);
        const double eta = mean * static_cast<double>(total - done) / jobs_;
        eprint("tabor calibrate: wave {}/{}: run {}/{} {} ({:.0f} s), {:.0f} s so far, wave ETA {:.0f} s\n", wave, waves, done, total, r.status,
               r.wall_time_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(), eta);
    }

private:
    bool on_;
    int jobs_;
    std::chrono::steady_clock::time_point t0_;
    double run_wall_ = 0.0;
    std::size_t runs_ = 0;
};

/// New design points inside `pool` (candidate indices): greedily the candidate with the largest
/// score Σ_i v_i/(v_i + σ_i²) (how much the emulators are unsure relative to what matters), at
/// least `spacing` (unit-cube distance) from every design point and from the points chosen.
std::vector<std::vector<double>> refocus(const std::vector<std::vector<double>>& candidates, const std::vector<std::size_t>& pool,
                                         const std::vector<double>& score, const std::vector<std::vector<double>>& design, int n, double spacing) {
    std::vector<std::vector<double>> chosen;
    std::vector<std::size_t> order = pool;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
    for (double sp = spacing; static_cast<int>(chosen.size()) < n && sp > 1e-6; sp *= 0.5) {
        for (std::size_t k : order) {
            if (static_cast<int>(chosen.size()) >= n) break;
            const auto far = [&](const std::vector<double>& q) { return squared_distance(candidates[k], q) >= sp * sp; };
            if (std::all_of(design.begin(), design.end(), far) && std::all_of(chosen.begin(), chosen.end(), far)) chosen.push_back(candidates[k]);
        }
    }
    return chosen;
}

/// One wave's analysis: per observable its data, emulator, validation, predictions at the
/// candidates, implausibilities and no-readout region; the joint implausibility.
struct Analysis {
    std::vector<ObservableData> data;
    std::vector<Emulator> emulators;
    std::vector<LooValidation> loo;
    std::vector<std::vector<Prediction>> preds;
    std::vector<std::vector<double>> implaus;
    std::vector<std::vector<char>> failed_region;
    std::vector<std::vector<std::size_t>> nroy;  ///< candidate indices with I ≤ 3, per observable
    std::vector<double> joint;
    std::vector<std::size_t> joint_set;
    bool trusted = true;                         ///< every emulator passed its validation
};

/// The campaign's algorithm: waves of runs, each analysed and written, then refocused.
class CampaignRun {
public:
    CampaignRun(const Campaign& c, const CalibrateOptions& opt)
        : c_(c), opt_(opt), dim_(c.parameters.size()), nobs_(c.observables.size()),
          cache_(c.run.cache_dir.empty() ? opt.out_dir / "cache" : c.run.cache_dir), progress_(opt.progress, opt.jobs),
          t0_(std::chrono::steady_clock::now()) {
        if (opt.clean_work) cache_.clean_work();
        points_ = c.design.kind == DesignOptions::Kind::sobol ? sobol_points(static_cast<std::size_t>(c.design.initial_points), dim_)
                                                              : optimal_lhs(static_cast<std::size_t>(c.design.initial_points), dim_, c.design.seed);
        point_wave_.assign(points_.size(), 0);
        // the candidates on which implausibility is judged: Sobol points after the design's
        candidates_ = sobol_points(static_cast<std::size_t>(c.design.candidates), dim_, 4096);
        spacing_ = 0.5 / std::pow(static_cast<double>(c.design.initial_points), 1.0 / static_cast<double>(dim_));
    }

    nlohmann::json run() {
        nlohmann::json result;
        for (int wave = 0; wave <= c_.design.waves; ++wave) {
            std::vector<std::vector<std::vector<std::size_t>>> index;
            const std::size_t cached_before = stats_.cached, ran_before = stats_.ran;
            std::vector<RunRecord> records;
            try {
                records = run_wave(wave, index);
            } catch (const RunsUnavailableError& e) {
                if (wave == 0) throw;
                result["waves_not_run"] = {{"from_wave", wave}, {"waves_planned", c_.design.waves}, {"reason", e.what()}};
                write_text_file_atomic(opt_.out_dir / "calibration.json", result.dump(1) + "\n");
                break;
            }
            const Analysis an = analyse(index, records);
            waves_.push_back({{"wave", wave},
                              {"design_points", points_.size()},
                              {"runs_new", stats_.ran - ran_before},
                              {"runs_cached", stats_.cached - cached_before},
                              {"joint_non_implausible_fraction", fraction(an.joint_set.size())},
                              {"emulators_trusted", an.trusted}});
            result = report(an, records);
            std::filesystem::create_directories(opt_.out_dir);
            write_text_file_atomic(opt_.out_dir / "calibration.json", result.dump(1) + "\n");
            if (wave < c_.design.waves) refocus_points(an, wave + 1);
        }
        return result;
    }

private:
    double fraction(std::size_t n) const { return static_cast<double>(n) / static_cast<double>(candidates_.size()); }

    /// Every design point × observable × seed, run (or taken from the cache).
    std::vector<RunRecord> run_wave(int wave, std::vector<std::vector<std::vector<std::size_t>>>& index) {
        const std::vector<RunRequest> requests = requests_for(c_, points_, index);
        const auto on_run = [&](std::size_t done, std::size_t total, const RunRecord& r) { progress_(wave, c_.design.waves, done, total, r); };
        return opt_.executor ? opt_.executor(requests, cache_, on_run, stats_) : execute(requests, cache_, opt_.jobs, opt_.run, on_run, stats_);
    }

    /// Emulators, their validation, the implausibilities per observable and jointly.
    Analysis analyse(const std::vector<std::vector<std::vector<std::size_t>>>& index, const std::vector<RunRecord>& records) const {
        Analysis an;
        const std::size_t nc = candidates_.size();
        an.implaus.assign(nobs_, std::vector<double>(nc, 0.0));
        an.preds.resize(nobs_);
        an.failed_region.resize(nobs_);
        an.nroy.resize(nobs_);
        for (std::size_t o = 0; o < nobs_; ++o) {
            an.data.push_back(assemble(c_, o, points_, index, records));
            const ObservableData& d = an.data.back();
            if (d.train.x.size() < 3)
                throw std::runtime_error(fmt::format("calibration: observable '{}' has a readout at only {} of {} design points (at least 3 "
                                                     "needed for its emulator); reasons: {}",
                                                     c_.observables[o].name, d.train.x.size(), points_.size(), nlohmann::json(d.reasons).dump()));
            an.emulators.push_back(Emulator::fit(d.train));
            an.loo.push_back(an.emulators.back().leave_one_out());
            an.trusted = an.trusted && an.loo.back().passed;
            an.preds[o] = an.emulators.back().predict(candidates_);
            an.failed_region[o] = no_readout_region(candidates_, points_, d);
            for (std::size_t k = 0; k < nc; ++k) {
                an.implaus[o][k] = an.failed_region[o][k] ? kInf : implausibility(c_.observables[o].measurement, an.preds[o][k]);
                if (an.implaus[o][k] <= kImplausibilityCutoff) an.nroy[o].push_back(k);
            }
        }
        an.joint.resize(nc);
        for (std::size_t k = 0; k < nc; ++k) {
            std::vector<double> per(nobs_);
            for (std::size_t o = 0; o < nobs_; ++o) per[o] = an.implaus[o][k];
            an.joint[k] = joint_implausibility(per, c_.design.joint_rule);
            if (an.joint[k] <= kImplausibilityCutoff) an.joint_set.push_back(k);
        }
        return an;
    }

    /// Up to ~500 of the candidates `idx`, as rows of physical values in the parameters' order.
    nlohmann::json samples(const std::vector<std::size_t>& idx) const {
        nlohmann::json s = nlohmann::json::array();
        const std::size_t step = std::max<std::size_t>(1, idx.size() / 500);
        for (std::size_t i = 0; i < idx.size(); i += step) {
            nlohmann::json row = nlohmann::json::array();
            for (std::size_t q = 0; q < dim_; ++q) row.push_back(c_.parameters[q].scale.to_value(candidates_[idx[i]][q]));
            s.push_back(row);
        }
        return s;
    }

    nlohmann::json observable_json(const Analysis& an, std::size_t o) const {
        const Observable& ob = c_.observables[o];
        const ObservableData& d = an.data[o];
        const LooValidation& l = an.loo[o];
        nlohmann::json e;
        e["name"] = ob.name;
        e["preset"] = ob.preset;
        e["readout"] = ob.readout;
        e["transform"] = ob.transform == Observable::Transform::one_minus ? "one_minus" : "identity";
        e["measurement"] = measurement_json(ob.measurement);
        e["seeds"] = ob.seeds;
        e["design_points_with_readout"] = d.with.size();
        e["design_points_without_readout"] = d.without.size();
        e["no_readout_reasons"] = d.reasons;
        e["seed_scatter_sd"] = std::isfinite(d.pooled_seed_variance) ? nlohmann::json(std::sqrt(d.pooled_seed_variance)) : nlohmann::json(nullptr);
        e["emulator"] = an.emulators[o].describe();
        e["loo"] = {{"standardised_errors", l.standardised_errors}, {"coverage_2sigma", l.coverage_2sigma}, {"rmse", l.rmse},
                    {"max_abs_standardised", l.max_abs_standardised}, {"passed", l.passed}};
        e["non_implausible_fraction"] = fraction(an.nroy[o].size());
        const auto least = std::min_element(an.implaus[o].begin(), an.implaus[o].end());
        e["min_implausibility"] = std::isfinite(*least) ? nlohmann::json(*least) : nlohmann::json(nullptr);
        e["argmin"] = parameter_values_json(c_, candidates_[static_cast<std::size_t>(least - an.implaus[o].begin())]);
        e["no_readout_fraction"] = fraction(static_cast<std::size_t>(std::count(an.failed_region[o].begin(), an.failed_region[o].end(), 1)));
        e["non_implausible_samples"] = samples(an.nroy[o]);
        e["matched_curve"] = matched_curve_json(c_, an.emulators[o], ob.measurement);
        e["matched_target"] = matched_target(ob.measurement);
        return e;
    }

    /// The joint set: fraction, samples, the minimum joint implausibility and the five best sets.
    nlohmann::json joint_json(const Analysis& an) const {
        std::vector<std::size_t> order(candidates_.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return an.joint[a] < an.joint[b]; });
        nlohmann::json best = nlohmann::json::array();
        for (std::size_t i = 0; i < std::min<std::size_t>(5, order.size()); ++i) {
            const std::size_t k = order[i];
            nlohmann::json per = nlohmann::json::object(), mean = nlohmann::json::object();
            for (std::size_t o = 0; o < nobs_; ++o) {
                per[c_.observables[o].name] = std::isfinite(an.implaus[o][k]) ? nlohmann::json(an.implaus[o][k]) : nlohmann::json("no readout");
                mean[c_.observables[o].name] = {{"mean", an.preds[o][k].mean}, {"sd", std::sqrt(std::max(0.0, an.preds[o][k].variance))}};
            }
            best.push_back({{"parameters", parameter_values_json(c_, candidates_[k])}, {"joint_implausibility", an.joint[k]}, {"implausibility", per}, {"emulated", mean}});
        }
        const double jmin = an.joint[order.front()];
        return {{"non_implausible_fraction", fraction(an.joint_set.size())},
                {"non_implausible_samples", samples(an.joint_set)},
                {"empty", an.joint_set.empty()},
                {"min_implausibility", std::isfinite(jmin) ? nlohmann::json(jmin) : nlohmann::json(nullptr)},
                {"argmin", parameter_values_json(c_, candidates_[order.front()])},
                {"best", best}};
    }

    /// Where the gap lies (least_discrepancy, rule max): per observable the least model
    /// discrepancy that alone makes the joint set non-empty, and the least common factor on every
    /// observable's uncertainty unit that does.
    nlohmann::json discrepancy_json(const Analysis& an) const {
        std::vector<double> units;
        std::vector<std::vector<double>> needed(nobs_, std::vector<double>(candidates_.size(), kInf));
        for (std::size_t o = 0; o < nobs_; ++o) {
            units.push_back(uncertainty_unit(c_.observables[o].measurement));
            for (std::size_t k = 0; k < candidates_.size(); ++k)
                if (!an.failed_region[o][k]) needed[o][k] = discrepancy_needed(c_.observables[o].measurement, an.preds[o][k]);
        }
        const LeastDiscrepancy ld = least_discrepancy(an.implaus, needed, units);
        auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
        nlohmann::json per = nlohmann::json::array();
        for (std::size_t o = 0; o < nobs_; ++o) {
            const double d = ld.per_observable[o];
            per.push_back({{"name", c_.observables[o].name},
                           {"sd", finite(d)},
                           {"unit", finite(units[o])},
                           {"in_units", std::isfinite(d) && units[o] > 0.0 ? nlohmann::json(d / units[o]) : nlohmann::json(nullptr)},
                           {"current_sd", c_.observables[o].measurement.discrepancy_sd},
                           {"argmin", std::isfinite(d) ? parameter_values_json(c_, candidates_[ld.per_observable_at[o]]) : nlohmann::json(nullptr)}});
        }
        return {{"rule", "max"},
                {"per_observable", per},
                {"uniform_factor", finite(ld.uniform_factor)},
                {"uniform_argmin", std::isfinite(ld.uniform_factor) ? parameter_values_json(c_, candidates_[ld.uniform_at]) : nlohmann::json(nullptr)}};
    }

    /// calibration.json of the wave just analysed.
    nlohmann::json report(const Analysis& an, const std::vector<RunRecord>& records) const {
        nlohmann::json result = nlohmann::json::object();
        result["tabor_version"] = TABOR_VERSION;
        result["campaign"] = c_.name;
        result["notes"] = c_.notes;
        result["campaign_file"] = c_.file;
        nlohmann::json params = nlohmann::json::array();
        for (const Parameter& p : c_.parameters) params.push_back({{"name", p.name}, {"min", p.scale.lo}, {"max", p.scale.hi}, {"scale", p.scale.log ? "log" : "linear"}});
        result["parameters"] = params;  // the order of every row of values below
        result["implausibility_cutoff"] = kImplausibilityCutoff;
        result["joint_rule"] = c_.design.joint_rule == JointRule::max ? "max" : "second_max";
        result["candidates"] = candidates_.size();
        nlohmann::json obs = nlohmann::json::array();
        for (std::size_t o = 0; o < nobs_; ++o) obs.push_back(observable_json(an, o));
        result["observables"] = obs;
        // pairwise: the fraction of the candidates non-implausible for both, and how far the pair
        // is from a common match: the least over the candidates of the larger of the two
        // implausibilities (in units of each one's combined standard deviation), and where
        nlohmann::json pairs = nlohmann::json::array();
        for (std::size_t a = 0; a < nobs_; ++a)
            for (std::size_t b = a + 1; b < nobs_; ++b) {
                std::size_t both = 0, at = 0;
                double least = kInf;
                for (std::size_t k = 0; k < candidates_.size(); ++k) {
                    const double worse = std::max(an.implaus[a][k], an.implaus[b][k]);
                    both += worse <= kImplausibilityCutoff;
                    if (worse < least) least = worse, at = k;
                }
                pairs.push_back({{"observables", {c_.observables[a].name, c_.observables[b].name}},
                                 {"non_implausible_fraction", fraction(both)},
                                 {"min_implausibility", std::isfinite(least) ? nlohmann::json(least) : nlohmann::json(nullptr)},
                                 {"argmin", parameter_values_json(c_, candidates_[at])}});
            }
        result["pairs"] = pairs;
        result["joint"] = joint_json(an);
        result["discrepancy_needed"] = discrepancy_json(an);
        result["emulators_trusted"] = an.trusted;
        nlohmann::json design = nlohmann::json::array();
        for (std::size_t p = 0; p < points_.size(); ++p) {
            nlohmann::json per = nlohmann::json::object();
            for (std::size_t o = 0; o < nobs_; ++o) per[c_.observables[o].name] = an.data[o].seed_values[p];
            design.push_back({{"wave", point_wave_[p]}, {"unit", points_[p]}, {"parameters", parameter_values_json(c_, points_[p])}, {"observed", per}});
        }
        result["design_points"] = design;
        result["waves"] = waves_;
        std::size_t finished = 0, failed = 0;
        double cpu_all = 0.0, wall_all = 0.0;  // of every distinct run, whenever it ran
        std::set<std::string> keys;
        for (const RunRecord& r : records)
            if (keys.insert(r.key).second) {
                (r.status == "finished" ? finished : failed)++;
                cpu_all += r.cpu_time_s;
                wall_all += r.wall_time_s;
            }
        result["runs"] = {{"distinct", keys.size()}, {"finished", finished}, {"failed", failed},
                          {"run_cpu_time_s_all", cpu_all}, {"run_wall_time_s_all", wall_all}, {"ran_by_this_invocation", stats_.ran},
                          {"reused_from_cache", stats_.cached}, {"run_wall_time_s_this_invocation", stats_.wall_time_s},
                          {"run_cpu_time_s_this_invocation", stats_.cpu_time_s}, {"jobs", opt_.jobs}};
        result["wall_time_s_this_invocation"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
        result["cache_dir"] = cache_.dir().string();
        return result;
    }

    /// New points where the emulators are least sure, inside the current set: the joint set if
    /// non-empty, else the union of the observables' sets (or, with refocus_when_empty =
    /// least_conflict, the candidates within one unit of the least joint implausibility), else
    /// everywhere; an emulator that failed its own validation gets its points anywhere.
    void refocus_points(const Analysis& an, int next_wave) {
        std::vector<std::size_t> pool = an.joint_set;
        if (!an.trusted) {
            pool.clear();
        } else if (pool.empty() && c_.design.refocus_when_empty == DesignOptions::WhenEmpty::least_conflict) {
            const double least = *std::min_element(an.joint.begin(), an.joint.end());
            if (std::isfinite(least))
                for (std::size_t k = 0; k < an.joint.size(); ++k)
                    if (an.joint[k] <= least + 1.0) pool.push_back(k);
        } else if (pool.empty()) {
            std::set<std::size_t> u;
            for (std::size_t o = 0; o < nobs_; ++o) u.insert(an.nroy[o].begin(), an.nroy[o].end());
            pool.assign(u.begin(), u.end());
        }
        if (pool.empty()) {
            pool.resize(candidates_.size());
            std::iota(pool.begin(), pool.end(), 0);
        }
        std::vector<double> score(candidates_.size(), 0.0);
        for (std::size_t o = 0; o < nobs_; ++o) {
            const Measurement& m = c_.observables[o].measurement;
            const double s2 = m.interval ? 0.0 : m.sd * m.sd;
            for (std::size_t k = 0; k < candidates_.size(); ++k) {
                const double v = an.preds[o][k].variance;
                score[k] += v / (v + s2 + m.discrepancy_sd * m.discrepancy_sd + 1e-300);
            }
        }
        for (const auto& q : refocus(candidates_, pool, score, points_, c_.design.points_per_wave, spacing_)) {
            points_.push_back(q);
            point_wave_.push_back(next_wave);
        }
    }

    const Campaign& c_;
    const CalibrateOptions& opt_;
    const std::size_t dim_, nobs_;
    const RunCache cache_;
    Progress progress_;
    const std::chrono::steady_clock::time_point t0_;
    std::vector<std::vector<double>> points_, candidates_;
    std::vector<int> point_wave_;
    double spacing_ = 0.1;
    ExecutionStats stats_;
    nlohmann::json waves_ = nlohmann::json::array();
};

}  // namespace

nlohmann::json calibrate(const Campaign& campaign, const CalibrateOptions& options) { return CampaignRun(campaign, options).run(); }

}  // namespace tabor::calibration
