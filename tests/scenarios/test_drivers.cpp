// Scenario drivers end to end: each quick preset (examples/*/quick.toml), reduced further with
// --set-style overrides so that the three runs together stay within about two minutes on 2 cores,
// runs through the run API (tabor::scenarios::run); the readout keys must be in summary.json and be
// physically sane. Also: option refusal, and the force_rise_after_plateau stop rule.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tabor/core/config.hpp"
#include "tabor/dem/protocol.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"
#include "tabor/scenarios/run.hpp"

namespace dem = tabor::dem;
namespace scenarios = tabor::scenarios;
namespace fs = std::filesystem;

namespace {

fs::path example(const std::string& rel) { return fs::path(TABOR_SOURCE_DIR) / "examples" / rel; }

fs::path temp_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("tabor_drivers_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// A preset through the run API (tabor::scenarios::run): the summary it returns in memory is the
/// summary.json it wrote; the library draws no figure, it only says which one its driver wants.
nlohmann::json run_preset(const std::string& rel, const std::vector<std::string>& overrides, const fs::path& out,
                          const std::string& figure_key = "") {
    dem::RunOptions o;
    o.out_dir = out;
    o.threads = 1;
    o.quiet = true;
    const scenarios::RunOutcome r = scenarios::run(example(rel).string(), overrides, o);
    EXPECT_EQ(r.result.status, dem::RunStatus::finished) << r.result.message;
    std::ifstream in(out / "summary.json");
    EXPECT_TRUE(in.good()) << "no summary.json in " << out;
    const nlohmann::json s = nlohmann::json::parse(in);
    EXPECT_EQ(s, r.result.summary);
    for (const auto& [k, v] : r.result.readout.items()) EXPECT_EQ(s.at(k), v) << k;
    if (!figure_key.empty()) {
        EXPECT_FALSE(s.contains(figure_key));
        EXPECT_EQ(r.figures.size(), 1u);
        if (!r.figures.empty()) {
            EXPECT_EQ(r.figures[0].summary_key, figure_key);
        }
    }
    return s;
}

/// Every stage ran; mass is conserved where no factory runs (particles are never removed).
void check_common(const nlohmann::json& s, std::size_t stages) {
    ASSERT_EQ(s.at("status"), "finished");
    ASSERT_EQ(s.at("stages").size(), stages);
    EXPECT_FALSE(s.contains("readout_error")) << s.value("readout_error", "");
    std::uint64_t created = 0;
    for (const auto& [k, f] : s.at("factories").items()) created += f.at("created").get<std::uint64_t>();
    EXPECT_EQ(s.at("final").at("particles").get<std::uint64_t>(), created) << "particles lost or escaped";
}

bool finite_number(const nlohmann::json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

}  // namespace

// Heap: a reduced quick heap (150 base + 200 poured, 4 sectors, 3 fit points per sector). Bounds: the angle of a pile of frictional
// spheres lies between ~10 deg (frictionless-like slumping) and 80 deg (a near-vertical cohesive
// column would fail the fit); the measured PA6 value is 37 +- 2.5 deg. Height and base radius must
// be positive and inside the domain (height below the 0.9 mm outlet, radius < half the 2.4 mm period).
// The pour keeps the factory's default 2 000 attempts a step: with the preset's 200 this reduced
// heap (seed 1) has a sector of 2.2 deg whose flank line meets the base 1.34 mm out, beyond the
// half period, which the readout does not yet reject (docs/scenarios.md, "A limit of the sector fit").
TEST(ScenarioDrivers, HeapQuickReadout) {
    const fs::path out = temp_dir("heap");
    const auto s = run_preset("heap/quick.toml",
                              {"factories.0.count=150", "factories.1.count=200", "factories.1.max_attempts=2000",
                               "stages.1.stop.0.at_least=350", "scenario.sectors=4", "scenario.min_fit_points=3",
                               "stages.2.max_duration_s=0.012", "stages.3.max_duration_s=0.004"},
                              out, "heap_figure");
    check_common(s, 4);
    for (const char* k : {"angle_of_repose_deg", "angle_of_repose_std_deg", "heap_height_m", "heap_base_radius_m", "particles",
                          "heap_fit_rms_residual_m", "heap_sector_angles_deg"})
        ASSERT_TRUE(s.contains(k)) << k;
    ASSERT_TRUE(s.at("heap_ok").get<bool>()) << s.value("heap_failure", "");
    const double a = s.at("angle_of_repose_deg").get<double>();
    EXPECT_GT(a, 10.0);
    EXPECT_LT(a, 80.0);
    EXPECT_GE(s.at("angle_of_repose_std_deg").get<double>(), 0.0);
    EXPECT_GT(s.at("heap_height_m").get<double>(), 0.0);
    EXPECT_LT(s.at("heap_height_m").get<double>(), 0.9e-3);
    EXPECT_GT(s.at("heap_base_radius_m").get<double>(), 0.0);
    EXPECT_LT(s.at("heap_base_radius_m").get<double>(), 1.2e-3);
    EXPECT_GT(s.at("particles").get<int>(), 0);
    // the rest report agrees with the stage records of the same summary (the closing stages 2
    // and 3 stop on kinetic energy and speed; the base stage's criterion does not count, the pour
    // follows it)
    ASSERT_EQ(s.at("heap_rest_stages").get<int>(), 2);
    bool met = true;
    for (const auto& st : s.at("stages"))
        if ((st.at("name") == "rest_energy" || st.at("name") == "rest_speed") &&
            st.at("end_reason").get<std::string>().rfind("max_duration_s", 0) == 0)
            met = false;
    EXPECT_EQ(s.at("heap_at_rest").get<bool>(), met);
    EXPECT_EQ(s.contains("heap_rest_unmet_stages"), !met);
    EXPECT_GE(s.at("final_max_speed_m_s").get<double>(), 0.0);
    // the speed quantiles (Simulation::speed_quantile) are ordered and bounded by the top speed
    const auto& qs = s.at("final_speed_quantiles_m_s");
    EXPECT_LE(qs.at("0.5").get<double>(), qs.at("0.9").get<double>());
    EXPECT_LE(qs.at("0.9").get<double>(), qs.at("0.99").get<double>());
    EXPECT_LE(qs.at("0.99").get<double>(), s.at("final_max_speed_m_s").get<double>());
    EXPECT_TRUE(fs::exists(out / "heap_profile.json"));
    fs::remove_all(out);
}

// Uniaxial: the quick preset with half the mass. The compaction stage stops on 988 Pa, so the
// consolidation stress is >= 988 Pa and (one step of overshoot at 40 mm/s) well below 10x that;
// the porosity of a compacted sphere packing lies in (0.3, 0.8) (dense random packing 0.36,
// loose cohesive beds up to ~0.7); fc, when a plateau is found, is positive and below the
// consolidation stress x 2 (a bed cannot carry much more unconfined than it was consolidated to);
// a peak, if any, is above the plateau.
TEST(ScenarioDrivers, UniaxialQuickReadout) {
    const fs::path out = temp_dir("uniaxial");
    const auto s = run_preset("uniaxial/quick.toml", {"factories.0.mass_kg=0.7e-7", "factories.0.region.height_m=1.4e-3",
                                                      "geometries.3.centre_m=[0.0, 0.0, 1.5e-3]"},
                              out, "uniaxial_figure");
    check_common(s, 4);
    for (const char* k : {"unconfined_yield_strength_pa", "peak_strength_pa", "consolidation_stress_pa", "porosity_at_consolidation",
                          "particles"})
        ASSERT_TRUE(s.contains(k)) << k;
    const double sc = s.at("consolidation_stress_pa").get<double>();
    EXPECT_GE(sc, 988.0);
    EXPECT_LT(sc, 9880.0);
    const double por = s.at("porosity_at_consolidation").get<double>();
    EXPECT_GT(por, 0.3);
    EXPECT_LT(por, 0.8);
    const auto& fc = s.at("unconfined_yield_strength_pa");
    if (!fc.is_null()) {
        EXPECT_TRUE(finite_number(fc));
        EXPECT_GT(fc.get<double>(), 0.0);
        EXPECT_LT(fc.get<double>(), 2.0 * sc);
        if (!s.at("peak_strength_pa").is_null()) {
            EXPECT_GT(s.at("peak_strength_pa").get<double>(), fc.get<double>());
        }
    } else {
        EXPECT_TRUE(s.contains("plateau_failure"));
    }
    EXPECT_TRUE(fs::exists(out / "uniaxial_curve.json"));
    fs::remove_all(out);
}

// Spreading: the quick preset with a shorter plate and blade travel. Packing fractions of a
// sphere layer lie in [0, 0.74] (0.74: densest packing); coverage in [0, 1]; roughness >= 0 and
// below the layer thickness + a largest particle (heights are capped by the powder top, which a
// 100 um gap keeps below ~0.1 mm + 95 um); deposited mass ratio in [0, 1/0.46 * 0.74].
// Plumbing only: the driver runs the preset, computes every key and writes its map, and the values
// respect the bounds any layer must (Ra ≤ Sq, 0 ≤ coverage ≤ 1, ...). It does NOT check the layer
// quality, which a supply cut to 300 particles cannot represent (the full quick preset: coverage
// 0.27 on the powder-covered plate, 0 on bare aluminium; examples/spreading/quick.toml).
TEST(ScenarioDrivers, SpreadingQuickPlumbingAndBounds) {
    const fs::path out = temp_dir("spreading");
    const auto s = run_preset("spreading/quick.toml",
                              {"factories.0.count=300", "scenario.x_max_m=1.6e-3", "stages.1.max_duration_s=0.04",
                               "stages.2.max_duration_s=2e-3"},
                              out, "spreading_figure");
    check_common(s, 3);
    for (const char* k : {"packing_fraction_mean", "packing_fraction_std", "roughness_ra_m", "roughness_sq_m", "coverage",
                          "deposited_mass_ratio", "empty_patch_count"})
        ASSERT_TRUE(s.contains(k)) << k;
    ASSERT_TRUE(s.at("spreading_ok").get<bool>()) << s.value("spreading_failure", "");
    const double pf = s.at("packing_fraction_mean").get<double>();
    EXPECT_GE(pf, 0.0);
    EXPECT_LE(pf, 0.74);
    EXPECT_GE(s.at("packing_fraction_std").get<double>(), 0.0);
    const double cov = s.at("coverage").get<double>();
    EXPECT_GE(cov, 0.0);
    EXPECT_LE(cov, 1.0);
    EXPECT_GE(s.at("roughness_ra_m").get<double>(), 0.0);
    EXPECT_LE(s.at("roughness_ra_m").get<double>(), s.at("roughness_sq_m").get<double>() + 1e-15);  // Ra <= Sq always
    EXPECT_LT(s.at("roughness_sq_m").get<double>(), 0.2e-3);
    const double dm = s.at("deposited_mass_ratio").get<double>();
    EXPECT_GE(dm, 0.0);
    EXPECT_LE(dm, 0.74 / 0.46);
    EXPECT_TRUE(fs::exists(out / "spreading_map.json"));
    fs::remove_all(out);
}

// Unknown or bad [scenario] options are refused at load time, naming the key.
TEST(ScenarioDrivers, BadOptionsRefused) {
    auto refused = [](const std::string& rel, const std::vector<std::string>& ov, const std::string& key) {
        try {
            (void)scenarios::load(example(rel).string(), ov);
            ADD_FAILURE() << rel << " accepted " << ov.back();
        } catch (const tabor::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
        }
    };
    refused("heap/quick.toml", {"scenario.sector_count=8"}, "sector_count");
    refused("heap/quick.toml", {"scenario.fit_high_fraction=0.1"}, "fit_high_fraction");
    refused("uniaxial/quick.toml", {"scenario.lid=\"mould_left\""}, "lid");
    refused("uniaxial/quick.toml", {"scenario.unconfined_stage=\"nope\""}, "unconfined_stage");
    refused("uniaxial/quick.toml", {"stages.3.stop.0.min_plateau_m=-1"}, "min_plateau_m");
    refused("spreading/quick.toml", {"scenario.x_max_m=0.5e-3"}, "x_max_m");
    refused("spreading/quick.toml", {"scenario.kind=\"heaps\""}, "kind");
}

// force_rise_after_plateau on synthetic lid curves: approach (zero force), linear loading,
// plateau, then a late rise. Fires only after the rise, not on the plateau alone.
TEST(ScenarioDrivers, ForceRiseAfterPlateauRule) {
    scenarios::PlateauRiseRule c;
    c.min_plateau_m = 20e-6;
    c.rise_rel = 0.2;
    std::vector<double> x, f;
    auto force = [](double u) {  // u in m of lid travel
        if (u < 20e-6) return 0.0;
        if (u < 40e-6) return 1e-4 * (u - 20e-6) / 20e-6;
        if (u < 120e-6) return 1e-4 * (1.0 + 0.02 * std::sin(u * 3e5));
        return 1e-4 * (1.0 + (u - 120e-6) / 20e-6);
    };
    bool fired_on_plateau = false;
    double fired_at = -1.0;
    for (int k = 0; k <= 200; ++k) {
        const double u = k * 1e-6;
        x.push_back(u);
        f.push_back(force(u));
        if (scenarios::force_rose_after_plateau(c, x, f)) {
            if (u <= 120e-6) fired_on_plateau = true;
            if (fired_at < 0) fired_at = u;
        }
    }
    EXPECT_FALSE(fired_on_plateau);
    EXPECT_GT(fired_at, 120e-6);
    EXPECT_LT(fired_at, 150e-6);  // 20 % above the plateau is reached at 124 um (+ median lag)
}
