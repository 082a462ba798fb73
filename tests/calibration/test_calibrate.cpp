// The calibration driver end to end on analytic "runs" (the run function is replaced; the campaign,
// its run keys, the cache, the child processes, the emulators and history matching are the real
// ones), the resume after kill -9, and the refusal of bad campaign files by `tabor calibrate`.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/fixtures.hpp"
#include "tabor/calibration/calibrate.hpp"
#include "tabor/calibration/campaign.hpp"

namespace fs = std::filesystem;
namespace tc = tabor::calibration;

namespace {

fs::path temp_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("tabor_calibrate_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// The analytic simulator: in the unit cube u (x0 linear on [0, 1], x1 log on [1e-3, 1]),
/// sum = u0 + u1 and difference = u0 − u1, with a seed-dependent "scatter" of ±0.01 (seed 1: +,
/// seed 2: −), so the pooled seed variance is known: the sample variance of {a + 0.01, a − 0.01}
/// is 2·0.01² = 2e-4. `delay_s` makes runs slow enough to be killed mid-wave.
tc::RunFunction analytic(double delay_s = 0.0) {
    return [delay_s](const tc::RunRequest& r, const fs::path&) {
        if (delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
        const double u0 = r.parameters.at("x0");
        const double u1 = std::log(r.parameters.at("x1") / 1e-3) / std::log(1.0 / 1e-3);
        const double noise = r.seed % 2 == 1 ? 0.01 : -0.01;
        tc::RunRecord rec;
        rec.status = "finished";
        rec.readout = {{"sum", u0 + u1 + noise}, {"difference", u0 - u1 + noise}};
        return rec;
    };
}

nlohmann::json without_timing(nlohmann::json j) {
    j.erase("wall_time_s_this_invocation");
    j.erase("runs");
    j.erase("cache_dir");
    for (auto& w : j["waves"]) { w.erase("runs_new"); w.erase("runs_cached"); }
    return j;
}

std::size_t cache_records(const fs::path& dir) {
    std::size_t n = 0;
    if (!fs::exists(dir)) return 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".json";
    return n;
}

}  // namespace

// The known answer: the non-implausible set of `sum` is the band |u0 + u1 − 1| ≤ 3·√(0.05² + v)
// (v the emulator variance, ~0 for a linear function): in the unit square that band covers
// 1 − (1 − 0.15)² ≈ 0.2775 of the area (two corner triangles of legs 0.85 removed). A linear
// function is emulated almost exactly, so the fraction of the 2 000 candidates in the set must
// agree with the area within the sampling error of a 2 000-point quasi-random sample plus the
// emulator's own width (0.03 stated as the tolerance).
TEST(Calibrate, AnalyticCampaignFindsTheKnownNonImplausibleBand) {
    const fs::path out = temp_dir("band");
    const tc::Campaign c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic.toml").string());
    tc::CalibrateOptions o;
    o.out_dir = out;
    o.jobs = 2;
    o.run = analytic();
    o.progress = false;
    const nlohmann::json j = tc::calibrate(c, o);
    ASSERT_EQ(j["observables"].size(), 2u);
    const auto& sum = j["observables"][0];
    EXPECT_NEAR(sum["non_implausible_fraction"].get<double>(), 1.0 - 0.85 * 0.85, 0.03);
    EXPECT_TRUE(sum["loo"]["passed"].get<bool>()) << sum["loo"].dump();
    // the pooled seed scatter: values u + 0.01 and u − 0.01 give a sample sd of 0.01·√2
    EXPECT_NEAR(sum["seed_scatter_sd"].get<double>(), 0.01 * std::sqrt(2.0), 1e-9);
    // the matched curve of `sum` is the line u0 + u1 = 1 (physical: x1 = 10^(−3 x0)); each point
    // within 0.02 of it (the curve is read off an 80 × 200 grid: cells of 0.0125 × 0.005)
    for (const auto& p : sum["matched_curve"]) {
        const double u0 = p[0].get<double>(), u1 = std::log(p[1].get<double>() / 1e-3) / std::log(1e3);
        EXPECT_NEAR(u0 + u1, 1.0, 0.02);
    }
    // 12 initial + 6 refocused points, 2 observables × 2 seeds each on the same preset with the
    // same overrides: 2 distinct runs per point (the observables share them)
    EXPECT_EQ(j["design_points"].size(), 18u);
    EXPECT_EQ(j["runs"]["distinct"].get<std::size_t>(), 36u);
    EXPECT_FALSE(j["joint"]["empty"].get<bool>());
    // the report renders from calibration.json alone (reports/render_calibration.py)
    if (fs::exists("/usr/bin/python3")) {
        const std::string cmd = "/usr/bin/python3 " + (fs::path(TABOR_SOURCE_DIR) / "reports/render_calibration.py").string() + " " + out.string() + " > /dev/null 2>&1";
        EXPECT_EQ(std::system(cmd.c_str()), 0);
        EXPECT_TRUE(fs::exists(out / "calibration.html"));
    }
    fs::remove_all(out);
}

// Two observables built to conflict: `sum` = 1 and, from the same runs, `sum` = 1.6 (each ± 0.05):
// each set is a band, the two bands 0.6 apart (> 2·3·0.05), so the joint set must be empty and
// the minimum joint implausibility near (1.6 − 1)/2/0.05 = 6.
TEST(Calibrate, ConflictingObservablesGiveAnEmptyJointSet) {
    const fs::path out = temp_dir("conflict");
    tc::Campaign c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic.toml").string(),
                                       {"observables.1.readout=\"sum\"", "observables.1.upper=2.0", "observables.1.lower=1.6", "design.waves=0"});
    tc::CalibrateOptions o;
    o.out_dir = out;
    o.run = analytic();
    o.progress = false;
    const nlohmann::json j = tc::calibrate(c, o);
    EXPECT_GT(j["observables"][0]["non_implausible_fraction"].get<double>(), 0.1);
    EXPECT_GT(j["observables"][1]["non_implausible_fraction"].get<double>(), 0.05);
    EXPECT_TRUE(j["joint"]["empty"].get<bool>());
    EXPECT_EQ(j["pairs"][0]["non_implausible_fraction"].get<double>(), 0.0);
    // at the best point u0 + u1 ≈ 1.3: I_sum = 0.3/0.05 = 6 and the interval's I = 0.3/√v, larger
    EXPECT_GT(j["joint"]["min_implausibility"].get<double>(), 3.0);
    // Each observable alone is matched somewhere (u0 + u1 spans [0, 2], which holds both 1 and
    // [1.6, 2]): its least implausibility is near 0 (the interval's exactly 0, inside it).
    EXPECT_LT(j["observables"][0]["min_implausibility"].get<double>(), 0.5);
    EXPECT_EQ(j["observables"][1]["min_implausibility"].get<double>(), 0.0);
    // With two observables and the rule `max`, the pair's least larger implausibility is the
    // joint minimum, reached at the same candidate.
    EXPECT_DOUBLE_EQ(j["pairs"][0]["min_implausibility"].get<double>(), j["joint"]["min_implausibility"].get<double>());
    EXPECT_EQ(j["pairs"][0]["argmin"], j["joint"]["argmin"]);
    // Where the gap lies: with exact predictions the first observable alone needs a discrepancy
    // of √((0.6/3)² − 0.05²) = 0.194 (at u0 + u1 = 1.6), the second alone (1.6 − 1.15)/3 = 0.15
    // (at 1.15): tests/calibration/test_history_matching.cpp derives both. The emulator variance
    // (latent, ~1e-4 or less here) lowers them by < 0.01; 2 000 candidates lie within ~0.02 of
    // either line, which moves them by < 0.01.
    const auto& need = j["discrepancy_needed"]["per_observable"];
    EXPECT_NEAR(need[0]["sd"].get<double>(), 0.194, 0.015) << need.dump();
    EXPECT_NEAR(need[1]["sd"].get<double>(), 0.15, 0.015) << need.dump();
    EXPECT_NEAR(need[0]["in_units"].get<double>(), need[0]["sd"].get<double>() / 0.05, 1e-9);
    fs::remove_all(out);
}

// refocus_when_empty = "least_conflict": with an empty joint set the next wave goes where the
// conflict is least. On the conflicting campaign above the joint implausibility depends on
// s = u0 + u1 only; the candidates within one unit of its minimum lie in a band of s around the
// wave-0 argmin no wider than 0.05 on either side (the measured value's implausibility
// |s − 1|/0.05 changes by one unit over 0.05 of s, the interval's over less, its emulator
// variance being smaller). Every wave-1 point must lie within 0.1 of the argmin's s (twice that
// half width, for the refitted emulators), while the default (union of the two sets) places
// points farther out.
TEST(Calibrate, LeastConflictRefocusingPlacesTheWaveWhereTheConflictIsLeast) {
    const fs::path out = temp_dir("least_conflict");
    const std::vector<std::string> conflict = {"observables.1.readout=\"sum\"", "observables.1.upper=2.0", "observables.1.lower=1.6"};
    auto with = [&](std::vector<std::string> more) {
        more.insert(more.end(), conflict.begin(), conflict.end());
        return tc::load_campaign(tabor::test::fixture_path("calibration/analytic.toml").string(), more);
    };
    tc::CalibrateOptions o;
    o.run = analytic();
    o.progress = false;
    o.out_dir = out / "wave0";
    const nlohmann::json w0 = tc::calibrate(with({"design.waves=0"}), o);
    const auto s_of = [](const nlohmann::json& unit) { return unit[0].get<double>() + unit[1].get<double>(); };
    const double u0 = w0["joint"]["argmin"]["x0"].get<double>();
    const double u1 = std::log(w0["joint"]["argmin"]["x1"].get<double>() / 1e-3) / std::log(1e3);
    const double s_best = u0 + u1;
    o.out_dir = out / "least";
    const nlohmann::json j = tc::calibrate(with({"design.waves=1", "design.refocus_when_empty=\"least_conflict\""}), o);
    int wave1 = 0;
    for (const auto& p : j["design_points"])
        if (p["wave"] == 1) {
            ++wave1;
            EXPECT_NEAR(s_of(p["unit"]), s_best, 0.1) << p.dump();
        }
    EXPECT_EQ(wave1, 6);
    o.out_dir = out / "union";
    const nlohmann::json ju = tc::calibrate(with({"design.waves=1"}), o);
    double farthest = 0.0;
    for (const auto& p : ju["design_points"])
        if (p["wave"] == 1) farthest = std::max(farthest, std::fabs(s_of(p["unit"]) - s_best));
    EXPECT_GT(farthest, 0.1);
    fs::remove_all(out);
}

// Resume: a campaign killed (SIGKILL, the whole process group) mid-wave and restarted runs no
// finished run twice and writes the same calibration.json as an uninterrupted campaign.
TEST(Calibrate, KilledCampaignResumesWithoutRerunningAndGivesTheSameResult) {
    const fs::path out = temp_dir("resume"), ref = temp_dir("resume_ref");
    const tc::Campaign c = tc::load_campaign(tabor::test::fixture_path("calibration/analytic.toml").string(), {"design.waves=0"});
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        setpgid(0, 0);
        tc::CalibrateOptions o;
        o.out_dir = out;
        o.run = analytic(0.15);
        o.progress = false;
        try {
            tc::calibrate(c, o);
        } catch (...) {
        }
        _exit(0);
    }
    // wait until some (not all) of the 24 runs are recorded, then kill the campaign and its runs
    const auto t0 = std::chrono::steady_clock::now();
    while (cache_records(out / "cache") < 5 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(-pid, SIGKILL);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    const std::size_t done_before = cache_records(out / "cache");
    ASSERT_GE(done_before, 5u);
    ASSERT_LT(done_before, 24u);
    EXPECT_FALSE(fs::exists(out / "calibration.json"));

    tc::CalibrateOptions o;
    o.out_dir = out;
    o.run = analytic();
    o.progress = false;
    const nlohmann::json resumed = tc::calibrate(c, o);
    EXPECT_EQ(resumed["runs"]["reused_from_cache"].get<std::size_t>(), done_before);
    EXPECT_EQ(resumed["runs"]["ran_by_this_invocation"].get<std::size_t>(), 24u - done_before);
    // a second rerun runs nothing
    const nlohmann::json again = tc::calibrate(c, o);
    EXPECT_EQ(again["runs"]["ran_by_this_invocation"].get<std::size_t>(), 0u);

    tc::CalibrateOptions r = o;
    r.out_dir = ref;
    const nlohmann::json uninterrupted = tc::calibrate(c, r);
    EXPECT_EQ(without_timing(resumed), without_timing(uninterrupted));
    if (without_timing(resumed) != without_timing(uninterrupted)) {
        std::ofstream(fs::temp_directory_path() / "tabor_resume_a.json") << without_timing(resumed).dump(1);
        std::ofstream(fs::temp_directory_path() / "tabor_resume_b.json") << without_timing(uninterrupted).dump(1);
    }
    fs::remove_all(out);
    fs::remove_all(ref);
}

// Bad campaign files: `tabor calibrate` exits 2, names file:line and the key, writes nothing.
TEST(Calibrate, BadCampaignInputIsRefusedWithFileLineKeyAndNothingWritten) {
    const fs::path dir = temp_dir("bad");
    std::string good = tabor::test::fixture_text("calibration/analytic.toml");
    // the bad files live in a temporary folder: their preset by its absolute path
    const std::string rel = "\"../../../examples/demo/settle_pa6.toml\"";
    good.replace(good.find(rel), rel.size(), "\"" + (fs::path(TABOR_SOURCE_DIR) / "examples/demo/settle_pa6.toml").string() + "\"");
    struct Case { std::string name, from, to, key; };
    const std::vector<Case> cases = {
        {"unknown_key", "initial_points = 12", "initial_pionts = 12", "initial_pionts"},
        {"empty_range", "min = 0.0\nmax = 1.0", "min = 1.0\nmax = 1.0", "max"},
        {"log_nonpositive", "min = 1e-3\nmax = 1.0\nscale = \"log\"", "min = 0.0\nmax = 1.0\nscale = \"log\"", "min"},
        {"missing_readout", "readout = \"sum\"\n", "", "readout"},
        {"unknown_preset", "preset = \"bed\"\nreadout = \"sum\"", "preset = \"beds\"\nreadout = \"sum\"", "preset"},
        {"no_uncertainty", "value = 1.0\nsd = 0.05", "value = 1.0", "sd"},
    };
    for (const Case& k : cases) {
        std::string text = good;
        const std::size_t at = text.find(k.from);
        ASSERT_NE(at, std::string::npos) << k.name;
        text.replace(at, k.from.size(), k.to);
        const fs::path f = dir / ("bad_" + k.name + ".toml");
        std::ofstream(f) << text;
        const fs::path out = dir / k.name;
        const std::string cmd = std::string(TABOR_CLI) + " calibrate " + f.string() + " --out " + out.string() + " --quiet 2>&1";
        std::string msg;
        FILE* p = popen(cmd.c_str(), "r");
        char buf[4096];
        while (p && fgets(buf, sizeof buf, p)) msg += buf;
        const int status = p ? pclose(p) : -1;
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << k.name << ": " << msg;
        EXPECT_NE(msg.find(f.filename().string() + ":"), std::string::npos) << k.name << ": " << msg;
        EXPECT_NE(msg.find(k.key), std::string::npos) << k.name << ": " << msg;
        EXPECT_FALSE(fs::exists(out)) << k.name;
    }
    fs::remove_all(dir);
}

// The shipped PA6 campaign is valid input: it loads, and each of its runs resolves (every override
// it applies is accepted by the scenario reader) — checked on its first design point's requests.
TEST(Calibrate, ShippedPa6CampaignLoadsAndItsRunsResolve) {
    const tc::Campaign c = tc::load_campaign((fs::path(TABOR_SOURCE_DIR) / "examples/calibration/pa6_quick.toml").string());
    EXPECT_EQ(c.parameters.size(), 2u);
    EXPECT_EQ(c.observables.size(), 4u);
    EXPECT_FALSE(c.notes.empty()) << "the report must say how the quick presets differ from the measured powder";
    for (const tc::Observable& o : c.observables) {
        const tc::Preset& p = c.preset(o.preset);
        tc::RunRequest r;
        r.file = p.file;
        r.overrides = p.overrides;
        for (const tc::Parameter& par : c.parameters)
            for (const std::string& key : par.sets.at(p.name)) r.overrides.push_back(key + "=" + std::to_string(par.scale.to_value(0.5)));
        r.overrides.insert(r.overrides.end(), o.overrides.begin(), o.overrides.end());
        EXPECT_EQ(tc::resolve_key(r).size(), 16u) << o.name;
    }
}

// Parameter recovery with the DEM: the porosity at 988 Pa of a tiny uniaxial bed at a known
// rolling friction μ_r* = 3e-3 (one run, seed 1) is the "measurement", with sd 0.01 (about the
// seed-to-seed scatter of the quick preset's porosity, 0.616–0.633 over seeds 1–3). The campaign
// over μ_r ∈ [1e-3, 1] (8 Sobol points, the same seed) must keep μ_r* non-implausible (its
// non-implausible samples bracket it) and rule part of the range out (the measured porosities
// span 0.49 at μ_r = 1e-3 to 0.54 at 3e-2: more than 3 sd). Real runs through the run API in
// child processes.
TEST(Calibrate, DemParameterRecoveryKeepsTheTrueRollingFrictionNonImplausible) {
    const fs::path out = temp_dir("dem_recovery");
    const fs::path fixture = tabor::test::fixture_path("calibration/dem_recovery.toml");
    tc::Campaign c = tc::load_campaign(fixture.string());
    const double mu_true = 3e-3;
    tc::RunRequest truth;
    truth.preset = "tiny_uniaxial";
    truth.file = c.presets[0].file;
    truth.overrides = c.presets[0].overrides;
    truth.overrides.push_back("interactions.0.rolling_friction=0.003");
    truth.overrides.push_back("run.seed=1");
    truth.key = tc::resolve_key(truth);
    const tc::RunRecord t = tc::run_scenario_request(truth, out / "truth");
    ASSERT_EQ(t.status, "finished") << t.reason;
    const double porosity = t.readout.at("porosity_at_consolidation").get<double>();
    c = tc::load_campaign(fixture.string(), {"observables.0.value=" + std::to_string(porosity)});
    tc::CalibrateOptions o;
    o.out_dir = out / "campaign";
    o.jobs = 2;
    o.progress = false;
    const nlohmann::json j = tc::calibrate(c, o);
    const auto& samples = j["observables"][0]["non_implausible_samples"];
    ASSERT_FALSE(samples.empty()) << j["observables"][0].dump();
    double lo = 1e9, hi = 0;
    for (const auto& s : samples) {
        lo = std::min(lo, s[0].get<double>());
        hi = std::max(hi, s[0].get<double>());
    }
    EXPECT_LE(lo, mu_true) << "non-implausible μ_r in [" << lo << ", " << hi << "], porosity " << porosity;
    EXPECT_GE(hi, mu_true) << "non-implausible μ_r in [" << lo << ", " << hi << "], porosity " << porosity;
    EXPECT_EQ(j["runs"]["finished"].get<std::size_t>(), 8u);
    // and the measurement constrains μ_r: part of the range is ruled out
    const double fraction = j["observables"][0]["non_implausible_fraction"].get<double>();
    EXPECT_LT(fraction, 0.9) << j["design_points"].dump();
    std::cout << "non-implausible fraction " << fraction << ", μ_r in [" << lo << ", " << hi << "], porosity at μ_r* " << porosity << "\n";
    fs::remove_all(out);
}

// --scheduler mpi: the same campaign on 3 MPI ranks (rank 0 coordinates, 2 run) and on 2 local
// processes gives the same calibration.json (timings aside). Real DEM runs of the tiny bed.
TEST(Calibrate, MpiRanksGiveTheSameResultAsLocalJobs) {
    ASSERT_EQ(std::system("command -v mpirun > /dev/null 2>&1"), 0) << "mpirun missing (scripts/install_deps.sh installs openmpi-bin)";
    const fs::path out = temp_dir("mpi");
    const std::string campaign = tabor::test::fixture_path("calibration/dem_recovery.toml").string() + " --set design.initial_points=4 --quiet";
    const std::string mpi = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --allow-run-as-root --oversubscribe -np 3 " +
                            std::string(TABOR_CLI) + " calibrate " + campaign + " --scheduler mpi --out " + (out / "mpi").string() + " > " +
                            (out / "mpi.log").string() + " 2>&1";
    const std::string local = std::string(TABOR_CLI) + " calibrate " + campaign + " --jobs 2 --out " + (out / "local").string() + " > " +
                              (out / "local.log").string() + " 2>&1";
    ASSERT_EQ(std::system(mpi.c_str()), 0) << tabor::test::read_text(out / "mpi.log");
    ASSERT_EQ(std::system(local.c_str()), 0) << tabor::test::read_text(out / "local.log");
    std::ifstream a(out / "mpi" / "calibration.json"), b(out / "local" / "calibration.json");
    const nlohmann::json ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
    EXPECT_EQ(ja["runs"]["finished"].get<std::size_t>(), 4u);
    EXPECT_EQ(without_timing(ja), without_timing(jb));
    fs::remove_all(out);
}

// --scheduler slurm, for real: a one-node SLURM cluster started for the test
// (tests/support/slurm_cluster.sh: munged, slurmctld and slurmd as root, stopped by pid), each wave
// submitted as a job array; the same calibration.json (timings aside) as 2 local processes.
TEST(Calibrate, SlurmJobArraysGiveTheSameResultAsLocalJobs) {
    if (geteuid() != 0) GTEST_SKIP() << "the test's one-node SLURM cluster runs its daemons as root";
    ASSERT_EQ(std::system("command -v slurmctld > /dev/null && command -v slurmd > /dev/null && command -v munged > /dev/null"), 0)
        << "SLURM or munge missing (scripts/install_deps.sh installs slurm-wlm and munge)";
    const fs::path out = temp_dir("slurm");
    const std::string script = (fs::path(TABOR_SOURCE_DIR) / "tests/support/slurm_cluster.sh").string();
    const fs::path cluster = out / "cluster";
    ASSERT_EQ(std::system((script + " up " + cluster.string() + " > " + (out / "up.log").string() + " 2>&1").c_str()), 0)
        << tabor::test::read_text(out / "up.log");
    struct Down {
        std::string cmd;
        ~Down() { (void)std::system(cmd.c_str()); }
    } down{script + " down " + cluster.string()};
    const std::string campaign = tabor::test::fixture_path("calibration/dem_recovery.toml").string() + " --set design.initial_points=4 --quiet";
    const std::string slurm = "SLURM_CONF=" + (cluster / "slurm.conf").string() + " " + std::string(TABOR_CLI) + " calibrate " + campaign +
                              " --scheduler slurm --out " + (out / "slurm").string() + " > " + (out / "slurm.log").string() + " 2>&1";
    const std::string local = std::string(TABOR_CLI) + " calibrate " + campaign + " --jobs 2 --out " + (out / "local").string() + " > " +
                              (out / "local.log").string() + " 2>&1";
    ASSERT_EQ(std::system(slurm.c_str()), 0) << tabor::test::read_text(out / "slurm.log");
    ASSERT_EQ(std::system(local.c_str()), 0) << tabor::test::read_text(out / "local.log");
    std::ifstream a(out / "slurm" / "calibration.json"), b(out / "local" / "calibration.json");
    const nlohmann::json ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
    EXPECT_EQ(ja["runs"]["finished"].get<std::size_t>(), 4u);
    EXPECT_EQ(without_timing(ja), without_timing(jb));
    // the array's tasks wrote their logs beside the cache
    EXPECT_TRUE(fs::exists(out / "slurm" / "cache" / "slurm"));
}
