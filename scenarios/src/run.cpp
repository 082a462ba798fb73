// The run API (run.hpp).
#include "tabor/scenarios/run.hpp"

#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "tabor/core/files.hpp"
#include "tabor/core/stderr_log.hpp"
#include "tabor/scenarios/drivers.hpp"

namespace tabor::scenarios {

RunOutcome run(const std::string& path, const std::vector<std::string>& overrides, const dem::RunOptions& opt) {
    std::unique_ptr<dem::Scenario> sc = load(path, overrides);
    RunOutcome o;
    o.out_dir = opt.out_dir;
    o.seed = sc->seed;
    if (sc->driver) o.figures = sc->driver->figures();
    o.result = dem::run_scenario(*sc, opt);
    return o;
}

EnsembleOutcome run_ensemble(const std::string& path, const std::vector<std::string>& overrides, const std::vector<std::uint64_t>& seeds,
                             const dem::RunOptions& opt) {
    EnsembleOutcome e;
    std::vector<nlohmann::json> summaries;
    nlohmann::json runs = nlohmann::json::array();
    std::string scenario_name;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
        std::vector<std::string> sk = overrides;
        sk.push_back(fmt::format("run.seed={}", seeds[k]));
        dem::RunOptions o = opt;
        o.out_dir = opt.out_dir / fmt::format("seed_{}", seeds[k]);
        eprint("tabor: seed {} ({} of {}) -> {}\n", seeds[k], k + 1, seeds.size(), o.out_dir.string());
        try {
            e.runs.push_back(run(path, sk, o));
        } catch (const std::exception& ex) {
            // The first seed's bad input is refused before anything is written (the caller's exit 2).
            // A later seed's (e.g. a factory that cannot place its count with this seed) comes after
            // the earlier seeds' outputs: a failed run, which keeps them, not "bad input".
            if (k == 0) throw;
            RunOutcome failed;
            failed.out_dir = o.out_dir;
            failed.seed = seeds[k];
            failed.result.status = dem::RunStatus::failed;
            failed.result.message = fmt::format("seed {}: {}", seeds[k], ex.what());
            e.runs.push_back(std::move(failed));
        }
        if (!e.runs.back().finished()) return e;
        summaries.push_back(e.runs.back().result.summary);
        scenario_name = summaries.back().value("scenario", "");
        runs.push_back(fmt::format("seed_{}/summary.json", seeds[k]));
    }
    nlohmann::json j = aggregate_seed_summaries(summaries);
    j["tabor_version"] = TABOR_VERSION;
    j["scenario"] = scenario_name;
    j["input_file"] = path;
    j["overrides"] = overrides;
    j["runs"] = runs;
    j["verification"] = summaries.front().value("verification", nlohmann::json::object());
    write_text_file_atomic(opt.out_dir / "summary.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    e.summary = std::move(j);
    return e;
}

nlohmann::json aggregate_seed_summaries(const std::vector<nlohmann::json>& summaries) {
    static const std::set<std::string> bookkeeping = {"seed", "threads", "steps", "steps_this_invocation", "wall_time_s",
                                                      "particle_steps_per_second", "neighbour_list_builds", "neighbour_skin_m", "spatial_sorts",
                                                      "time_step_s", "rayleigh_time_step_s", "time_step_fraction_of_rayleigh"};
    std::map<std::string, std::vector<double>> values;
    std::vector<std::string> order;
    auto add = [&](const std::string& key, const nlohmann::json& v) {
        if (!v.is_number() || v.is_boolean()) return;
        const double x = v.get<double>();
        if (!std::isfinite(x)) return;
        if (!values.count(key)) order.push_back(key);
        values[key].push_back(x);
    };
    for (const nlohmann::json& s : summaries) {
        for (const auto& [k, v] : s.items()) {
            if (bookkeeping.count(k)) continue;
            add(k, v);
        }
        if (s.contains("final"))
            for (const auto& [k, v] : s["final"].items()) add("final." + k, v);
    }
    nlohmann::json obs = nlohmann::json::object();
    for (const std::string& k : order) {
        const std::vector<double>& x = values[k];
        double mean = 0.0;
        for (double v : x) mean += v;
        mean /= static_cast<double>(x.size());
        double ss = 0.0;
        for (double v : x) ss += (v - mean) * (v - mean);
        const double sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
        obs[k] = {{"mean", mean}, {"std", sd}, {"count", x.size()}, {"values", x}};
    }
    nlohmann::json j;
    j["seeds"] = nlohmann::json::array();
    for (const nlohmann::json& s : summaries) j["seeds"].push_back(s.value("seed", 0));
    j["observables"] = obs;
    return j;
}

}  // namespace tabor::scenarios
