// The `tabor` program as a user runs it: contact curves, version, and SIGINT with a checkpoint.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/laws/contact_laws.hpp"

namespace {

std::string run_capture(const std::string& cmd, int& rc) {
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    char buf[4096];
    while (p && fgets(buf, sizeof buf, p)) out += buf;
    const int status = p ? pclose(p) : -1;
    rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return out;
}

std::string fmt_double(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
}

std::filesystem::path temp_dir(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("tabor_test_cli_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

}  // namespace

TEST(Cli, Version) {
    int rc = 0;
    const std::string out = run_capture(std::string(TABOR_CLI) + " --version", rc);
    EXPECT_EQ(rc, 0);
    EXPECT_NE(out.find("tabor "), std::string::npos);
}

// `tabor contact` prints the law the force loop uses. Hysteretic JKR, PA6 pair, w = 4e-3 J/m²:
// the retraction branch's minimum is the pull-off −1.5πwR* (Johnson 1971), the approach branch just
// after first touch is −(8/9)·1.5πwR*, and it ends at δ_c (PHYSICS_NOTES.md).
TEST(Cli, ContactCurveJkrHysteretic) {
    const double w = 4e-3, r = 27.5e-6, rs = 0.5 * r;
    const double es = tabor::contact::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35);
    const double fc = 1.5 * M_PI * w * rs;
    const double dc = tabor::contact::jkr_critical_overlap(w, es, rs);
    int rc = 0;
    const std::string cmd = std::string(TABOR_CLI) + " contact --law jkr_hysteretic --work-of-adhesion 4e-3 --radius 27.5e-6 " +
                            "--overlap-range " + fmt_double(dc) + " 2e-8 4001 --format json";
    const auto j = nlohmann::json::parse(run_capture(cmd, rc));
    ASSERT_EQ(rc, 0);
    EXPECT_NEAR(j["jkr_pull_off_force_n"].get<double>() / fc, 1.0, 1e-12);
    double fmin = 0, f_touch = NAN;
    for (const auto& row : j["curve"]) {
        fmin = std::min(fmin, row["retract_force_n"].get<double>());
        if (std::isnan(f_touch) && row["overlap_m"].get<double>() >= 0.0) f_touch = row["force_n"].get<double>();
        if (row["overlap_m"].get<double>() < 0.0) {
            EXPECT_EQ(row["force_n"].get<double>(), 0.0) << "no force before first touch";
        }
    }
    // a 4001-point sweep samples the minimum to ~1e-6 relative (the curve is quadratic there)
    EXPECT_NEAR(fmin / -fc, 1.0, 1e-5);
    EXPECT_NEAR(f_touch / (-8.0 / 9.0 * fc), 1.0, 1e-2);  // first sample at δ ≥ 0, within one step of the touch
}

// EDEM convention: --edem-interfacial-energy Γ gives the same curve as --work-of-adhesion 2Γ.
TEST(Cli, ContactEdemConventionFactorTwo) {
    int rc1 = 0, rc2 = 0;
    const std::string base = std::string(TABOR_CLI) + " contact --law jkr_edem_v1 --overlap-range -1e-9 1e-8 11 ";
    const std::string a = run_capture(base + "--edem-interfacial-energy 2e-3", rc1);
    const std::string b = run_capture(base + "--work-of-adhesion 4e-3", rc2);
    EXPECT_EQ(rc1, 0);
    EXPECT_EQ(rc2, 0);
    EXPECT_EQ(a, b);
    int rc3 = 0;
    run_capture(base + "--edem-interfacial-energy 2e-3 --work-of-adhesion 4e-3 2>/dev/null", rc3);
    EXPECT_EQ(rc3, 2) << "both conventions at once must be refused";
}

// SIGINT: the run stops at the end of the current step with a checkpoint and exit code 3; the
// restart finishes with exit code 0.
TEST(Cli, SigintWritesCheckpointAndRestartFinishes) {
    const auto dir = temp_dir("sigint");
    const std::string scenario = std::string(TABOR_SOURCE_DIR) + "/examples/demo/settle_pa6.toml";
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string out = (dir / "out").string();
        std::freopen("/dev/null", "w", stderr);
        execl(TABOR_CLI, TABOR_CLI, "run", scenario.c_str(), "--out", out.c_str(), "--threads", "1", "--set",
              "output.checkpoint_interval_s=0", "--set", "stages.0.max_duration_s=1.5e-3", static_cast<char*>(nullptr));
        _exit(127);
    }
    // wait until the run has started writing, then interrupt
    for (int k = 0; k < 200 && !std::filesystem::exists(dir / "out" / "timeseries.csv"); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 3);
    ASSERT_TRUE(std::filesystem::exists(dir / "out" / "checkpoint.tabor"));
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "summary.json"));
    int rc = 0;
    run_capture(std::string(TABOR_CLI) + " run " + scenario + " --quiet --threads 2 --set output.checkpoint_interval_s=0 --set stages.0.max_duration_s=1.5e-3 --out " +
                    (dir / "out").string() + " --restart " + (dir / "out" / "checkpoint.tabor").string() + " 2>&1",
                rc);
    EXPECT_EQ(rc, 0);
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
    std::filesystem::remove_all(dir);
}

// A closed stderr pipe (the reader of `tabor run ... 2>&1 | tee` went away) must not kill the run:
// tabor ignores SIGPIPE and drops the lost progress lines. Before the fix the run died of SIGPIPE
// at its first progress line, without summary or checkpoint.
TEST(Cli, ClosedStderrPipeDoesNotKillTheRun) {
    const auto dir = temp_dir("sigpipe");
    const std::string scenario = std::string(TABOR_SOURCE_DIR) + "/examples/demo/settle_pa6.toml";
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string out = (dir / "out").string();
        std::signal(SIGPIPE, SIG_DFL);  // the default a shell gives; not inherited from the test runner
        close(fds[0]);
        dup2(fds[1], 2);
        std::freopen("/dev/null", "w", stdout);
        execl(TABOR_CLI, TABOR_CLI, "run", scenario.c_str(), "--out", out.c_str(), "--threads", "1", "--set",
              "stages.0.max_duration_s=2e-4", static_cast<char*>(nullptr));
        _exit(127);
    }
    close(fds[1]);
    close(fds[0]);  // the reader is gone before the first line
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_FALSE(WIFSIGNALED(status)) << "killed by signal " << WTERMSIG(status);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
    std::filesystem::remove_all(dir);
}

// Verified parameters: the demo runs hysteresis-free JKR V1 (verified within 1 % up to 20 % of the
// Rayleigh step, dem/verified_range.hpp). At 40 % `--strict` refuses it before anything is written;
// without `--strict` the run warns on stderr and records it in summary.json.
TEST(Cli, StrictRefusesARunOutsideTheVerifiedRange) {
    const auto dir = temp_dir("strict");
    const std::string demo = std::string(TABOR_SOURCE_DIR) + "/examples/demo/settle_pa6.toml";
    int rc = 0;
    const std::string err = run_capture(std::string(TABOR_CLI) + " run " + demo + " --quiet --strict --out " + (dir / "a").string() +
                                            " --set run.timestep_fraction_of_rayleigh=0.4 2>&1",
                                        rc);
    EXPECT_EQ(rc, 2);
    EXPECT_NE(err.find("--strict"), std::string::npos) << err;
    EXPECT_NE(err.find("run.timestep_fraction_of_rayleigh"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir / "a"));

    const std::string warn = run_capture(std::string(TABOR_CLI) + " run " + demo + " --quiet --out " + (dir / "b").string() +
                                             " --set run.timestep_fraction_of_rayleigh=0.4 --set stages.0.max_duration_s=1e-5 2>&1",
                                         rc);
    EXPECT_EQ(rc, 0) << warn;
    EXPECT_NE(warn.find("WARNING: outside the verified range"), std::string::npos) << warn;
    std::ifstream in(dir / "b" / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_FALSE(j["verification"]["within_verified_range"].get<bool>());
    EXPECT_NEAR(j["verification"]["time_step_fraction_of_rayleigh"].get<double>(), 0.4, 1e-12);
    // the stiffness time-step check ran (every 50 steps by default) and recorded its bound (0: the
    // falling particles have not touched yet; the values are checked in tests/dem/test_stiffness_check)
    EXPECT_GT(j["stiffness_check"]["samples"].get<int>(), 0);
    EXPECT_GE(j["stiffness_check"]["max_omega_dt"].get<double>(), 0.0);
    EXPECT_EQ(j["stiffness_check"]["within_limit"].get<bool>(), j["stiffness_check"]["max_omega_dt"].get<double>() <= 1.0);

    // at the preset's own 20 %, the unverified slip rule alone is refused, and the message says why
    const std::string slip = run_capture(std::string(TABOR_CLI) + " run " + demo + " --quiet --strict --out " + (dir / "c").string() +
                                             " --set 'interactions.0.slip_rule=\"spring_capped\"' 2>&1",
                                         rc);
    EXPECT_EQ(rc, 2) << slip;
    EXPECT_NE(slip.find("spring_capped"), std::string::npos) << slip;
    EXPECT_FALSE(std::filesystem::exists(dir / "c"));
    std::filesystem::remove_all(dir);
}

// `--seeds K`: K runs with seeds s, s+1, … and their mean ± sample standard deviation.
TEST(Cli, SeedsAggregateMeanAndStd) {
    const auto dir = temp_dir("seeds");
    const std::string demo = std::string(TABOR_SOURCE_DIR) + "/examples/demo/settle_pa6.toml";
    int rc = 0;
    const std::string err = run_capture(std::string(TABOR_CLI) + " run " + demo + " --quiet --seeds 3 --out " + dir.string() +
                                            " --set run.seed=11 --set stages.0.max_duration_s=2e-5 2>&1",
                                        rc);
    ASSERT_EQ(rc, 0) << err;
    std::ifstream in(dir / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["seeds"], nlohmann::json({11, 12, 13}));
    // recompute one observable from the three runs' own summaries
    std::vector<double> z;
    for (int s : {11, 12, 13}) {
        std::ifstream f(dir / ("seed_" + std::to_string(s)) / "summary.json");
        z.push_back(nlohmann::json::parse(f)["final"]["total_mass_kg"].get<double>());
    }
    const double mean = (z[0] + z[1] + z[2]) / 3.0;
    const double sd = std::sqrt(((z[0] - mean) * (z[0] - mean) + (z[1] - mean) * (z[1] - mean) + (z[2] - mean) * (z[2] - mean)) / 2.0);
    const nlohmann::json& m = j["observables"]["final.total_mass_kg"];
    EXPECT_NEAR(m["mean"].get<double>(), mean, 1e-12 * mean);
    EXPECT_NEAR(m["std"].get<double>(), sd, 1e-9 * mean);
    EXPECT_GT(sd, 0.0);  // different seeds draw different particles
    std::filesystem::remove_all(dir);
}
