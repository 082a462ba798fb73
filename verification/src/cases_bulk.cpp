// Tabor verification — convergence of the bulk readouts in the time step: the quick heap and
// uniaxial presets at 0.4, 0.2, 0.1 and 0.05 of the Rayleigh step over several seeds, each
// fraction compared with the next finer one. The reference of each check is the same preset at
// half the time step; the tolerance is the seed scatter (2 standard errors of the difference of
// the two means), so a check fails where halving the step moves a readout by more than the
// scatter of the seeds can explain. Runs are cached under the verify output directory (one
// folder per preset, fraction and seed), so an interrupted study resumes and a rerun re-renders.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "tabor/core/binary_io.hpp"
#include "tabor/verification/harness.hpp"
#include "tabor/scenarios/drivers.hpp"
#include "tabor/scenarios/run.hpp"

namespace tabor::verification {

namespace {

namespace fs = std::filesystem;

struct Readout {
    const char* key;    ///< summary key
    const char* label;  ///< for the report
};

struct BulkPreset {
    const char* name;                    ///< the series' name (its cache folder)
    const char* file;                    ///< under examples/
    std::vector<std::string> overrides;  ///< beyond the time step, the seed and no output files
    std::vector<double> fractions;       ///< of the Rayleigh step, coarse to fine
    std::vector<Readout> readouts;
};

/// The readouts a calibration campaign uses (examples/calibration/pa6_quick.toml; the peak
/// strength is not one: the unconfined curves of the static/kinetic rule rarely have a peak).
/// The quick presets of the PA6 campaign (examples/calibration/pa6_uniaxial_quick.toml and
/// pa6_heap_quick.toml: the shipped presets before their lid speeds doubled and their pour factory
/// went from 2 000 to 200 placement attempts a step), and that heap at a tenth of its
/// particle–particle rolling friction (0.01, where it builds a low cone rather than the steep heaps
/// and columns of μ_r = 0.1 under the static/kinetic type A rule), each at 0.4 … 0.05 of the
/// Rayleigh step: a heap run at 0.05 (about 6 million steps) costs 10–15 min on one core of the
/// 2-core reference machine beside one other job.
const std::vector<BulkPreset>& bulk_presets() {
    static const std::vector<BulkPreset> p = {
        {"heap", "calibration/pa6_heap_quick.toml", {}, {0.4, 0.2, 0.1, 0.05}, {{"angle_of_repose_deg", "angle of repose (deg)"}}},
        {"heap_mur0.01", "calibration/pa6_heap_quick.toml", {"interactions.0.rolling_friction=0.01"}, {0.4, 0.2, 0.1, 0.05}, {{"angle_of_repose_deg", "angle of repose (deg)"}}},
        {"uniaxial", "calibration/pa6_uniaxial_quick.toml", {}, {0.4, 0.2, 0.1, 0.05},
         {{"unconfined_yield_strength_pa", "unconfined yield strength (Pa)"}, {"porosity_at_consolidation", "porosity at 988 Pa"}}},
    };
    return p;
}

constexpr unsigned kSeeds = 3;

/// The summary of one run: from the cache when its folder holds a summary of the same effective
/// input and Tabor version, else run now (one thread; the summary is written last, atomically,
/// by the runner, so a folder without it is an unfinished run and is run again).
nlohmann::json run_or_cached(const BulkPreset& preset, double fraction, unsigned seed, const fs::path& dir) {
    const std::string file = std::string(TABOR_SOURCE_DIR) + "/examples/" + preset.file;
    std::vector<std::string> overrides = {fmt::format("run.timestep_fraction_of_rayleigh={}", fraction), fmt::format("run.seed={}", seed),
                                          "output.vtk=false", "scenario.figures=false"};
    overrides.insert(overrides.end(), preset.overrides.begin(), preset.overrides.end());
    const std::unique_ptr<dem::Scenario> sc = scenarios::load(file, overrides);
    const nlohmann::json inputs = dem::config_as_json(sc->effective_config);
    const fs::path summary = dir / "summary.json";
    if (fs::exists(summary)) {
        std::ifstream in(summary);
        nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
        if (!j.is_discarded() && j.value("tabor_version", "") == TABOR_VERSION && j.contains("inputs") && j["inputs"] == inputs) return j;
    }
    dem::RunOptions opt;
    opt.out_dir = dir;
    opt.threads = 1;
    opt.quiet = true;
    opt.progress = false;
    // An interrupted run (Ctrl-C writes a checkpoint) continues from its checkpoint; one the
    // runner refuses (written by another input) is run again from the start.
    const fs::path checkpoint = dir / "checkpoint.tabor";
    if (fs::exists(checkpoint) && !fs::exists(summary)) opt.restart_file = checkpoint.string();
    fmt::print(stderr, "  bulk_timestep_convergence: {} at {} of the Rayleigh step, seed {}{}\n", preset.name, fraction, seed,
               opt.restart_file.empty() ? "" : " (continued from its checkpoint)");
    scenarios::RunOutcome o;
    try {
        o = scenarios::run(file, overrides, opt);
    } catch (const CheckpointError& e) {
        fmt::print(stderr, "  bulk_timestep_convergence: checkpoint refused ({}); running from the start\n", e.what());
        opt.restart_file.clear();
        o = scenarios::run(file, overrides, opt);
    }
    if (o.result.status == dem::RunStatus::interrupted)
        throw VerifyInterrupted(fmt::format("bulk_timestep_convergence: interrupted in {} at {}, seed {}; run it again to continue from the checkpoint {}",
                                            preset.name, fraction, seed, checkpoint.string()));
    if (!o.finished()) {
        fmt::print(stderr, "  bulk_timestep_convergence: {} at {}, seed {}: the run did not finish: {}\n", preset.name, fraction, seed, o.result.message);
        return nlohmann::json{{"failed", o.result.message}};
    }
    return o.result.summary;
}

struct Stats {
    int n = 0, runs = 0;
    double mean = NAN, sd = NAN;
};

Stats stats_of(const std::vector<nlohmann::json>& summaries, const char* key) {
    Stats s;
    std::vector<double> v;
    for (const auto& j : summaries) {
        ++s.runs;
        if (j.contains("heap_ok") && !j["heap_ok"].get<bool>()) continue;
        if (j.contains(key) && j[key].is_number() && std::isfinite(j[key].get<double>())) v.push_back(j[key].get<double>());
    }
    s.n = static_cast<int>(v.size());
    if (v.empty()) return s;
    double m = 0.0;
    for (double x : v) m += x;
    m /= s.n;
    double ss = 0.0;
    for (double x : v) ss += (x - m) * (x - m);
    s.mean = m;
    s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : NAN;
    return s;
}

}  // namespace

CaseResult bulk_timestep_convergence_case(const fs::path& out_dir) {
    CaseResult res;
    const std::string name = "bulk_timestep_convergence";
    const fs::path root = out_dir / name;
    nlohmann::json table = nlohmann::json::array();
    nlohmann::json converged = nlohmann::json::object();
    for (const BulkPreset& p : bulk_presets()) {
        std::vector<std::vector<nlohmann::json>> by_fraction;
        const std::vector<double>& fractions = p.fractions;
        for (double f : fractions) {
            std::vector<nlohmann::json> runs;
            for (unsigned s = 1; s <= kSeeds; ++s)
                runs.push_back(run_or_cached(p, f, s, root / p.name / fmt::format("f{}", f) / fmt::format("seed_{}", s)));
            by_fraction.push_back(std::move(runs));
        }
        for (const Readout& r : p.readouts) {
            Curve cv{name, fmt::format("{}_{}", p.name, r.key), "fraction of the Rayleigh step", r.label, {"mean", "mean - sd", "mean + sd"}, {}, {{}, {}, {}}, true, false};
            std::vector<Stats> st;
            for (std::size_t k = 0; k < fractions.size(); ++k) {
                st.push_back(stats_of(by_fraction[k], r.key));
                cv.x.push_back(fractions[k]);
                cv.y[0].push_back(st.back().mean);
                cv.y[1].push_back(st.back().mean - st.back().sd);
                cv.y[2].push_back(st.back().mean + st.back().sd);
                nlohmann::json values = nlohmann::json::array();
                for (const auto& j : by_fraction[k]) values.push_back(j.contains(r.key) ? j[r.key] : nlohmann::json(nullptr));
                table.push_back({{"preset", p.name}, {"readout", r.key}, {"fraction", fractions[k]}, {"mean", st.back().mean},
                                 {"sd", st.back().sd}, {"with_readout", st.back().n}, {"runs", st.back().runs}, {"values", values}});
            }
            res.curves.push_back(std::move(cv));
            // Each fraction against the next finer one; the coarsest fraction from which every
            // finer pair agrees is the converged one for this readout.
            double finest_agreeing = NAN;
            bool all_finer_agree = true;
            for (std::size_t k = fractions.size() - 1; k-- > 0;) {
                const Stats& a = st[k];
                const Stats& b = st[k + 1];
                const double se = std::sqrt((a.n > 1 ? a.sd * a.sd / a.n : NAN) + (b.n > 1 ? b.sd * b.sd / b.n : NAN));
                const std::string q = fmt::format("{}.{} at {} vs {}", p.name, r.key, fractions[k], fractions[k + 1]);
                const std::string src = fmt::format("the same preset at {} of the Rayleigh step, {} seeds; scale: standard error of the difference of the means", fractions[k + 1], kSeeds);
                res.checks.push_back(make_check_on_scale(name, q, a.mean, b.mean, se, 2.0, src, fractions[k],
                                                         fmt::format("with readout: {}/{} and {}/{} runs", a.n, a.runs, b.n, b.runs)));
                all_finer_agree = all_finer_agree && res.checks.back().passed;
                if (all_finer_agree) finest_agreeing = fractions[k];
            }
            converged[fmt::format("{}.{}", p.name, r.key)] = std::isfinite(finest_agreeing) ? nlohmann::json(finest_agreeing) : nlohmann::json(nullptr);
        }
    }
    res.extra["table"] = table;
    res.extra["largest_converged_fraction"] = converged;
    res.extra["rule"] = "a readout is converged at fraction f when it agrees with f/2, and every finer pair agrees too, within 2 standard errors of the difference of the seed means";
    return res;
}

std::vector<Case> bulk_cases() {
    Case c{"bulk_timestep_convergence",
           "Quick heap and uniaxial readouts at 0.4-0.05 of the Rayleigh step, 3 seeds each: each fraction against half of it, within the seed scatter",
           false, nullptr, [](bool, const fs::path& out) { return bulk_timestep_convergence_case(out); }};
    return {c};
}

}  // namespace tabor::verification
