// The self-check of the gap diagnosis (selfcheck.hpp).
#include "tabor/calibration/selfcheck.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <set>

#include <fmt/format.h>

#include "tabor/calibration/calibrate.hpp"
#include "tabor/calibration/diagnose.hpp"
#include "tabor/calibration/history_matching.hpp"
#include "tabor/core/config.hpp"
#include "tabor/core/files.hpp"
#include "tabor/core/stderr_log.hpp"

namespace tabor::calibration {

nlohmann::json selfcheck(const Campaign& campaign, const SelfcheckOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    if (campaign.selfcheck.empty()) throw ConfigError(campaign.file + ": [[selfcheck]]: expected at least one case (effect, truth), got none");
    for (const Observable& o : campaign.observables)
        if (o.measurement.interval && !(std::isfinite(o.measurement.lower) && std::isfinite(o.measurement.upper)))
            throw ConfigError(fmt::format("{}: observables '{}': expected a value or a two-sided interval for the self-check (a one-sided bound has no width to keep), got a one-sided bound",
                                          campaign.file, o.name));
    const std::filesystem::path cache = campaign.run.cache_dir.empty() ? opt.out_dir / "cache" : campaign.run.cache_dir;
    const RunCache rc(cache);

    // the truth runs of every case, at once
    std::vector<RunRequest> requests;
    std::vector<std::vector<std::vector<std::size_t>>> index(campaign.selfcheck.size());
    std::vector<Campaign> models;
    for (std::size_t k = 0; k < campaign.selfcheck.size(); ++k) {
        const SelfcheckCase& sc = campaign.selfcheck[k];
        models.push_back(sc.effect == "none" ? campaign : extend(campaign, campaign.effect(sc.effect)));
        const auto per = observable_requests(models.back(), sc.truth, campaign.design.seed + 1000);
        index[k].resize(per.size());
        for (std::size_t o = 0; o < per.size(); ++o)
            for (const RunRequest& r : per[o]) {
                index[k][o].push_back(requests.size());
                requests.push_back(r);
            }
    }
    if (opt.progress) eprint("tabor selfcheck: {} truth runs for {} cases\n", requests.size(), campaign.selfcheck.size());
    ExecutionStats stats;
    const std::vector<RunRecord> truth = execute(requests, rc, opt.jobs, opt.run, [](std::size_t, std::size_t, const RunRecord&) {}, stats);

    nlohmann::json cases = nlohmann::json::array();
    int effect_cases = 0, identified = 0, passed_all = 0;
    bool null_ok = true;
    for (std::size_t k = 0; k < campaign.selfcheck.size(); ++k) {
        const SelfcheckCase& sc = campaign.selfcheck[k];
        Campaign data = campaign;
        data.run.cache_dir = cache;
        std::mt19937_64 rng(campaign.diagnosis.noise_seed * 1000003ULL + k);
        // standard normal deviates by the Box–Muller transform on mt19937_64 (both specified by
        // their definitions, unlike std::normal_distribution): the same noise on every platform
        const auto normal = [&rng]() {
            const auto uniform_open = [&rng]() { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
            const double u1 = uniform_open(), u2 = uniform_open();
            return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
        };
        nlohmann::json synthetic = nlohmann::json::object();
        std::string missing;
        for (std::size_t o = 0; o < campaign.observables.size(); ++o) {
            const Observable& ob = campaign.observables[o];
            std::vector<double> v;
            std::string why;
            for (std::size_t r : index[k][o])
                if (auto x = observed(models[k].observables[o], truth[r], why)) v.push_back(*x);
            if (v.empty()) {
                missing += fmt::format("{}{} ({})", missing.empty() ? "" : ", ", ob.name, why);
                continue;
            }
            double mean = 0.0;
            for (double x : v) mean += x;
            mean /= static_cast<double>(v.size());
            Measurement& m = data.observables[o].measurement;
            const double eps = normal();
            if (m.interval) {
                const double w = m.upper - m.lower, centre = mean + eps * w / std::sqrt(12.0);
                m.lower = centre - 0.5 * w;
                m.upper = centre + 0.5 * w;
                synthetic[ob.name] = {{"truth_mean", mean}, {"seeds", v}, {"lower", m.lower}, {"upper", m.upper}};
            } else {
                m.value = mean + eps * m.sd;
                synthetic[ob.name] = {{"truth_mean", mean}, {"seeds", v}, {"value", m.value}, {"sd", m.sd}};
            }
        }
        nlohmann::json row = {{"case", k}, {"withheld", sc.effect}, {"truth", sc.truth}, {"synthetic", synthetic}};
        if (!missing.empty()) {
            row["verdict"] = "no synthetic data";
            row["reason"] = "no readout at the truth: " + missing;
            row["passed"] = false;
            if (sc.effect == "none") null_ok = false;
            else ++effect_cases;
            cases.push_back(row);
            continue;
        }
        DiagnoseOptions d;
        d.out_dir = opt.out_dir / "cases" / fmt::format("{}_{}", k, sc.effect);
        d.cache_dir = cache;
        d.jobs = opt.jobs;
        d.run = opt.run;
        d.progress = opt.progress;
        d.truth = sc.truth;
        if (opt.progress) eprint("tabor selfcheck: case {} (withheld: {})\n", k, sc.effect);
        const nlohmann::json diag = diagnose(data, d);
        const bool gap = diag["verdict"]["gap"].get<bool>();
        const nlohmann::json& effects = diag["effects"];
        row["gap"] = gap;
        row["base_misfit"] = diag["where"]["misfit"];
        row["top"] = diag["verdict"]["top"];
        row["needed"] = diag["verdict"]["needed"];
        nlohmann::json ranking = nlohmann::json::array();
        for (const auto& e : effects) ranking.push_back({{"name", e["name"]}, {"score_gain", e["score_gain"]}, {"score_gain_se", e["score_gain_se"]}, {"misfit_after", e["misfit_after"]}});
        row["ranking"] = ranking;
        bool pass = false;
        if (sc.effect == "none") {
            pass = !gap && diag["verdict"]["needed"].empty();
            row["verdict"] = gap ? "gap reported in the base model's own data" : "no gap";
            null_ok = null_ok && pass;
        } else {
            ++effect_cases;
            nlohmann::json mine;
            for (const auto& e : effects)
                if (e["name"] == sc.effect) mine = e;
            row["rank"] = mine.is_null() ? nlohmann::json(nullptr) : mine["rank"];
            row["shrink_fraction"] = mine.is_null() ? nlohmann::json(nullptr) : mine["shrink_fraction"];
            row["misfit_after"] = mine.is_null() ? nlohmann::json(nullptr) : mine["misfit_after"];
            const bool first = !mine.is_null() && mine["rank"].get<int>() == 1;
            const bool closes = !mine.is_null() && mine["gap_closed"].get<bool>();
            const bool needed = !mine.is_null() && mine["needed"].get<bool>();
            // the truth is not ruled out by the withheld effect's model: the shrink it reports is
            // one the true parameters share, not a match found elsewhere (where its emulators are unsure)
            const nlohmann::json at = mine.is_null() ? nlohmann::json(nullptr) : mine.value("at_truth", nlohmann::json());
            const nlohmann::json ti = at.is_object() ? at["joint_implausibility"] : nlohmann::json(nullptr);
            const bool consistent = ti.is_number() && ti.get<double>() <= kImplausibilityCutoff;
            row["truth_implausibility"] = ti;
            row["extra_parameters_at_least_misfit"] = mine.is_null() ? nlohmann::json(nullptr) : mine["extra_parameters"];
            pass = gap && first && needed && closes && consistent;
            row["verdict"] = !gap ? "undetected: the base model matches these data"
                             : !first ? "not ranked first"
                             : !needed ? "ranked first, score gain below the threshold"
                             : !closes ? "ranked first, gap not closed"
                             : !consistent ? "ranked first and closes the gap, but rules out the truth"
                                           : "identified";
            identified += pass;
        }
        row["passed"] = pass;
        passed_all += pass;
        cases.push_back(row);
    }
    nlohmann::json out;
    out["tabor_version"] = TABOR_VERSION;
    out["campaign"] = campaign.name;
    out["campaign_file"] = campaign.file;
    out["rule"] = fmt::format("an effect case passes when the base model shows a gap, the withheld effect is ranked first, is needed (score "
                              "gain > {:g} nats), its model closes the gap (least joint implausibility <= 3) and does not rule out the truth "
                              "(emulated joint implausibility at the truth <= 3); the null case passes when no gap is reported (then no "
                              "effect is needed)", campaign.diagnosis.min_score_gain);
    out["cases"] = cases;
    out["effect_cases"] = effect_cases;
    out["identified"] = identified;
    out["identified_fraction"] = effect_cases > 0 ? nlohmann::json(static_cast<double>(identified) / effect_cases) : nlohmann::json(nullptr);
    out["null_case_passed"] = null_ok;
    out["passed"] = passed_all == static_cast<int>(cases.size());
    std::set<std::string> keys;
    for (const RunRequest& r : requests) keys.insert(r.key);
    out["truth_runs"] = {{"distinct", keys.size()}, {"ran_now", stats.ran}, {"cached", stats.cached}};
    out["wall_time_s_this_invocation"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::filesystem::create_directories(opt.out_dir);
    write_text_file_atomic(opt.out_dir / "selfcheck.json", out.dump(1) + "\n");
    return out;
}

}  // namespace tabor::calibration
