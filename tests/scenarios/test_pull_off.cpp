// The colloidal-probe pull-off test (examples/probe/pull_off.toml, [scenario] kind = "pull_off"):
// the readout as a pure function, and the preset end to end against the JKR pull-off.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"
#include "tabor/scenarios/readouts.hpp"
#include "tabor/scenarios/run.hpp"

namespace dem = tabor::dem;
namespace scenarios = tabor::scenarios;
namespace fs = std::filesystem;

namespace {

nlohmann::json run_probe(const std::vector<std::string>& overrides, const std::string& name) {
    const fs::path out = fs::temp_directory_path() / ("tabor_pull_off_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(out);
    dem::RunOptions o;
    o.out_dir = out;
    o.threads = 1;
    o.quiet = true;
    const scenarios::RunOutcome r = scenarios::run((fs::path(TABOR_SOURCE_DIR) / "examples/probe/pull_off.toml").string(), overrides, o);
    EXPECT_EQ(r.result.status, dem::RunStatus::finished) << r.result.message;
    EXPECT_TRUE(fs::exists(out / "pull_off_curve.json"));
    fs::remove_all(out);
    return r.result.readout;
}

}  // namespace

// The readout on hand-made force histories (compressive positive): the largest tension of the
// pull stage, valid once the last force is zero.
TEST(PullOffReadout, LargestTensionOfABrokenContact) {
    const std::vector<double> load = {0.0, 0.2e-6, 0.7e-6, 1.0e-6};
    const scenarios::PullOffReadout r = scenarios::measure_pull_off(load, {1.0e-6, 0.1e-6, -0.5e-6, -0.8e-6, -0.6e-6, 0.0, 0.0});
    EXPECT_TRUE(r.separated) << r.reason;
    EXPECT_EQ(r.preload_force_n, 1.0e-6);
    EXPECT_EQ(r.pull_off_force_n, 0.8e-6);
    EXPECT_EQ(r.pull_off_index, 3u);
    // still attached at the end: no pull-off
    const scenarios::PullOffReadout a = scenarios::measure_pull_off(load, {1.0e-6, -0.5e-6, -0.8e-6});
    EXPECT_FALSE(a.separated);
    EXPECT_NE(a.reason.find("not broken"), std::string::npos) << a.reason;
    // a non-adhesive contact: no tension, pull-off 0
    const scenarios::PullOffReadout h = scenarios::measure_pull_off(load, {1.0e-6, 0.3e-6, 0.0, 0.0});
    EXPECT_TRUE(h.separated);
    EXPECT_EQ(h.pull_off_force_n, 0.0);
    // no rows, or a probe that never pressed
    EXPECT_FALSE(scenarios::measure_pull_off({}, {0.0}).separated);
    EXPECT_FALSE(scenarios::measure_pull_off(load, {}).separated);
    EXPECT_FALSE(scenarios::measure_pull_off({0.0, 0.0}, {0.0}).separated);
}

// Verification. The preset (EDEM interfacial energy Γ = 2e-3 J/m², w = 2Γ, sphere of radius
// R = 45 µm on a flat: R* = R) against the JKR pull-off 1.5πwR* = 3πΓR (Johnson, Kendall & Roberts,
// Proc. R. Soc. A 324 (1971) 301): within 1 %, the accuracy to which jkr_edem_v1 is verified at
// the preset's 0.2 of the Rayleigh step (docs/verification.md). Measured: +0.66 % (probe speed
// 0.05 mm/s; +2.8 % at 0.2 mm/s and 0.4 of the step). An elastic contact forgets its preload: the
// pull-off after 300 µN (350 times the pull-off) equals the one after 1 µN to 0.1 %. A Hertz
// contact with the aluminium probe carries no tension.
TEST(PullOffPreset, ElasticJkrPullOffIsThreePiGammaRWhateverThePreload) {
    const double gamma = 2e-3, radius = 45e-6;
    const double jkr = 3.0 * std::numbers::pi * gamma * radius;
    const nlohmann::json light = run_probe({}, "light");
    ASSERT_TRUE(light.at("pull_off_separated").get<bool>()) << light.dump();
    const double f_light = light.at("pull_off_force_n").get<double>();
    EXPECT_NEAR(f_light / jkr, 1.0, 0.01) << f_light << " N against 3 pi Gamma R = " << jkr << " N";
    EXPECT_NEAR(light.at("preload_force_n").get<double>(), 1e-6, 0.05e-6);
    const nlohmann::json heavy = run_probe({"stages.0.stop.0.above_n=3e-4"}, "heavy");
    ASSERT_TRUE(heavy.at("pull_off_separated").get<bool>()) << heavy.dump();
    EXPECT_NEAR(heavy.at("pull_off_force_n").get<double>() / f_light, 1.0, 1e-3);
    const nlohmann::json al = run_probe({"geometries.1.material=\"aluminium\"", "interactions.1.normal_model=\"hertz\""}, "aluminium");
    ASSERT_TRUE(al.at("pull_off_separated").get<bool>()) << al.dump();
    EXPECT_LT(al.at("pull_off_force_n").get<double>(), 1e-3 * jkr);
}

// The driver's keys: the probe must be a disk, the two stages must exist and differ.
TEST(PullOffPreset, RefusesABadScenarioTable) {
    const std::string file = (fs::path(TABOR_SOURCE_DIR) / "examples/probe/pull_off.toml").string();
    for (const char* bad : {"scenario.probe=\"base\"", "scenario.probe=\"lid\"", "scenario.pull_stage=\"retract\"", "scenario.pull_stage=\"load\"",
                            "scenario.figures=false"}) {
        try {
            (void)scenarios::load(file, {bad});
            ADD_FAILURE() << bad << " was accepted";
        } catch (const std::exception& e) {
            EXPECT_NE(std::string(e.what()).find("scenario"), std::string::npos) << bad << ": " << e.what();
        }
    }
}
