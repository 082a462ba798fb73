// The `tabor` program against hostile but fair input: every case ends by the README's exit-code
// contract — 0 ok, 1 a failure after work started (with a diagnosis; what was written stays
// consistent), 2 bad input (file, line or key and what was expected; nothing written), 3 stopped
// with a checkpoint — and never by a signal, a hang or unbounded memory (run_tabor kills a
// command after its time limit and caps its address space).
//
// Each case starts from tests/fixtures/config_base.toml (20 particles, a few steps) and changes
// one thing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "support/fixtures.hpp"

namespace fs = std::filesystem;
using tabor::test::CommandResult;
using tabor::test::fixture_path;
using tabor::test::fresh_dir;
using tabor::test::run_tabor;
using tabor::test::TaborLimits;
using Args = std::vector<std::string>;

namespace {

std::string base() { return fixture_path("config_base.toml").string(); }

/// `tabor run` of the base scenario with extra arguments, into OUT (quiet, one thread).
CommandResult run_base(const fs::path& out, Args extra, const TaborLimits& limits = {}) {
    Args a = {"run", base(), "--quiet", "--threads", "1", "--out", out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return run_tabor(a, limits);
}

/// Exit code 2 and nothing written: OUT does not exist, or is empty.
void expect_bad_input(const CommandResult& r, const fs::path& out, const std::string& says) {
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << "the message should name '" << says << "': " << r.output;
    EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "bad input must write nothing into " << out;
}

/// Every line of a CSV file complete: ends with a newline, every row has the header's columns.
void expect_whole_rows(const fs::path& csv) {
    std::ifstream f(csv, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(text.empty()) << csv;
    EXPECT_EQ(text.back(), '\n') << "last line of " << csv << " is cut";
    std::istringstream is(text);
    std::string line;
    std::getline(is, line);
    const auto columns = std::count(line.begin(), line.end(), ',');
    while (std::getline(is, line)) EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << "a partial row in " << csv << ": " << line;
}

}  // namespace

// An integer literal above 2^53 is a number: toml++ gives no double for it (value<double>() is
// empty), which aborted with std::bad_optional_access (exit 134). Now it is read as the nearest
// double and judged like any other number.
TEST(HostileInput, IntegerAbove2To53InAFloatKey) {
    const fs::path out = fresh_dir("hostile_bigint");
    expect_bad_input(run_base(out / "a", {"--set", "run.timestep_fraction_of_rayleigh=9007199254740993"}), out / "a",
                     "run.timestep_fraction_of_rayleigh");
    // a vector element: the box must lie inside the domain along its non-periodic axis z
    expect_bad_input(run_base(out / "b", {"--set", "factories.0.region.max_m=[0.4e-3, 0.4e-3, 9007199254740993]"}), out / "b", "region");
    // the stage guard: accepted as a (huge) duration; --max-steps bounds the run
    const CommandResult r = run_base(out / "c", {"--set", "stages.0.max_duration_s=9007199254740993", "--max-steps", "2"});
    EXPECT_EQ(r.exit_code, 3) << r.output;
}

// A path index of 20 digits overflowed std::stoul (std::out_of_range, exit 134).
TEST(HostileInput, OverrideIndexBeyondSizeT) {
    const fs::path out = fresh_dir("hostile_index");
    expect_bad_input(run_base(out / "a", {"--set", "stages.99999999999999999999.max_duration_s=1"}), out / "a", "stages.99999999999999999999");
}

// A bare-word --set value that is not UTF-8 ran the whole job and then failed in the JSON writer
// (exit 2, no summary.json, but checkpoint, csv and vtk written).
TEST(HostileInput, InvalidUtf8InAnOverride) {
    const fs::path out = fresh_dir("hostile_utf8");
    expect_bad_input(run_base(out / "a", {"--set", "run.name=\xff"}), out / "a", "UTF-8");
}

// An input path that is not UTF-8 (a legal Linux file name) runs and writes a valid summary.json
// (the bytes that are not UTF-8 are replaced in the JSON text).
TEST(HostileInput, InputPathNotUtf8) {
    const fs::path dir = fresh_dir("hostile_utf8_path");
    const fs::path in = dir / std::string("in\xff.toml");
    fs::copy_file(fixture_path("config_base.toml"), in);
    const CommandResult r = run_tabor({"run", in.string(), "--quiet", "--threads", "1", "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream f(dir / "out" / "summary.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_EQ(j["status"], "finished");
}

// --max-steps -1 wrapped to 2^64 - 1 and 2^64 saturated: both ran without limit.
TEST(HostileInput, MaxStepsOutOfRange) {
    const fs::path out = fresh_dir("hostile_maxsteps");
    expect_bad_input(run_base(out / "a", {"--max-steps", "-1"}), out / "a", "--max-steps");
    expect_bad_input(run_base(out / "b", {"--max-steps", "18446744073709551616"}), out / "b", "--max-steps");
    expect_bad_input(run_base(out / "c", {"--max-steps", "0"}), out / "c", "--max-steps");
    expect_bad_input(run_base(out / "d", {"--max-steps", "1.5"}), out / "d", "--max-steps");
}

// A later stage's static factory that cannot fill its count failed after the first stage's
// outputs were written, with exit 2 ("nothing written"). It is a failure of the run: exit 1,
// OUT/diagnosis.txt names the input and the stage, the series has whole rows, no summary.json.
TEST(HostileInput, LaterStageFactoryJamIsARunFailure) {
    const fs::path out = fresh_dir("hostile_jam");
    const CommandResult r = run_tabor({"run", fixture_path("late_factory_jam.toml").string(), "--quiet", "--threads", "1", "--out", out.string()});
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.exit_code, 1) << r.output;
    ASSERT_TRUE(fs::exists(out / "diagnosis.txt")) << r.output;
    const std::string diagnosis = tabor::test::read_text(out / "diagnosis.txt");
    EXPECT_NE(diagnosis.find("late_factory_jam.toml"), std::string::npos) << diagnosis;
    EXPECT_NE(diagnosis.find("'jam'"), std::string::npos) << diagnosis;
    EXPECT_NE(diagnosis.find("factories[1]"), std::string::npos) << diagnosis;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    expect_whole_rows(out / "timeseries.csv");
}

// The first stage's factory jam happens before anything is written: bad input, exit 2, with the
// factory's key in the message.
TEST(HostileInput, FirstStageFactoryJamIsBadInput) {
    const fs::path out = fresh_dir("hostile_jam_first");
    expect_bad_input(run_base(out / "a", {"--set", "factories.0.count=100000", "--set", "factories.0.max_attempts=20"}), out / "a", "factories[0]");
}

// With --seeds K, a factory jam in a later seed came after the earlier seeds' outputs but was
// reported as bad input (exit 2, "nothing written"). It is a failed run: exit 1, the first seed's
// run kept whole, no ensemble summary.
TEST(HostileInput, LaterSeedFactoryJamIsARunFailure) {
    const fs::path out = fresh_dir("hostile_jam_seed");
    const CommandResult r =
        run_tabor({"run", fixture_path("seed_dependent_fill.toml").string(), "--quiet", "--threads", "1", "--seeds", "2", "--out", out.string()});
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("seed 4"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("factories[0]"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out / "seed_3" / "summary.json")) << r.output;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// Output intervals far longer than any run (1e300 s: past 2^63 steps, where llround is undefined)
// mean "never": the run finishes with the series' first and last rows and its final checkpoint.
TEST(HostileInput, HugeOutputIntervals) {
    const fs::path out = fresh_dir("hostile_huge_interval");
    const CommandResult r = run_base(out, {"--set", "output.timeseries_interval_s=1e300", "--set", "output.checkpoint_interval_s=1e300",
                                           "--set", "output.vtk_interval_s=1e300"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_whole_rows(out / "timeseries.csv");
    EXPECT_TRUE(fs::exists(out / "checkpoint.tabor"));
}

// A full disk after the run started (here: a file-size limit, which fails writes with EFBIG as a
// full disk fails them with ENOSPC): exit 1 with a diagnosis on stderr, every file left whole.
// The appending stream of timeseries.csv was never checked and left a cut last line; the
// failure then came out as exit 2 ("nothing written").
TEST(HostileInput, FullDiskDuringTheSeries) {
    const fs::path out = fresh_dir("hostile_full_series");
    TaborLimits l;
    l.file_bytes = 32 << 10;  // the first series and checkpoint fit; the series, one row per step, outgrows it
    const CommandResult r = run_base(out, {"--set", "output.timeseries_interval_s=1e-12", "--set", "output.vtk=false", "--set",
                                           "stages.0.max_duration_s=1e-3"}, l);
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("run failed"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    expect_whole_rows(out / "timeseries.csv");
}

// The same with snapshots: the file that does not fit is a VTK file or the final checkpoint.
TEST(HostileInput, FullDiskDuringSnapshots) {
    const fs::path out = fresh_dir("hostile_full_vtk");
    TaborLimits l;
    l.file_bytes = 24 << 10;
    const CommandResult r = run_base(out, {"--set", "factories.0.count=150", "--set", "output.vtk_interval_s=5e-7"}, l);
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    expect_whole_rows(out / "timeseries.csv");
}

// A read-only output folder: nothing can be written (exit 1 or 2, never a crash).
TEST(HostileInput, ReadOnlyOutput) {
    if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
    const fs::path out = fresh_dir("hostile_ro");
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
    const CommandResult r = run_base(out, {});
    fs::permissions(out, fs::perms::owner_all);
    EXPECT_EQ(r.signal, 0) << r.output;
    EXPECT_EQ(r.exit_code, 1) << r.output;
}

// Devices are not files: a mesh or a checkpoint read from /dev/zero allocated gigabytes.
TEST(HostileInput, DeviceFilesAreRefused) {
    const fs::path out = fresh_dir("hostile_dev");
    TaborLimits l;
    l.seconds = 60;
    expect_bad_input(run_base(out / "a", {"--set", "geometries.0={name = \"plate\", kind = \"mesh\", material = \"aluminium\", file = \"/dev/zero\"}"}, l),
                     out / "a", "not a regular file");
    expect_bad_input(run_base(out / "b", {"--restart", "/dev/zero"}, l), out / "b", "not a regular file");
    const CommandResult r = run_tabor({"run", "/dev/zero", "--quiet", "--out", (out / "c").string()}, l);
    EXPECT_EQ(r.exit_code, 2) << r.output;
}

// run.name names the default output folder out/<name>: "/abs/x", "../x" and "" pointed elsewhere.
TEST(HostileInput, RunNameIsOnePathComponent) {
    for (const std::string& name : std::vector<std::string>{"/abs/x", "../x", "", ".", "a/b"}) {
        // no --out: the default folder out/<name> is the one at stake
        const CommandResult r = run_tabor({"run", base(), "--quiet", "--set", "run.name=\"" + name + "\""});
        EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
        EXPECT_NE(r.output.find("run.name"), std::string::npos) << r.output;
    }
}

// `tabor contact`: every number finite and in range, N an integer in [2, 1e6], no --wall with a
// second radius. NaN or negative adhesion silently meant none; inf gave nan/null output with
// exit 0; N = 2.9 became 2; N = 3e9 went through an undefined static_cast<int>.
TEST(HostileInput, ContactOptions) {
    const Args c = {"contact", "--law", "jkr_hysteretic"};
    const Args range = {"--overlap-range", "-1e-8", "1e-8", "11"};
    auto with = [&](Args a, bool add_range) {
        Args all = c;
        all.insert(all.end(), a.begin(), a.end());
        if (add_range) all.insert(all.end(), range.begin(), range.end());
        return all;
    };
    const std::vector<Args> bad = {
        with({"--work-of-adhesion", "-1"}, true), with({"--work-of-adhesion", "nan"}, true),
        with({"--edem-interfacial-energy", "-0.5"}, true), with({"--edem-interfacial-energy", "nan"}, true),
        with({"--work-of-adhesion", "inf"}, true), with({"--radius", "inf"}, true), with({"--youngs-modulus", "inf"}, true),
        with({"--work-of-adhesion", "1e-3", "--overlap-range", "-1e-8", "inf", "11"}, false),
        with({"--work-of-adhesion", "1e-3", "--wall", "--radius-2", "1e-5"}, true),
        with({"--work-of-adhesion", "1e-3", "--overlap-range", "-1e-8", "1e-8", "1e9"}, false),
        with({"--work-of-adhesion", "1e-3", "--overlap-range", "-1e-8", "1e-8", "2.9"}, false),
        with({"--work-of-adhesion", "1e-3", "--overlap-range", "-1e-8", "1e-8", "3e9"}, false),
        with({"--work-of-adhesion", "1e-3", "--overlap-range", "-1", "1", "11"}, false)};
    for (const Args& a : bad) {
        const CommandResult r = run_tabor(a);
        std::string line;
        for (const auto& w : a) line += w + " ";
        EXPECT_EQ(r.exit_code, 2) << line << ": " << r.output;
        EXPECT_EQ(r.output.find("overlap_m"), std::string::npos) << line << ": no curve for refused input: " << r.output;
    }
    const CommandResult ok = run_tabor(with({"--work-of-adhesion", "4e-3", "--wall", "--format", "json"}, true));
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    EXPECT_EQ(ok.output.find("null"), std::string::npos) << ok.output;
}

// A range check of CLI11 printed DBL_MAX with all its 309 digits.
TEST(HostileInput, RangeMessagesAreShort) {
    const fs::path out = fresh_dir("hostile_range");
    const CommandResult r = run_base(out / "a", {"--threads", "-1"});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_LT(r.output.size(), 400u) << r.output;
}

// output.vtk = false wrote the first and the last snapshot anyway.
TEST(HostileInput, VtkOffWritesNoVtk) {
    const fs::path out = fresh_dir("hostile_vtk");
    const CommandResult r = run_base(out, {"--set", "output.vtk=false"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(fs::exists(out / "vtk"));
    EXPECT_FALSE(fs::exists(out / "particles.pvd"));
}

// A restart from a finished run's checkpoint listed the final snapshot twice in particles.pvd.
TEST(HostileInput, RestartOfAFinishedRunAddsNoSnapshot) {
    const fs::path out = fresh_dir("hostile_pvd");
    ASSERT_EQ(run_base(out, {}).exit_code, 0);
    const std::string before = tabor::test::read_text(out / "particles.pvd");
    const CommandResult r = run_base(out, {"--restart", (out / "checkpoint.tabor").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(tabor::test::read_text(out / "particles.pvd"), before);
}

// After a restart, summary.json's spatial_sorts counted the last invocation only.
TEST(HostileInput, SpatialSortsCountAcrossARestart) {
    const fs::path out = fresh_dir("hostile_sorts");
    const Args longer = {"--set", "stages.0.max_duration_s=4e-5", "--set", "run.neighbour_skin_m=1e-7"};
    auto plus = [&](Args a) { Args all = longer; all.insert(all.end(), a.begin(), a.end()); return all; };
    ASSERT_EQ(run_base(out / "straight", longer).exit_code, 0);
    ASSERT_EQ(run_base(out / "split", plus({"--max-steps", "40"})).exit_code, 3);
    ASSERT_EQ(run_base(out / "split", plus({"--restart", (out / "split" / "checkpoint.tabor").string()})).exit_code, 0);
    std::ifstream a(out / "straight" / "summary.json"), b(out / "split" / "summary.json");
    const auto ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
    // the sort at the first build comes before the checkpoint: the restarted run must count it
    ASSERT_GE(ja["spatial_sorts"].get<int>(), 1);
    EXPECT_EQ(jb["spatial_sorts"], ja["spatial_sorts"]);
}

// A SIGKILL during a checkpoint write leaves checkpoint.tabor.tmp.<pid>; the next run in that
// folder removes it (its process is gone).
TEST(HostileInput, StaleTemporariesAreRemoved) {
    const fs::path out = fresh_dir("hostile_tmp");
    // a pid that is no process: above the kernel's largest pid (at most 2^22)
    const fs::path stale = out / "checkpoint.tabor.tmp.99999999";
    std::ofstream(stale) << "half a checkpoint";
    ASSERT_EQ(run_base(out, {}).exit_code, 0);
    EXPECT_FALSE(fs::exists(stale));
}
