// SIGKILL at random moments of a run — between steps and in the middle of checkpoint writes —
// then --restart from whatever checkpoint.tabor is there: the run ends bitwise identical to one
// that ran straight through (README: "A killed and restarted run ends bitwise identical"). A
// checkpoint is written every step, so that a kill often lands inside a write; the write is
// atomic (temporary + rename), so the checkpoint found is always the old or the new one, never a
// corrupt one, and its leftover temporary is removed by the restart.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/cli_run.hpp"
#include "support/fixtures.hpp"

namespace fs = std::filesystem;
using Args = std::vector<std::string>;

namespace {

/// 60 particles settling for about 1500 steps (Δt ≈ 1.6e-8 s), a checkpoint every step, no VTK.
Args run_args(const fs::path& out) {
    return {"run", tabor::test::fixture_path("config_base.toml").string(), "--quiet", "--threads", "1", "--out", out.string(),
            "--set", "factories.0.count=60", "--set", "stages.0.max_duration_s=2.4e-5", "--set", "output.checkpoint_interval_s=1e-12",
            "--set", "output.vtk=false"};
}

/// tabor_main(args) in a forked child; returns its pid.
pid_t spawn(const Args& args) {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::vector<std::string> a = {"tabor"};
        a.insert(a.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& s : a) argv.push_back(s.data());
        argv.push_back(nullptr);
        std::freopen("/dev/null", "w", stderr);
        ::_exit(tabor::cli::tabor_main(static_cast<int>(a.size()), argv.data()));
    }
    return pid;
}

}  // namespace

TEST(SigkillRestart, RandomKillsEndBitwiseIdentical) {
    const fs::path dir = tabor::test::fresh_dir("sigkill");
    tabor::test::TaborLimits l;
    l.seconds = 600;
    const auto t0 = std::chrono::steady_clock::now();
    const tabor::test::CommandResult straight = tabor::test::run_tabor(run_args(dir / "straight"), l);
    ASSERT_EQ(straight.exit_code, 0) << straight.output;
    const double run_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    const fs::path out = dir / "killed";
    const fs::path ckp = out / "checkpoint.tabor";
    std::mt19937_64 rng(7);
    int kills = 0, restarts = 0;
    for (int attempt = 0; attempt < 40; ++attempt) {
        Args a = run_args(out);
        const bool restart = fs::exists(ckp);
        if (restart) { a.push_back("--restart"); a.push_back(ckp.string()); ++restarts; }
        const pid_t pid = spawn(a);
        // kill at a random moment within the first 60 % of a straight run's time; after 8 kills, let it finish
        const bool kill_it = kills < 8;
        if (kill_it) {
            std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(0.6 * run_ms * 1000.0 * (rng() % 1000) / 1000.0)));
            ::kill(pid, SIGKILL);
        }
        int status = 0;
        ::waitpid(pid, &status, 0);
        if (WIFSIGNALED(status)) {
            ASSERT_EQ(WTERMSIG(status), SIGKILL);
            ++kills;
            continue;
        }
        ASSERT_TRUE(WIFEXITED(status));
        ASSERT_EQ(WEXITSTATUS(status), 0) << "the run (or its restart from a checkpoint left by a kill) must finish";
        if (!kill_it) break;
        // finished before the kill came: start over, for the kills to land inside the run
        fs::remove_all(out);
    }
    ASSERT_GE(kills, 8) << "the kills did not land";
    EXPECT_GT(restarts, 0);
    EXPECT_EQ(tabor::test::read_text(out / "checkpoint.tabor"), tabor::test::read_text(dir / "straight" / "checkpoint.tabor"))
        << "end state differs after " << kills << " kills and " << restarts << " restarts";
    EXPECT_EQ(tabor::test::read_text(out / "timeseries.csv"), tabor::test::read_text(dir / "straight" / "timeseries.csv"));
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left over: " << e.path();
}
