// The gap diagnosis: its scoring against closed forms (Gaussian integrals), the campaign file's
// [[effects]] and [[selfcheck]] tables with their refusals, and diagnose()/selfcheck() end to end
// on analytic "runs" (the run function is replaced; the campaigns, cache, emulators, history
// matching and ranking are the real ones).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "support/fixtures.hpp"
#include "tabor/calibration/campaign.hpp"
#include "tabor/calibration/diagnose.hpp"
#include "tabor/calibration/selfcheck.hpp"
#include "tabor/core/config.hpp"

namespace fs = std::filesystem;
namespace tc = tabor::calibration;

namespace {

fs::path temp_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("tabor_diagnose_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// One observable per row: predictions m = f(u) with no emulator variance on a grid of n
/// candidates u ∈ (0, 1).
std::vector<std::vector<tc::Prediction>> grid_predictions(const std::vector<double (*)(double)>& f, std::size_t n) {
    std::vector<std::vector<tc::Prediction>> p(f.size());
    for (std::size_t j = 0; j < f.size(); ++j)
        for (std::size_t c = 0; c < n; ++c) p[j].push_back({f[j]((c + 0.5) / n), 0.0});
    return p;
}

tc::Measurement value(double z, double sd) {
    tc::Measurement m;
    m.value = z;
    m.sd = sd;
    return m;
}

/// The analytic simulator of analytic_diagnosis.toml: a = u + 0.3 v_decoy, b = u + 0.3 v_offset,
/// with a seed scatter of ±0.005 (seed 1: +, seed 2: −).
tc::RunFunction analytic() {
    return [](const tc::RunRequest& r, const fs::path&) {
        const double u = r.parameters.at("x");
        const double noise = r.seed % 2 == 1 ? 0.005 : -0.005;
        const auto extra = [&](const char* k) { return r.parameters.count(k) ? r.parameters.at(k) : 0.0; };
        tc::RunRecord rec;
        rec.status = "finished";
        rec.readout = {{"a", u + 0.3 * extra("v_decoy") + noise}, {"b", u + 0.3 * extra("v_offset") + noise}};
        return rec;
    };
}

}  // namespace

// Two observables equal to the one parameter u (uniform prior), z1 = 0.4, z2 = 0.6, σ = 0.1, no
// emulator variance. Held out, observable 1 is predicted from the posterior of u given z2,
// N(0.6, σ²) (its truncation to [0, 1] removes 3e-5 of the mass), so z1's predictive is
// N(0.6, 2σ²) and lpd_loo = log(σ/√(2σ²)) − (0.2)²/(4σ²) − ½ log 2π = −2.26551. In sample the
// posterior given both is N(0.5, σ²/2), the predictive N(0.5, 1.5σ²):
// lpd_in = log(1/√1.5) − (0.1)²/(3σ²) − ½ log 2π = −1.45498. Sums over 20 000 grid points.
TEST(Diagnose, HeldOutScoreMatchesTheGaussianIntegrals) {
    const auto id = +[](double u) { return u; };
    const auto p = grid_predictions({id, id}, 20000);
    const std::vector<std::vector<char>> none(2, std::vector<char>(20000, 0));
    const tc::ModelEvaluation ev = tc::evaluate_model({value(0.4, 0.1), value(0.6, 0.1)}, p, none, tc::JointRule::max);
    const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
    const double loo = std::log(1.0 / std::sqrt(2.0)) - 0.04 / 0.04 - half_log_2pi;
    const double in = std::log(1.0 / std::sqrt(1.5)) - 0.01 / 0.03 - half_log_2pi;
    EXPECT_NEAR(ev.lpd_loo[0], loo, 2e-3);
    EXPECT_NEAR(ev.lpd_loo[1], loo, 2e-3);
    EXPECT_NEAR(ev.lpd_in[0], in, 2e-3);
    EXPECT_NEAR(ev.elpd, 2 * loo, 4e-3);
    EXPECT_NEAR(ev.p_loo, 2 * (in - loo), 4e-3);
    // the held-out prediction of observable 1: the posterior of u given z2, mean 0.6, sd 0.1
    EXPECT_NEAR(ev.heldout_mean[0], 0.6, 1e-3);
    EXPECT_NEAR(ev.heldout_sd[0], 0.1, 1e-3);
    // the misfit: at u = 0.5 both are 1 sd off
    EXPECT_NEAR(ev.misfit, 1.0, 1e-3);
}

// A parameter per observable does not win by that alone: where the data agree with the
// one-parameter model (z1 = z2 = 0.5, σ = 0.05), a model whose observable 1 follows a free
// parameter v (a = v, b = u) predicts z1 held out from the prior of v, density 1 on [0, 1]
// (lpd = log σ = −3.0), while the base predicts N(0.5, 2σ²) (lpd = −1.265): the base scores
// higher although both fit in sample. Where the data conflict (z1 = 0.2, z2 = 0.8) the base's
// held-out prediction is 0.6/(√2 σ) = 8.5 sd off and the free model wins.
TEST(Diagnose, AFreeParameterPerObservableScoresWorseWhereTheDataAgree) {
    const std::size_t n = 300;
    std::vector<std::vector<tc::Prediction>> base(2), free(2);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < n; ++k) {
            const double u = (i + 0.5) / n, v = (k + 0.5) / n;
            base[0].push_back({u, 0.0});
            base[1].push_back({u, 0.0});
            free[0].push_back({v, 0.0});
            free[1].push_back({u, 0.0});
        }
    const std::vector<std::vector<char>> none(2, std::vector<char>(n * n, 0));
    const auto agree = std::vector<tc::Measurement>{value(0.5, 0.05), value(0.5, 0.05)};
    const tc::ModelEvaluation b = tc::evaluate_model(agree, base, none, tc::JointRule::max);
    const tc::ModelEvaluation f = tc::evaluate_model(agree, free, none, tc::JointRule::max);
    EXPECT_NEAR(f.lpd_loo[0], std::log(0.05), 1e-2);
    EXPECT_NEAR(b.lpd_loo[0], std::log(1.0 / std::sqrt(2.0)) - 0.5 * std::log(2.0 * M_PI), 1e-2);
    EXPECT_LT(tc::score_gain(f, b).gain, -1.0);
    const auto conflict = std::vector<tc::Measurement>{value(0.2, 0.05), value(0.8, 0.05)};
    const tc::ModelEvaluation b2 = tc::evaluate_model(conflict, base, none, tc::JointRule::max);
    const tc::ModelEvaluation f2 = tc::evaluate_model(conflict, free, none, tc::JointRule::max);
    EXPECT_GT(tc::score_gain(f2, b2).gain, 10.0);
    EXPECT_GT(b2.misfit, 3.0);
    EXPECT_LT(f2.misfit, 0.05);  // 0: the grid's half spacing 1/600 over σ = 0.05 is 0.033
}

// An interval measurement scores log P(a ≤ f ≤ b): 0 for an emulator mean inside it with no
// variance; candidates ruled out for an observable (no readout) carry no weight.
TEST(Diagnose, IntervalsAndRuledOutCandidates) {
    const auto id = +[](double u) { return u; };
    const auto p = grid_predictions({id, id}, 1000);
    tc::Measurement band;
    band.interval = true;
    band.lower = 0.2;
    band.upper = 0.4;
    std::vector<std::vector<char>> out(2, std::vector<char>(1000, 0));
    // observable 0 measured at 0.3 ± 0.02; the band is met wherever 0.2 ≤ u ≤ 0.4
    const tc::ModelEvaluation ev = tc::evaluate_model({value(0.3, 0.02), band}, p, out, tc::JointRule::max);
    EXPECT_NEAR(ev.lpd_loo[1], 0.0, 1e-3);  // the posterior given z0 lies inside the band
    EXPECT_NEAR(ev.misfit, 0.0, 0.03);  // the grid's half spacing 5e-4 over σ = 0.02 is 0.025
    // rule out u < 0.5 for observable 1: the posterior given z0 (near 0.3) now predicts nothing in the band
    for (std::size_t c = 0; c < 500; ++c) out[1][c] = 1;
    const tc::ModelEvaluation ev2 = tc::evaluate_model({value(0.3, 0.02), band}, p, out, tc::JointRule::max);
    EXPECT_LT(ev2.lpd_loo[1], -20.0);
    EXPECT_GT(ev2.misfit, 3.0);
}

TEST(Diagnose, CampaignEffectsAndSelfcheckCasesAreReadAndExtended) {
    const tc::Campaign c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string());
    ASSERT_EQ(c.effects.size(), 3u);
    ASSERT_EQ(c.selfcheck.size(), 2u);
    EXPECT_EQ(c.observables[0].regime, "first regime");
    const tc::Campaign e = tc::extend(c, c.effect("offset"));
    EXPECT_EQ(e.name, "analytic_diagnosis+offset");
    ASSERT_EQ(e.parameters.size(), 2u);
    EXPECT_EQ(e.parameters[1].name, "v_offset");
    EXPECT_EQ(e.presets[0].overrides.back(), "interactions.0.sliding_friction=0.4");
    EXPECT_EQ(e.design.initial_points, 8 + 8);
    EXPECT_TRUE(e.effects.empty());
    EXPECT_DOUBLE_EQ(c.selfcheck[1].truth.at("v_offset"), 1.0);
}

// Bad [[effects]] / [[selfcheck]] input: refused with file, line and key, before anything runs.
TEST(Diagnose, BadEffectsAndSelfcheckInputIsRefusedWithFileLineAndKey) {
    const fs::path dir = temp_dir("bad");
    std::string good = tabor::test::fixture_text("calibration/analytic_diagnosis.toml");
    const std::string rel = "\"../../../examples/demo/settle_pa6.toml\"";
    good.replace(good.find(rel), rel.size(), "\"" + (fs::path(TABOR_SOURCE_DIR) / "examples/demo/settle_pa6.toml").string() + "\"");
    struct Bad {
        std::string name, from, to, expect;
    };
    const std::vector<Bad> bad = {
        {"switch_without_value", "sets.bed = [\"interactions.0.sliding_friction=0.4\"]", "sets.bed = [\"interactions.0.sliding_friction\"]", "key=value"},
        {"unknown_preset", "sets.bed = [\"interactions.0.sliding_friction=0.6\"]", "sets.heap = [\"interactions.0.sliding_friction=0.6\"]", "[[presets]]"},
        {"clashing_parameter", "name = \"v_decoy\"", "name = \"x\"", "named apart"},
        {"truth_missing", "truth = { x = 0.4, v_offset = 1.0 }", "truth = { x = 0.4 }", "v_offset"},
        {"truth_out_of_range", "truth = { x = 0.5 }", "truth = { x = 1.5 }", "range"},
        {"unknown_effect", "effect = \"offset\"", "effect = \"offsett\"", "[[effects]]"},
        {"effect_named_none", "name = \"switch_only\"", "name = \"none\"", "not \"none\""},
        {"effect_waves_below_minus_one", "name = \"switch_only\"", "name = \"switch_only\"\nwaves = -2", "waves"},
        {"effect_wave_of_no_points", "name = \"switch_only\"", "name = \"switch_only\"\npoints_per_wave = 0", "points_per_wave"},
        {"unknown_refocus_rule", "points_per_extra_parameter = 8\n", "points_per_extra_parameter = 8\nrefocus_when_empty = \"nearest\"\n", "refocus_when_empty"},
        {"negative_threshold", "points_per_extra_parameter = 8\n", "points_per_extra_parameter = 8\nmin_score_gain_nats = -1\n", "min_score_gain_nats"},
    };
    for (const Bad& b : bad) {
        std::string text = good;
        const auto at = text.find(b.from);
        ASSERT_NE(at, std::string::npos) << b.name;
        text.replace(at, b.from.size(), b.to);
        const fs::path f = dir / (b.name + ".toml");
        std::ofstream(f) << text;
        try {
            tc::load_campaign(f.string());
            ADD_FAILURE() << b.name << ": accepted";
        } catch (const tabor::ConfigError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find(f.string() + ":"), std::string::npos) << b.name << ": " << msg;
            EXPECT_NE(msg.find(b.expect), std::string::npos) << b.name << ": " << msg;
        }
    }
    fs::remove_all(dir);
}

// End to end on the analytic simulator. Measurements a = 0.4, b = 0.7 (σ = 0.03): the base model
// (a = b = u) cannot meet both (the best u = 0.55 is 5 σ from each), "offset" meets both at
// u = 0.4, v = 1, "decoy" would need v = −1, outside its range, and "switch_only" changes nothing.
// The diagnosis must report the gap, rank "offset" first as needed with its misfit within the
// cut-off, and not need "switch_only" or "decoy" (decoy may help: its extra spread makes the
// held-out values less improbable, but its model cannot close the gap). On data of the base model (a = b = 0.5) it must
// report no gap.
TEST(Diagnose, AnalyticGapIsLocatedAndTheRightEffectRankedFirst) {
    const fs::path out = temp_dir("analytic");
    tc::Campaign c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string(),
                                       {"observables.0.value=0.4", "observables.1.value=0.7"});
    tc::DiagnoseOptions o;
    o.out_dir = out / "gap";
    o.run = analytic();
    o.progress = false;
    const nlohmann::json d = tc::diagnose(c, o);
    EXPECT_TRUE(d["where"]["gap"].get<bool>());
    ASSERT_EQ(d["where"]["conflicting_pairs"].size(), 1u);
    EXPECT_GT(d["where"]["misfit"].get<double>(), 4.0);
    EXPECT_EQ(d["verdict"]["top"], "offset");
    EXPECT_EQ(d["verdict"]["needed"], nlohmann::json::array({"offset"}));
    const auto& top = d["effects"][0];
    EXPECT_TRUE(top["gap_closed"].get<bool>()) << top.dump();
    // its emulators (of functions linear in u and v, from 16 points) are far surer at the match
    // than σ = 0.03: the match is confirmed, not the emulators' doubt
    EXPECT_TRUE(top["unsure_at_argmin"].empty()) << top["emulated_at_argmin"].dump();
    EXPECT_TRUE(top["needed_confirmed"].get<bool>());
    EXPECT_TRUE(d["verdict"]["needed_unconfirmed"].empty());
    EXPECT_GT(top["shrink_fraction"].get<double>(), 0.5);
    EXPECT_NEAR(top["extra_parameters"][0]["at_least_misfit"].get<double>(), 1.0, 0.25);
    for (const auto& e : d["effects"])
        if (e["name"] != "offset") {
            EXPECT_FALSE(e["needed"].get<bool>()) << e["name"];
            EXPECT_FALSE(e["gap_closed"].get<bool>()) << e["name"];
        }
    // the best run, no emulator: on the base model a = b = u, and the two seeds' ±0.005 average
    // out, leaving a seed-mean variance of (2 · 0.005²)/2 = 2.5e-5; so the best point's joint
    // implausibility is max(|u − 0.4|, |u − 0.7|)/√(0.03² + 2.5e-5), at least 0.15/0.0304 = 4.93
    const auto& rm = d["base"]["run_match"];
    const double u_best = rm["at"]["x"].get<double>();
    EXPECT_NEAR(rm["least_joint_implausibility"].get<double>(), std::max(std::fabs(u_best - 0.4), std::fabs(u_best - 0.7)) / std::sqrt(9e-4 + 2.5e-5), 1e-9);
    EXPECT_GE(rm["least_joint_implausibility"].get<double>(), 0.15 / std::sqrt(9e-4 + 2.5e-5) - 1e-12);
    EXPECT_FALSE(rm["matched"].get<bool>());
    EXPECT_EQ(rm["design_points"], 8);
    EXPECT_TRUE(fs::exists(out / "gap" / "diagnosis.json"));
    EXPECT_TRUE(fs::exists(out / "gap" / "effects" / "offset" / "calibration.json"));
    // --cached-only regenerates the same ranking from the cache without running anything; an
    // effect whose runs are not cached is skipped, and a base model without its runs is an error
    tc::DiagnoseOptions again = o;
    again.out_dir = out / "again";
    again.cache_dir = out / "gap" / "cache";
    again.cached_only = true;
    again.run = [](const tc::RunRequest&, const fs::path&) -> tc::RunRecord { throw std::logic_error("a run was started"); };
    const nlohmann::json a = tc::diagnose(c, again);
    ASSERT_EQ(a["effects"].size(), d["effects"].size());
    for (std::size_t k = 0; k < d["effects"].size(); ++k) {
        EXPECT_EQ(a["effects"][k]["name"], d["effects"][k]["name"]);
        EXPECT_DOUBLE_EQ(a["effects"][k]["score_gain"].get<double>(), d["effects"][k]["score_gain"].get<double>());
    }
    tc::Campaign more = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string(),
                                          {"observables.0.value=0.4", "observables.1.value=0.7", "diagnosis.points_per_extra_parameter=9"});
    const nlohmann::json s = tc::diagnose(more, again);
    EXPECT_EQ(s["effects"].size(), 1u);  // switch_only: no extra parameter, its 8 points cached
    EXPECT_EQ(s["effects_skipped"].size(), 2u);
    again.cache_dir = out / "empty_cache";
    EXPECT_THROW(tc::diagnose(c, again), tc::NotCachedError);

    c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string());
    o.out_dir = out / "null";
    const nlohmann::json n = tc::diagnose(c, o);
    EXPECT_FALSE(n["where"]["gap"].get<bool>());
    EXPECT_TRUE(n["verdict"]["needed"].empty());
    fs::remove_all(out);
}

// An effect's own refocusing wave, on the analytic simulator with the gap of the test above
// (a = 0.4, b = 0.7, σ = 0.03). For "decoy" (a = u + 0.3 v) the joint implausibility (max rule)
// is least, 5σ, at v = 0, u = 0.55; the candidates within one unit of it have |u − 0.7| ≤ 6σ and
// u + 0.3 v − 0.4 ≤ 6σ, so u ∈ [0.52, 0.58]: the wave must go there (where the conflict is least),
// not into the union of the single-observable sets (u ≤ 0.49 or u ≥ 0.61 at v = 0). Regenerated
// from a cache without the wave's runs, the effect is reported from its first wave and says so.
TEST(Diagnose, AnEffectsOwnWaveGoesWhereTheConflictIsLeastAndMayBeMissingFromTheCache) {
    const fs::path out = temp_dir("effect_wave");
    const std::vector<std::string> gap = {"observables.0.value=0.4", "observables.1.value=0.7"};
    tc::Campaign c0 = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string(), gap);
    tc::DiagnoseOptions o;
    o.out_dir = out / "first";
    o.cache_dir = out / "cache";
    o.run = analytic();
    o.progress = false;
    o.only_effects = {"decoy"};
    const nlohmann::json d0 = tc::diagnose(c0, o);
    ASSERT_EQ(d0["effects"].size(), 1u);
    EXPECT_EQ(d0["effects"][0]["waves_run"], 0);

    std::vector<std::string> with_wave = gap;
    with_wave.push_back("effects.1.waves=1");
    with_wave.push_back("effects.1.points_per_wave=6");
    const tc::Campaign c1 = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string(), with_wave);
    EXPECT_EQ(c1.effects[1].waves, 1);
    EXPECT_EQ(tc::extend(c1, c1.effects[1]).design.waves, 1);
    EXPECT_EQ(tc::extend(c1, c1.effects[0]).design.waves, 0);  // the others keep [diagnosis] waves
    // read from the cache without the wave's runs: the first wave's result, and why
    tc::DiagnoseOptions cached = o;
    cached.out_dir = out / "cached";
    cached.cached_only = true;
    cached.run = [](const tc::RunRequest&, const fs::path&) -> tc::RunRecord { throw std::logic_error("a run was started"); };
    const nlohmann::json dc = tc::diagnose(c1, cached);
    ASSERT_EQ(dc["effects"].size(), 1u);
    const auto& ec = dc["effects"][0];
    EXPECT_EQ(ec["waves_planned"], 1);
    EXPECT_EQ(ec["waves_run"], 0);
    ASSERT_TRUE(ec["waves_not_run"].is_object());
    EXPECT_EQ(ec["waves_not_run"]["from_wave"], 1);
    EXPECT_DOUBLE_EQ(ec["misfit_after"].get<double>(), d0["effects"][0]["misfit_after"].get<double>());
    // run: the wave's 6 points lie where the conflict is least
    o.out_dir = out / "wave";
    const nlohmann::json d1 = tc::diagnose(c1, o);
    const auto& e1 = d1["effects"][0];
    EXPECT_EQ(e1["waves_run"], 1);
    EXPECT_TRUE(e1["waves_not_run"].is_null());
    EXPECT_EQ(e1["design_points"], 16 + 6);
    const nlohmann::json cal = nlohmann::json::parse(std::ifstream(out / "wave" / "effects" / "decoy" / "calibration.json"));
    int in_wave = 0;
    for (const auto& p : cal["design_points"])
        if (p["wave"] == 1) {
            ++in_wave;
            const double u = p["parameters"]["x"].get<double>();
            EXPECT_GT(u, 0.50) << p.dump();
            EXPECT_LT(u, 0.60) << p.dump();
        }
    EXPECT_EQ(in_wave, 6);
    // a wave's points are cached like the first's: read again from the cache, the same result
    cached.out_dir = out / "cached_again";
    const nlohmann::json da = tc::diagnose(c1, cached);
    EXPECT_EQ(da["effects"][0]["waves_run"], 1);
    EXPECT_DOUBLE_EQ(da["effects"][0]["score_gain"].get<double>(), e1["score_gain"].get<double>());
    fs::remove_all(out);
}

// Confirmation waves, on the analytic simulator with the gap a = 0.4, b = 0.7. With σ = 0.001 the
// measurements are sharper than the runs' own seed scatter (±0.005, which the emulators' nugget
// keeps at every point), so "offset" (exact at u = 0.4, v = 1) stays needed but unconfirmed
// whatever is run. One allowed confirmation wave runs and the limit stops it; with three allowed,
// the second adds no point (its candidates lie within the design's spacing of the points run) and
// that ends them. With σ = 0.03
// (the test above) "offset" is confirmed on its first design and no wave runs. From a cache that
// lacks the confirmation wave, --cached-only reports the first design and says the wave did not run.
TEST(Diagnose, ConfirmationWavesRunWhileAnEffectIsNeededButUnconfirmedAndStopAtTheirLimit) {
    const fs::path out = temp_dir("confirm");
    const std::string fixture = tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string();
    const std::vector<std::string> sharp = {"observables.0.value=0.4", "observables.1.value=0.7", "observables.0.sd=0.001",
                                            "observables.1.sd=0.001", "diagnosis.points_per_wave=4"};
    tc::DiagnoseOptions o;
    o.cache_dir = out / "cache";
    o.run = analytic();
    o.progress = false;
    o.only_effects = {"offset"};
    // without confirmation waves: needed, unconfirmed (the emulators' nugget exceeds σ at the match)
    o.out_dir = out / "none";
    const nlohmann::json d0 = tc::diagnose(tc::load_campaign(fixture, sharp), o);
    ASSERT_EQ(d0["effects"].size(), 1u);
    const auto& e0 = d0["effects"][0];
    ASSERT_TRUE(e0["needed"].get<bool>()) << e0.dump();
    ASSERT_FALSE(e0["needed_confirmed"].get<bool>()) << e0["emulated_at_argmin"].dump();
    EXPECT_EQ(e0["confirm_waves_run"], 0);
    EXPECT_EQ(e0["waves_run"], 0);
    // from the cache of that run: the confirmation wave is not there
    std::vector<std::string> confirm1 = sharp;
    confirm1.push_back("diagnosis.confirm_waves=1");
    tc::DiagnoseOptions cached = o;
    cached.out_dir = out / "cached";
    cached.cached_only = true;
    cached.run = [](const tc::RunRequest&, const fs::path&) -> tc::RunRecord { throw std::logic_error("a run was started"); };
    const nlohmann::json dc = tc::diagnose(tc::load_campaign(fixture, confirm1), cached);
    const auto& ec = dc["effects"][0];
    EXPECT_EQ(ec["waves_run"], 0);
    ASSERT_TRUE(ec["waves_not_run"].is_object()) << ec.dump();
    EXPECT_EQ(ec["waves_not_run"]["from_wave"], 1);
    EXPECT_EQ(ec["confirm_waves_run"], 0);  // tried, not run
    EXPECT_DOUBLE_EQ(ec["misfit_after"].get<double>(), e0["misfit_after"].get<double>());
    // run with one confirmation wave: it runs (points where the conflict is least) and the limit stops
    // it, the effect still unconfirmed
    o.out_dir = out / "one";
    const nlohmann::json d1 = tc::diagnose(tc::load_campaign(fixture, confirm1), o);
    const auto& e1 = d1["effects"][0];
    EXPECT_EQ(e1["confirm_waves_run"], 1);
    EXPECT_EQ(e1["waves_run"], 1);
    EXPECT_EQ(e1["waves_planned"], 1);
    EXPECT_FALSE(e1["needed_confirmed"].get<bool>());
    EXPECT_FALSE(e1.contains("confirm_waves_stopped"));
    const auto points_per_wave = [&](const fs::path& dir) {
        std::vector<int> n(4, 0);
        const nlohmann::json cal = nlohmann::json::parse(std::ifstream(dir / "effects" / "offset" / "calibration.json"));
        for (const auto& p : cal["design_points"]) ++n.at(p["wave"].get<std::size_t>());
        return n;
    };
    const std::vector<int> n1 = points_per_wave(out / "one");
    EXPECT_EQ(n1[0], 16);
    EXPECT_GE(n1[1], 1);
    EXPECT_LE(n1[1], 4);  // at most points_per_wave (fewer where the candidates lie closer than the design's spacing)
    // with three allowed: the sharper emulators of the second wave leave its candidates within the
    // spacing of the points already run; a wave that adds no point ends the confirmation waves
    std::vector<std::string> confirm3 = sharp;
    confirm3.push_back("diagnosis.confirm_waves=3");
    o.out_dir = out / "three";
    const nlohmann::json d3 = tc::diagnose(tc::load_campaign(fixture, confirm3), o);
    const auto& e3 = d3["effects"][0];
    const std::vector<int> n3 = points_per_wave(out / "three");
    EXPECT_EQ(n3[1], n1[1]);  // the same first wave, from the cache
    EXPECT_EQ(e3["confirm_waves_run"], 2);
    EXPECT_EQ(n3[2], 0);
    EXPECT_TRUE(e3.contains("confirm_waves_stopped")) << e3.dump();
    EXPECT_FALSE(e3["needed_confirmed"].get<bool>());
    // σ = 0.03: confirmed on the first design, no confirmation wave
    std::vector<std::string> wide = {"observables.0.value=0.4", "observables.1.value=0.7", "diagnosis.confirm_waves=2"};
    o.out_dir = out / "wide";
    const nlohmann::json dw = tc::diagnose(tc::load_campaign(fixture, wide), o);
    EXPECT_TRUE(dw["effects"][0]["needed_confirmed"].get<bool>());
    EXPECT_EQ(dw["effects"][0]["confirm_waves_run"], 0);
    EXPECT_EQ(dw["effects"][0]["waves_run"], 0);
    fs::remove_all(out);
}

// The self-check on the analytic simulator: the null case reports no gap and the withheld
// "offset" is identified; the truth runs use seeds the design does not (1001, 1002).
TEST(Diagnose, SelfcheckIdentifiesTheWithheldEffectAndPassesTheNullCase) {
    const fs::path out = temp_dir("selfcheck");
    const tc::Campaign c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic_diagnosis.toml").string());
    tc::SelfcheckOptions o;
    o.out_dir = out;
    o.run = analytic();
    o.progress = false;
    const nlohmann::json r = tc::selfcheck(c, o);
    ASSERT_EQ(r["cases"].size(), 2u);
    EXPECT_TRUE(r["null_case_passed"].get<bool>()) << r["cases"][0].dump();
    EXPECT_EQ(r["cases"][1]["verdict"], "identified") << r["cases"][1].dump();
    EXPECT_EQ(r["identified"].get<int>(), 1);
    EXPECT_TRUE(r["passed"].get<bool>());
    EXPECT_TRUE(fs::exists(out / "selfcheck.json"));
    fs::remove_all(out);
}

// The shipped PA6 catalogue: every effect's switches and parameters resolve in both presets (the
// scenario reader accepts the runs at the centre of each extended model's range), and the
// readout effect runs exactly the base model's runs.
TEST(Diagnose, ShippedPa6CatalogueResolves) {
    const tc::Campaign c = tc::load_campaign((fs::path(TABOR_SOURCE_DIR) / "examples/calibration/pa6_quick.toml").string());
    ASSERT_GE(c.effects.size(), 9u);
    // (tabor diagnose also resolves every corner of each model's ranges before it runs anything)
    const auto centre_requests = [](const tc::Campaign& m) {
        std::map<std::string, double> v;
        for (const tc::Parameter& p : m.parameters) v[p.name] = p.scale.to_value(0.5);
        return tc::observable_requests(m, v, 1);
    };
    const auto base = centre_requests(c);
    for (const tc::Effect& e : c.effects) {
        std::vector<std::vector<tc::RunRequest>> r;
        EXPECT_NO_THROW(r = centre_requests(tc::extend(c, e))) << e.name;
        if (e.name == "readout_peak_strength") {
            for (std::size_t o = 0; o < r.size(); ++o) EXPECT_EQ(r[o][0].key, base[o][0].key) << c.observables[o].name;
        }
    }
}

// `tabor diagnose` refuses bad input with exit 2 and writes nothing: an effect switch that the
// scenario reader refuses (named with its effect), an unknown --effect, a campaign without
// [[effects]].
TEST(Diagnose, CliRefusesBadEffectsBeforeAnythingRuns) {
    const fs::path dir = temp_dir("cli");
    std::string good = tabor::test::fixture_text("calibration/analytic_diagnosis.toml");
    const std::string rel = "\"../../../examples/demo/settle_pa6.toml\"";
    good.replace(good.find(rel), rel.size(), "\"" + (fs::path(TABOR_SOURCE_DIR) / "examples/demo/settle_pa6.toml").string() + "\"");
    const auto write = [&](const std::string& name, std::string text) {
        const fs::path f = dir / (name + ".toml");
        std::ofstream(f) << text;
        return f;
    };
    std::string bad_switch = good;
    const std::string sw = "sets.bed = [\"interactions.0.sliding_friction=0.6\"]";
    bad_switch.replace(bad_switch.find(sw), sw.size(), "sets.bed = [\"interactions.0.sliding_fricton=0.6\"]");
    std::string no_effects = good.substr(0, good.find("[[effects]]"));
    struct Case {
        std::string name;
        fs::path file;
        std::string extra, expect;
    };
    const std::vector<Case> cases = {
        {"refused_switch", write("refused_switch", bad_switch), "", "effect 'switch_only'"},
        {"unknown_effect", write("good", good), " --effect offsett", "--effect"},
        {"no_effects", write("no_effects", no_effects), "", "[[effects]]"},
    };
    for (const Case& k : cases) {
        const fs::path out = dir / ("out_" + k.name);
        const std::string cmd = std::string(TABOR_CLI) + " diagnose " + k.file.string() + " --out " + out.string() + k.extra + " --quiet 2>&1";
        std::string msg;
        FILE* p = popen(cmd.c_str(), "r");
        char buf[4096];
        while (p && fgets(buf, sizeof buf, p)) msg += buf;
        const int status = p ? pclose(p) : -1;
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << k.name << ": " << msg;
        EXPECT_NE(msg.find(k.expect), std::string::npos) << k.name << ": " << msg;
        EXPECT_FALSE(fs::exists(out)) << k.name;
    }
    fs::remove_all(dir);
}

namespace {

/// A run function for regenerating committed results: it must never be called.
tc::RunRecord no_run(const tc::RunRequest& r, const fs::path&) { throw std::logic_error("a run was started: " + r.key); }

bool close(const nlohmann::json& a, const nlohmann::json& b) {
    if (a.is_number() && b.is_number()) return std::fabs(a.get<double>() - b.get<double>()) <= 1e-6 * std::max(1.0, std::fabs(b.get<double>()));
    return a == b;
}

}  // namespace

// Regression: the committed quick self-check (reports/selfcheck_quick) regenerates from its run
// cache, without running anything, to the committed confusion table (verdicts, ranks, misfits).
// The reference values are the project's own earlier output: a change that moves them must come
// with the regenerated report.
TEST(Diagnose, CommittedQuickSelfcheckRegeneratesFromItsCache) {
    const fs::path committed = fs::path(TABOR_SOURCE_DIR) / "reports/selfcheck_quick";
    const fs::path out = temp_dir("selfcheck_quick");
    fs::copy(committed / "cache", out / "cache", fs::copy_options::recursive);
    const tc::Campaign c = tc::load_campaign((fs::path(TABOR_SOURCE_DIR) / "examples/calibration/selfcheck_quick.toml").string());
    tc::SelfcheckOptions o;
    o.out_dir = out;
    o.run = no_run;
    o.progress = false;
    const nlohmann::json r = tc::selfcheck(c, o);
    std::ifstream in(committed / "selfcheck.json");
    const nlohmann::json ref = nlohmann::json::parse(in);
    ASSERT_EQ(r["cases"].size(), ref["cases"].size());
    for (std::size_t k = 0; k < ref["cases"].size(); ++k)
        for (const char* key : {"verdict", "passed", "rank", "top", "base_misfit", "misfit_after"})
            EXPECT_TRUE(close(r["cases"][k].value(key, nlohmann::json()), ref["cases"][k].value(key, nlohmann::json())))
                << "case " << k << " " << key << ": " << r["cases"][k].value(key, nlohmann::json()) << " against " << ref["cases"][k].value(key, nlohmann::json());
    EXPECT_EQ(r["null_case_passed"], ref["null_case_passed"]);
    fs::remove_all(out);
}

// Regression: the committed PA6 diagnosis (reports/pa6/diagnosis) regenerates from the PA6 run
// cache with --cached-only to the committed verdict, ranking and misfits.
TEST(Diagnose, CommittedPa6DiagnosisRegeneratesFromTheCache) {
    const fs::path committed = fs::path(TABOR_SOURCE_DIR) / "reports/pa6/diagnosis/diagnosis.json";
    std::ifstream in(committed);
    ASSERT_TRUE(in) << committed;
    const nlohmann::json ref = nlohmann::json::parse(in);
    const fs::path out = temp_dir("pa6");
    fs::create_directories(out / "cache");
    const tc::Campaign c = tc::load_campaign((fs::path(TABOR_SOURCE_DIR) / "examples/calibration/pa6_quick.toml").string());
    tc::DiagnoseOptions o;
    o.out_dir = out;
    // a copy: opening a cache removes the work folders of interrupted runs, and a campaign may be
    // running in the source tree's cache
    for (const auto& e : fs::directory_iterator(fs::path(TABOR_SOURCE_DIR) / "reports/pa6/calibration/cache"))
        if (e.path().extension() == ".json") fs::copy_file(e.path(), out / "cache" / e.path().filename(), fs::copy_options::overwrite_existing);
    o.cache_dir = out / "cache";
    o.cached_only = true;
    o.run = no_run;
    o.progress = false;
    for (const auto& e : ref["effects"]) o.only_effects.push_back(e["name"].get<std::string>());
    const nlohmann::json d = tc::diagnose(c, o);
    EXPECT_TRUE(close(d["where"]["misfit"], ref["where"]["misfit"])) << d["where"]["misfit"];
    EXPECT_EQ(d["verdict"], ref["verdict"]);
    ASSERT_EQ(d["effects"].size(), ref["effects"].size());
    for (std::size_t k = 0; k < ref["effects"].size(); ++k)
        for (const char* key : {"name", "misfit_after", "score_gain", "needed"})
            EXPECT_TRUE(close(d["effects"][k][key], ref["effects"][k][key])) << k << " " << key << ": " << d["effects"][k][key];
    fs::remove_all(out);
}

// The gain's standard error √(n · var_j(d_j)) (Vehtari et al. 2017, eq. 24) on hand-picked
// pointwise values: d = (1, 2, 3) gives gain 6, sample variance 1, se = √3; an observable that
// only the effect can reach gives an infinite gain with se 0.
TEST(Diagnose, ScoreGainAndItsStandardError) {
    tc::ModelEvaluation base, effect;
    base.lpd_loo = {-3.0, -3.0, -3.0};
    effect.lpd_loo = {-2.0, -1.0, 0.0};
    const tc::ScoreGain g = tc::score_gain(effect, base);
    EXPECT_DOUBLE_EQ(g.gain, 6.0);
    EXPECT_NEAR(g.se, std::sqrt(3.0), 1e-12);
    base.lpd_loo[0] = -std::numeric_limits<double>::infinity();
    const tc::ScoreGain h = tc::score_gain(effect, base);
    EXPECT_TRUE(std::isinf(h.gain) && h.gain > 0);
    EXPECT_EQ(h.se, 0.0);
}
