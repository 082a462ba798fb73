// Tests of scenario-file validation: every class of bad input is refused before any work by a
// tabor::ConfigError naming the file, the line, the exact key path, what was expected and what
// was got; `--set` overrides; and, through the `tabor` CLI, exit code 2 with nothing written for bad
// input and the expected outputs for a tiny valid run.
//
// Every case starts from one small valid scenario (kBase, 20 particles) and changes one thing, so a
// refusal can only be due to that change. Line numbers are looked up in the text actually written.
#include "support/fixtures.hpp"
#include "tabor/core/config.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

using namespace tabor;
using namespace tabor::dem;
namespace fs = std::filesystem;

namespace {

// A valid scenario: the demo (settle_pa6.toml), shrunk to 20 particles and a few steps.
const std::string kBase = tabor::test::fixture_text("config_base.toml");

/// `text` with the one occurrence of `from` replaced by `to` (fails the test if not exactly one).
std::string replace(const std::string& text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in the scenario";
    if (pos == std::string::npos) return text;
    EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' occurs more than once";
    std::string out = text;
    out.replace(pos, from.size(), to);
    return out;
}

/// 1-based line of the first occurrence of `needle` in `text` (0 if absent).
int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    if (pos == std::string::npos) return 0;
    int line = 1;
    for (std::size_t k = 0; k < pos; ++k)
        if (text[k] == '\n') ++line;
    return line;
}

/// 1-based line of the n-th (0-based) occurrence of `needle` (0 if absent).
int line_of_nth(const std::string& text, const std::string& needle, int n) {
    std::size_t pos = text.find(needle);
    for (int k = 0; k < n && pos != std::string::npos; ++k) pos = text.find(needle, pos + 1);
    if (pos == std::string::npos) return 0;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class ConfigErrors : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("tabor_cfg_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    std::string write(const std::string& text, const std::string& name = "scenario.toml") {
        const fs::path p = dir_ / name;
        std::ofstream(p) << text;
        return p.string();
    }

    /// Load `text`; it must be refused. Returns the error (file checked here).
    ConfigError refused(const std::string& text, const std::vector<std::string>& overrides = {}) {
        const std::string path = write(text);
        try {
            tabor::scenarios::load(path, overrides);
        } catch (const ConfigError& e) {
            EXPECT_EQ(e.file, path) << e.what();
            return e;
        }
        ADD_FAILURE() << "the scenario was accepted";
        return ConfigError("accepted");
    }

    /// Expect a refusal at `key` on `line`, with `expected` and `got` contained in those fields;
    /// the message must name file, line, key, expected and got.
    void expect_refused(const std::string& text, const std::string& key, int line, const std::string& expected,
                        const std::string& got, const std::vector<std::string>& overrides = {}) {
        ASSERT_GT(line, 0) << "bad test: line not found";
        const ConfigError e = refused(text, overrides);
        EXPECT_EQ(e.key, key) << e.what();
        EXPECT_EQ(e.line, line) << e.what();
        EXPECT_TRUE(contains(e.expected, expected)) << "expected field: '" << e.expected << "', wanted '" << expected << "'";
        EXPECT_TRUE(contains(e.got, got)) << "got field: '" << e.got << "', wanted '" << got << "'";
        const std::string msg = e.what();
        EXPECT_TRUE(contains(msg, e.file + ":" + std::to_string(line) + ": " + key + ": expected ")) << msg;
        EXPECT_TRUE(contains(msg, e.expected)) << msg;
        EXPECT_TRUE(contains(msg, "got " + e.got)) << msg;
    }

    std::unique_ptr<Scenario> accepted(const std::string& text, const std::vector<std::string>& overrides = {}) {
        const std::string path = write(text);
        try {
            return tabor::scenarios::load(path, overrides);
        } catch (const ConfigError& e) {
            ADD_FAILURE() << "refused: " << e.what();
        }
        return nullptr;
    }

    fs::path dir_;
};

// ---------------------------------------------------------------------------------------------------

TEST_F(ConfigErrors, BaseScenarioIsValid) {
    auto sc = accepted(kBase);
    ASSERT_TRUE(sc);
    EXPECT_EQ(sc->name, "cfg_test");
    EXPECT_EQ(sc->seed, 3u);
    ASSERT_EQ(sc->factories.size(), 1u);
    EXPECT_EQ(sc->factories[0].target_count, 20u);
    EXPECT_EQ(sc->sim.particles.size(), 0u) << "loading must not create particles";
    ASSERT_EQ(sc->stages.size(), 1u);
    EXPECT_DOUBLE_EQ(sc->stages[0].max_duration_s, 3e-6);
}

TEST_F(ConfigErrors, UnknownKeyAtTopLevel) {
    const std::string t = replace(kBase, "[output]", "[outptu]");
    expect_refused(t, "outptu", line_of(t, "[outptu]"), "a known key", "unknown key 'outptu'");
    const std::string t2 = "seeds = 4\n" + kBase;
    expect_refused(t2, "seeds", line_of(t2, "seeds = 4"), "a known key", "unknown key 'seeds'");
}

TEST_F(ConfigErrors, UnknownKeyInsideTable) {
    const std::string t = replace(kBase, "seed = 3", "sead = 3");
    expect_refused(t, "run.sead", line_of(t, "sead = 3"), "a known key", "unknown key 'sead'");
    const std::string t2 = replace(kBase, "periodic = [true, true, false]", "periodic = [true, true, false]\nperiodc = [true, true, true]");
    expect_refused(t2, "domain.periodc", line_of(t2, "periodc ="), "a known key", "unknown key 'periodc'");
}

TEST_F(ConfigErrors, UnknownKeyInsideArrayOfTablesEntry) {
    const std::string t = replace(kBase, "density_kg_m3 = 1140.0", "densty_kg_m3 = 1140.0");
    // the species then lacks a density, but the typo must be what is reported (materials come first)
    expect_refused(t, "materials[0].densty_kg_m3", line_of(t, "densty_kg_m3"), "a known key", "unknown key 'densty_kg_m3'");
    const std::string t2 = replace(kBase, "rolling_model = \"type_a\"\n\n[[factories]]", "rolling_modle = \"type_a\"\n\n[[factories]]");
    expect_refused(t2, "interactions[1].rolling_modle", line_of(t2, "rolling_modle"), "a known key", "unknown key 'rolling_modle'");
    const std::string t3 = replace(kBase, "count = 20", "count = 20\nintial_velocity_m_s = [0.0, 0.0, 0.0]");
    expect_refused(t3, "factories[0].intial_velocity_m_s", line_of(t3, "intial_velocity_m_s"), "a known key",
                   "unknown key 'intial_velocity_m_s'");
}

TEST_F(ConfigErrors, UnknownKeyInsideInlineTable) {
    // region
    const std::string t = replace(kBase, "max_m = [0.4e-3, 0.4e-3, 0.7e-3] }", "max_m = [0.4e-3, 0.4e-3, 0.7e-3], margin_m = 1e-6 }");
    expect_refused(t, "factories[0].region.margin_m", line_of(t, "region = {"), "a known key", "unknown key 'margin_m'");
    // size_distribution
    const std::string t2 = replace(kBase, "max_m = 95e-6 }", "max_m = 95e-6, mode_m = 50e-6 }");
    expect_refused(t2, "species[0].size_distribution.mode_m", line_of(t2, "size_distribution ="), "a known key",
                   "unknown key 'mode_m'");
    // stop (inline table inside an inline array of a [[stages]] entry)
    const std::string t3 = replace(kBase, "after_s = 2e-3 }", "after = 2e-3 }");
    expect_refused(t3, "stages[0].stop[0].after", line_of(t3, "stop = ["), "a known key", "unknown key 'after'");
}

TEST_F(ConfigErrors, MissingRequiredKey) {
    // in an array-of-tables entry: the line is that entry's header
    const std::string t = replace(kBase, "youngs_modulus_pa = 69e9\n", "");
    expect_refused(t, "materials[1].youngs_modulus_pa", line_of_nth(t, "[[materials]]", 1), "required", "nothing");
    const std::string t2 = replace(kBase, "sliding_friction = 0.33\n", "");
    expect_refused(t2, "interactions[1].sliding_friction", line_of_nth(t2, "[[interactions]]", 1), "required", "nothing");
    const std::string t3 = replace(kBase, "max_duration_s = 3e-6\n", "");
    expect_refused(t3, "stages[0].max_duration_s", line_of(t3, "[[stages]]"), "a number (required key)", "nothing");
    // in an inline table: the line of the inline table
    const std::string t4 = replace(kBase, "sigma_m = 10e-6, ", "");
    expect_refused(t4, "species[0].size_distribution.sigma_m", line_of(t4, "size_distribution ="), "required", "nothing");
    // a required section
    const std::string t5 = replace(kBase, "[domain]\nmin_m = [0.0, 0.0, -0.1e-3]\nmax_m = [0.4e-3, 0.4e-3, 1.0e-3]\nperiodic = [true, true, false]\n", "");
    expect_refused(t5, "domain", 1, "a table (required section)", "nothing");
}

TEST_F(ConfigErrors, WrongType) {
    // string for a number
    const std::string t = replace(kBase, "youngs_modulus_pa = 3.4e9", "youngs_modulus_pa = \"3.4e9\"");
    expect_refused(t, "materials[0].youngs_modulus_pa", line_of(t, "youngs_modulus_pa = \"3.4e9\""), "a number",
                   "the string \"3.4e9\"");
    // number for a string
    const std::string t2 = replace(kBase, "material = \"pa6\"", "material = 5");
    expect_refused(t2, "species[0].material", line_of(t2, "material = 5"), "a string", "the integer 5");
    // array of 2 for a vec3
    const std::string t3 = replace(kBase, "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 1.0]");
    expect_refused(t3, "geometries[0].normal", line_of(t3, "normal = [0.0, 1.0]"), "an array of 3 numbers", "an array of 2");
    // a string inside a vec3
    const std::string t4 = replace(kBase, "gravity_m_s2 = [0.0, 0.0, -9.81]", "gravity_m_s2 = [0.0, 0.0, \"-9.81\"]");
    expect_refused(t4, "stages[0].gravity_m_s2", line_of(t4, "gravity_m_s2"), "an array of 3 numbers", "element 2 is the string");
    // a float where an integer is needed
    const std::string t5 = replace(kBase, "count = 20", "count = 20.0");
    expect_refused(t5, "factories[0].count", line_of(t5, "count = 20.0"), "an integer", "the number 20");
    // a table where an array of tables is needed... and a number where a table is needed
    const std::string t6 = replace(kBase, "size_distribution = { kind = \"truncated_gaussian\", mean_m = 55e-6, sigma_m = 10e-6, min_m = 25e-6, max_m = 95e-6 }",
                                   "size_distribution = 55e-6");
    expect_refused(t6, "species[0].size_distribution", line_of(t6, "size_distribution = 55e-6"), "a table", "the number 5.5e-05");
}

TEST_F(ConfigErrors, YoungsModulusNotPositive) {
    for (const std::string v : {"0.0", "-3.4e9"}) {
        const std::string t = replace(kBase, "youngs_modulus_pa = 69e9", "youngs_modulus_pa = " + v);
        expect_refused(t, "materials[1].youngs_modulus_pa", line_of(t, "youngs_modulus_pa = " + v), "a number > 0", v == "0.0" ? "0" : "-3.4e+09");
    }
}

TEST_F(ConfigErrors, PoissonRatioOutsideOpenRange) {
    for (const std::string v : {"-1.0", "0.5", "0.7", "-1.5"}) {
        const std::string t = replace(kBase, "poisson_ratio = 0.35", "poisson_ratio = " + v);
        expect_refused(t, "materials[0].poisson_ratio", line_of(t, "poisson_ratio = " + v), "a number in (-1, 0.5)", "");
    }
    // just inside both ends is fine
    for (const std::string v : {"-0.99", "0.499"}) EXPECT_TRUE(accepted(replace(kBase, "poisson_ratio = 0.35", "poisson_ratio = " + v))) << v;
}

TEST_F(ConfigErrors, RestitutionOutsideHalfOpenRange) {
    const std::string t = replace(kBase, "restitution = 0.5\nsliding_friction = 0.57", "restitution = 0.0\nsliding_friction = 0.57");
    expect_refused(t, "interactions[0].restitution", line_of(t, "restitution = 0.0"), "a number in (0, 1]", "0");
    const std::string t2 = replace(kBase, "restitution = 0.5\nsliding_friction = 0.33", "restitution = 1.2\nsliding_friction = 0.33");
    expect_refused(t2, "interactions[1].restitution", line_of(t2, "restitution = 1.2"), "a number in (0, 1]", "1.2");
    EXPECT_TRUE(accepted(replace(kBase, "restitution = 0.5\nsliding_friction = 0.57", "restitution = 1.0\nsliding_friction = 0.57")));
    // a stage-level interaction change is validated the same way
    const std::string t3 = replace(kBase, "max_duration_s = 3e-6", "max_duration_s = 3e-6\ninteractions = [{ between = [\"powder\", \"plate\"], restitution = 1.5 }]");
    expect_refused(t3, "stages[0].interactions[0].restitution", line_of(t3, "interactions = [{"), "a number in (0, 1]", "1.5");
}

TEST_F(ConfigErrors, NegativeFriction) {
    const std::string t = replace(kBase, "sliding_friction = 0.57", "sliding_friction = -0.1");
    expect_refused(t, "interactions[0].sliding_friction", line_of(t, "sliding_friction = -0.1"), "a number >= 0", "-0.1");
    const std::string t2 = replace(kBase, "rolling_friction = 0.1\nrolling_model = \"type_a\"\n\n[[factories]]",
                                   "rolling_friction = -0.01\nrolling_model = \"type_a\"\n\n[[factories]]");
    expect_refused(t2, "interactions[1].rolling_friction", line_of(t2, "rolling_friction = -0.01"), "a number >= 0", "-0.01");
}

TEST_F(ConfigErrors, SlipRule) {
    const std::string t = replace(kBase, "edem_interfacial_energy_j_m2 = 2e-3", "edem_interfacial_energy_j_m2 = 2e-3\nslip_rule = \"spring_only\"");
    expect_refused(t, "interactions[0].slip_rule", line_of(t, "slip_rule"), "one of: spring_carries_cap, spring_capped", "\"spring_only\"");
    auto sc = accepted(replace(kBase, "edem_interfacial_energy_j_m2 = 2e-3", "edem_interfacial_energy_j_m2 = 2e-3\nslip_rule = \"spring_capped\""));
    ASSERT_TRUE(sc);
    EXPECT_EQ(sc->sim.table.pair_interaction(0, 0).slip_rule, SlipRule::spring_capped);
    auto sc2 = accepted(kBase);  // the default: the verified rule
    ASSERT_TRUE(sc2);
    EXPECT_EQ(sc2->sim.table.pair_interaction(0, 0).slip_rule, SlipRule::spring_carries_cap);
}

// run.type_a_rolling: one of the two rules; the default is static_kinetic (Simulation::TypeARolling)
TEST_F(ConfigErrors, TypeARollingRule) {
    const std::string t = replace(kBase, "timestep_fraction_of_rayleigh = 0.4", "timestep_fraction_of_rayleigh = 0.4\ntype_a_rolling = \"sum_cap\"");
    expect_refused(t, "run.type_a_rolling", line_of(t, "type_a_rolling"), "one of: static_kinetic, per_contact_cap", "\"sum_cap\"");
    auto sc = accepted(replace(kBase, "timestep_fraction_of_rayleigh = 0.4", "timestep_fraction_of_rayleigh = 0.4\ntype_a_rolling = \"per_contact_cap\""));
    ASSERT_TRUE(sc);
    EXPECT_EQ(sc->sim.type_a_rolling, Simulation::TypeARolling::per_contact_cap);
    auto sc2 = accepted(kBase);
    ASSERT_TRUE(sc2);
    EXPECT_EQ(sc2->sim.type_a_rolling, Simulation::TypeARolling::static_kinetic);
}

// speed_quantile: the fraction is required and in (0, 1]; a threshold as for max_speed
TEST_F(ConfigErrors, SpeedQuantileStop) {
    const std::string stop = "stop = [{ kind = \"kinetic_energy\", below_j = 1e-14, after_s = 2e-3 }]";
    for (const std::string v : {"0.0", "1.5", "-0.2"}) {
        const std::string t = replace(kBase, stop, "stop = [{ kind = \"speed_quantile\", quantile = " + v + ", below_m_s = 5e-3 }]");
        expect_refused(t, "stages[0].stop[0].quantile", line_of(t, "stop = ["), "a number in (0, 1]", "");
    }
    const std::string t = replace(kBase, stop, "stop = [{ kind = \"speed_quantile\", below_m_s = 5e-3 }]");
    expect_refused(t, "stages[0].stop[0].quantile", line_of(t, "stop = ["), "required", "nothing");
    const std::string t2 = replace(kBase, stop, "stop = [{ kind = \"speed_quantile\", quantile = 0.98 }]");
    expect_refused(t2, "stages[0].stop[0]", line_of(t2, "stop = ["), "below_m_s", "");
    auto sc = accepted(replace(kBase, stop, "stop = [{ kind = \"speed_quantile\", quantile = 0.98, below_m_s = 5e-3, after_s = 1e-3 }]"));
    ASSERT_TRUE(sc);
    const StopCondition& c = sc->stages.at(0).stop.at(0);
    EXPECT_EQ(c.kind, StopCondition::Kind::speed_quantile);
    EXPECT_EQ(c.quantile, 0.98);
    EXPECT_EQ(c.value, 5e-3);
    EXPECT_FALSE(c.above);
    EXPECT_EQ(c.label, "speed quantile 0.98 <= 0.005 m/s (after 0.001 s)");
}

TEST_F(ConfigErrors, NegativeAdhesion) {
    const std::string t = replace(kBase, "edem_interfacial_energy_j_m2 = 2e-3", "edem_interfacial_energy_j_m2 = -2e-3");
    expect_refused(t, "interactions[0].edem_interfacial_energy_j_m2", line_of(t, "edem_interfacial_energy_j_m2"), "a number >= 0", "-0.002");
    const std::string t2 = replace(kBase, "edem_interfacial_energy_j_m2 = 2e-3", "work_of_adhesion_j_m2 = -4e-3");
    expect_refused(t2, "interactions[0].work_of_adhesion_j_m2", line_of(t2, "work_of_adhesion_j_m2"), "a number >= 0", "-0.004");
    // the conversion Γ -> w = 2Γ is applied
    auto sc = accepted(replace(kBase, "edem_interfacial_energy_j_m2 = 2e-3", "work_of_adhesion_j_m2 = 4e-3"));
    ASSERT_TRUE(sc);
    auto sc2 = accepted(kBase);
    ASSERT_TRUE(sc2);
    EXPECT_DOUBLE_EQ(sc->sim.table.pair_interaction(0, 0).work_of_adhesion_j_m2, 4e-3);
    EXPECT_DOUBLE_EQ(sc2->sim.table.pair_interaction(0, 0).work_of_adhesion_j_m2, 4e-3);
}

TEST_F(ConfigErrors, BothAdhesionConventions) {
    const std::string t = replace(kBase, "edem_interfacial_energy_j_m2 = 2e-3", "work_of_adhesion_j_m2 = 4e-3\nedem_interfacial_energy_j_m2 = 2e-3");
    expect_refused(t, "interactions[0].edem_interfacial_energy_j_m2", line_of(t, "edem_interfacial_energy_j_m2"), "not both", "both");
}

TEST_F(ConfigErrors, TimestepFractionOutOfRange) {
    for (const std::string v : {"1.5", "0.0", "-0.2"}) {
        const std::string t = replace(kBase, "timestep_fraction_of_rayleigh = 0.4", "timestep_fraction_of_rayleigh = " + v);
        expect_refused(t, "run.timestep_fraction_of_rayleigh", line_of(t, "timestep_fraction_of_rayleigh"), "a number in (0, 1]", "");
    }
    EXPECT_TRUE(accepted(replace(kBase, "timestep_fraction_of_rayleigh = 0.4", "timestep_fraction_of_rayleigh = 1.0")));
    const std::string t = replace(kBase, "timestep_fraction_of_rayleigh = 0.4", "timestep_fraction_of_rayleigh = 0.4\ntimestep_s = 1e-8");
    expect_refused(t, "run.timestep_s", line_of(t, "timestep_s"), "either timestep_s or timestep_fraction_of_rayleigh", "both");
}

TEST_F(ConfigErrors, NegativeSeed) {
    const std::string t = replace(kBase, "seed = 3", "seed = -3");
    expect_refused(t, "run.seed", line_of(t, "seed = -3"), "an integer >= 0", "-3");
}

TEST_F(ConfigErrors, MaxAttemptsOutOfRange) {
    for (const std::string v : {"0", "4294967297"}) {
        const std::string t = replace(kBase, "count = 20", "count = 20\nmax_attempts = " + v);
        expect_refused(t, "factories[0].max_attempts", line_of(t, "max_attempts"), "an integer in [1, 2147483647]", v);
    }
}

TEST_F(ConfigErrors, FactoryRegionTooSmallForLargestParticle) {
    // 50 um tall box, largest particle 95 um (x and y wrap around the periodic domain)
    const std::string t = replace(kBase, "max_m = [0.4e-3, 0.4e-3, 0.7e-3] }", "max_m = [0.4e-3, 0.4e-3, 0.05e-3] }");
    expect_refused(t, "factories[0].region", line_of(t, "region = {"), "diameter 9.5e-05 m", "too small");
    // a cylinder of radius 40 um
    const std::string t2 = replace(kBase, "region = { kind = \"box\", min_m = [0.0, 0.0, 0.0], max_m = [0.4e-3, 0.4e-3, 0.7e-3] }",
                                   "region = { kind = \"cylinder\", base_centre_m = [0.2e-3, 0.2e-3, 0.0], radius_m = 40e-6, height_m = 0.5e-3 }");
    expect_refused(t2, "factories[0].region", line_of(t2, "region = {"), "can hold the largest particle of 'powder'", "too small");
}

TEST_F(ConfigErrors, FactoryRegionOutsideDomain) {
    const std::string t = replace(kBase, "max_m = [0.4e-3, 0.4e-3, 0.7e-3] }", "max_m = [0.4e-3, 0.4e-3, 1.2e-3] }");
    expect_refused(t, "factories[0].region", line_of(t, "region = {"), "inside the domain", "outside");
    const std::string t2 = replace(kBase, "min_m = [0.0, 0.0, 0.0], max_m", "min_m = [0.0, 0.0, -0.2e-3], max_m");
    expect_refused(t2, "factories[0].region", line_of(t2, "region = {"), "inside the domain", "outside");
    // an inverted box
    const std::string t3 = replace(kBase, "min_m = [0.0, 0.0, 0.0], max_m", "min_m = [0.0, 0.0, 0.8e-3], max_m");
    expect_refused(t3, "factories[0].region.max_m", line_of(t3, "region = {"), "max_m > min_m", "component 2");
}

TEST_F(ConfigErrors, UnknownNames) {
    // species in [[interactions]] between
    const std::string t = replace(kBase, "between = [\"powder\", \"powder\"]", "between = [\"powdr\", \"powder\"]");
    expect_refused(t, "interactions[0].between", line_of(t, "powdr"), "a species", "\"powdr\"");
    // geometry in [[interactions]] between
    const std::string t2 = replace(kBase, "between = [\"powder\", \"plate\"]", "between = [\"powder\", \"plat\"]");
    expect_refused(t2, "interactions[1].between", line_of(t2, "plat\"]"), "a species, a geometry or \"*\"", "\"plat\"");
    // material of a species / of a geometry
    const std::string t3 = replace(kBase, "material = \"pa6\"", "material = \"pa66\"");
    expect_refused(t3, "species[0].material", line_of(t3, "pa66"), "[[materials]]", "\"pa66\"");
    const std::string t4 = replace(kBase, "material = \"aluminium\"", "material = \"aluminum\"");
    expect_refused(t4, "geometries[0].material", line_of(t4, "aluminum"), "[[materials]]", "\"aluminum\"");
    // species of a factory, factory of a stage
    const std::string t5 = replace(kBase, "species = \"powder\"", "species = \"powders\"");
    expect_refused(t5, "factories[0].species", line_of(t5, "powders"), "a species", "\"powders\"");
    const std::string t6 = replace(kBase, "factories = [\"fill\"]", "factories = [\"fil\"]");
    expect_refused(t6, "stages[0].factories", line_of(t6, "\"fil\""), "[[factories]]", "\"fil\"");
    // geometry in a stop condition
    const std::string t7 = replace(kBase, "stop = [{ kind = \"kinetic_energy\", below_j = 1e-14, after_s = 2e-3 }]",
                                   "stop = [{ kind = \"geometry_force\", geometry = \"plat\", above_n = 1.0 }]");
    expect_refused(t7, "stages[0].stop[0].geometry", line_of(t7, "stop = ["), "a geometry", "\"plat\"");
    // geometry in a motion
    const std::string t8 = replace(kBase, "max_duration_s = 3e-6", "max_duration_s = 3e-6\nmotions = [{ geometry = \"plat\", velocity_m_s = [0.0, 0.0, -0.01] }]");
    expect_refused(t8, "stages[0].motions[0].geometry", line_of(t8, "motions = ["), "a geometry", "\"plat\"");
    // the same with the names right are accepted
    EXPECT_TRUE(accepted(replace(kBase, "max_duration_s = 3e-6", "max_duration_s = 3e-6\nmotions = [{ geometry = \"plate\", velocity_m_s = [0.0, 0.0, -0.01] }]")));
    // an unknown choice
    const std::string t9 = replace(kBase, "normal_model = \"hertz\"", "normal_model = \"hertz_mindlin\"");
    expect_refused(t9, "interactions[1].normal_model", line_of(t9, "hertz_mindlin"), "one of: hertz, jkr_edem_v1", "\"hertz_mindlin\"");
}

TEST_F(ConfigErrors, MissingInteractionPair) {
    const std::string block = "[[interactions]]\nbetween = [\"powder\", \"plate\"]\nnormal_model = \"hertz\"\nrestitution = 0.5\n"
                              "sliding_friction = 0.33\nrolling_friction = 0.1\nrolling_model = \"type_a\"\n";
    const std::string t = replace(kBase, block, "");
    expect_refused(t, "interactions", line_of(t, "[[interactions]]"), "between = [\"powder\", \"plate\"]", "none");
    // "*" covers all geometries
    EXPECT_TRUE(accepted(replace(kBase, "between = [\"powder\", \"plate\"]", "between = [\"powder\", \"*\"]")));
}

TEST_F(ConfigErrors, TomlSyntaxErrorReportsLine) {
    const std::string t = replace(kBase, "name = \"pa6\"", "name = \"pa6");
    const ConfigError e = refused(t);
    const int line = line_of(t, "name = \"pa6");
    EXPECT_EQ(e.line, line) << e.what();
    EXPECT_TRUE(contains(e.what(), e.file + ":" + std::to_string(line) + ":")) << e.what();
    EXPECT_TRUE(contains(e.expected, "TOML")) << e.what();
    // a duplicated key is a syntax error too
    const std::string t2 = replace(kBase, "seed = 3", "seed = 3\nseed = 4");
    const ConfigError e2 = refused(t2);
    EXPECT_EQ(e2.line, line_of(t2, "seed = 4")) << e2.what();
    EXPECT_TRUE(contains(e2.what(), e2.file + ":" + std::to_string(line_of(t2, "seed = 4")) + ":")) << e2.what();
}

TEST_F(ConfigErrors, PeriodicDomainTooShort) {
    // 0.25 mm periodic length < 3 largest diameters (285 um)
    const std::string t = replace(kBase, "max_m = [0.4e-3, 0.4e-3, 1.0e-3]", "max_m = [0.25e-3, 0.4e-3, 1.0e-3]");
    expect_refused(t, "domain.periodic", line_of(t, "periodic = "), "along axis 0", "0.00025 m");
    // not periodic along x: fine (the factory region is then inside the domain along x... make it so)
    const std::string t2 = replace(replace(t, "periodic = [true, true, false]", "periodic = [false, true, false]"),
                                   "max_m = [0.4e-3, 0.4e-3, 0.7e-3] }", "max_m = [0.25e-3, 0.4e-3, 0.7e-3] }");
    EXPECT_TRUE(accepted(t2));
}

TEST_F(ConfigErrors, OverrideChangesValue) {
    auto sc = accepted(kBase, {"stages.0.max_duration_s=1e-5", "run.seed=11", "materials.0.youngs_modulus_pa=2e9", "run.name=other",
                               "factories.0.region.max_m=[0.4e-3, 0.4e-3, 0.5e-3]"});
    ASSERT_TRUE(sc);
    EXPECT_DOUBLE_EQ(sc->stages[0].max_duration_s, 1e-5);
    EXPECT_EQ(sc->seed, 11u);
    EXPECT_DOUBLE_EQ(sc->sim.species[0].material.youngs_modulus_pa, 2e9);
    EXPECT_EQ(sc->name, "other");
    EXPECT_DOUBLE_EQ(sc->factories[0].region.hi.z, 0.5e-3);
    EXPECT_TRUE(contains(sc->effective_config, "other")) << "the effective config shows the override";
}

TEST_F(ConfigErrors, OverrideCreatingUnknownKeyIsRefused) {
    const ConfigError e = refused(kBase, {"run.sed=4"});
    EXPECT_EQ(e.key, "run.sed");
    EXPECT_EQ(e.line, 0);
    EXPECT_TRUE(contains(e.what(), ":--set: run.sed:")) << e.what();
    const ConfigError e2 = refused(kBase, {"stages.0.max_durations=1.0"});
    EXPECT_EQ(e2.key, "stages[0].max_durations") << e2.what();
    const ConfigError e3 = refused(kBase, {"outptu.vtk=false"});
    EXPECT_EQ(e3.key, "outptu") << e3.what();
}

TEST_F(ConfigErrors, OverrideWithBadValueIsRefused) {
    const ConfigError e = refused(kBase, {"stages.0.max_duration_s=-1"});
    EXPECT_EQ(e.key, "stages[0].max_duration_s");
    EXPECT_EQ(e.line, 0);
    EXPECT_TRUE(contains(e.what(), ":--set: stages[0].max_duration_s: expected a number > 0, got -1")) << e.what();
    // a bare word is a string, refused where a number is expected
    const ConfigError e2 = refused(kBase, {"materials.1.poisson_ratio=abc"});
    EXPECT_EQ(e2.key, "materials[1].poisson_ratio");
    EXPECT_TRUE(contains(e2.got, "the string \"abc\"")) << e2.what();
}

TEST_F(ConfigErrors, OverrideWithBadPathIsRefused) {
    // index past the end of an array of tables
    const ConfigError e = refused(kBase, {"stages.1.max_duration_s=0.1"});
    EXPECT_EQ(e.key, "stages.1.max_duration_s");
    EXPECT_TRUE(contains(e.expected, "an index from 0 to 0 into an array of 1")) << e.what();
    EXPECT_EQ(e.got, "'1'");
    // a non-numeric index
    const ConfigError e2 = refused(kBase, {"stages.first.max_duration_s=0.1"});
    EXPECT_EQ(e2.key, "stages.first.max_duration_s");
    EXPECT_EQ(e2.got, "'first'") << e2.what();
    // descending into a value: the value is named, at any depth
    const ConfigError e3 = refused(kBase, {"run.name.x=1"});
    EXPECT_TRUE(contains(e3.got, "'name', which is the string \"cfg_test\"")) << e3.what();
    const ConfigError e3b = refused(kBase, {"run.name.x.y=1"});
    EXPECT_TRUE(contains(e3b.got, "'name', which is the string")) << e3b.what();
    // no '='
    const ConfigError e4 = refused(kBase, {"run.seed"});
    EXPECT_TRUE(contains(e4.expected, "key.path=value")) << e4.what();
    // all name the file and the override, with line 0 shown as "--set"
    for (const ConfigError* x : {&e, &e2, &e3, &e3b, &e4}) {
        EXPECT_EQ(x->line, 0);
        EXPECT_TRUE(contains(x->what(), x->file + ":--set: " + x->key + ": expected ")) << x->what();
    }
}

// ---------------------------------------------------------------------------------------------------
// Through the CLI.

struct CliResult {
    int exit_code = -1;
    std::string err;
};

CliResult run_cli(const std::string& args, const fs::path& dir) {
    const fs::path err = dir / "stderr.txt";
    const std::string cmd = std::string("'") + TABOR_CLI + "' " + args + " > /dev/null 2> '" + err.string() + "'";
    const int rc = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

TEST_F(ConfigErrors, CliBadFileExitsTwoAndWritesNothing) {
    const std::string t = replace(kBase, "poisson_ratio = 0.35", "poisson_ratio = 0.5");
    const std::string path = write(t, "bad_nu.toml");
    const fs::path out = dir_ / "out_bad";
    const CliResult r = run_cli("run '" + path + "' --quiet --threads 1 --out '" + out.string() + "'", dir_);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, path + ":" + std::to_string(line_of(t, "poisson_ratio = 0.5")) + ": materials[0].poisson_ratio:")) << r.err;
    EXPECT_TRUE(contains(r.err, "expected a number in (-1, 0.5), got 0.5")) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "the --out directory must not be created for bad input";
}

TEST_F(ConfigErrors, CliBadOverrideAndSyntaxErrorExitTwo) {
    const std::string path = write(kBase, "good.toml");
    const fs::path out = dir_ / "out_bad_set";
    const CliResult r = run_cli("run '" + path + "' --quiet --set run.sed=4 --out '" + out.string() + "'", dir_);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, path + ":--set: run.sed:")) << r.err;
    EXPECT_FALSE(fs::exists(out));

    const std::string t = replace(kBase, "count = 20", "count = = 20");
    const std::string bad = write(t, "syntax.toml");
    const CliResult r2 = run_cli("run '" + bad + "' --quiet --out '" + out.string() + "'", dir_);
    EXPECT_EQ(r2.exit_code, 2) << r2.err;
    EXPECT_TRUE(contains(r2.err, bad + ":" + std::to_string(line_of(t, "count = = 20")) + ":")) << r2.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(ConfigErrors, CliTinyValidRunWritesOutputs) {
    // 10 particles, ~190 steps (dt = 0.4 Rayleigh steps of the 25 um particle, about 1.6e-8 s)
    const std::string t = replace(kBase, "count = 20", "count = 10");
    const std::string path = write(t, "tiny.toml");
    const fs::path out = dir_ / "out_ok";
    const CliResult r = run_cli("run '" + path + "' --quiet --threads 1 --out '" + out.string() + "'", dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    for (const char* f : {"summary.json", "timeseries.csv", "particles.pvd"})
        EXPECT_TRUE(fs::exists(out / f)) << f << " missing; stderr: " << r.err;
    EXPECT_GT(fs::file_size(out / "timeseries.csv"), 0u);
}

}  // namespace

// The elasto-plastic laws: their keys are read, required where the law needs them, and refused
// with a law that would ignore them.
TEST_F(ConfigErrors, PlasticLawKeys) {
    const std::string pp = "normal_model = \"jkr_edem_v1\"\nrestitution = 0.5\nsliding_friction = 0.57";
    // Thornton–Ning: accepted with p_y and w; the values arrive in the table
    const std::string tn = replace(kBase, pp, "normal_model = \"thornton_ning\"\nyield_pressure_pa = 1e8\nrestitution = 0.5\nsliding_friction = 0.57");
    auto sc = accepted(tn);
    ASSERT_TRUE(sc);
    EXPECT_EQ(sc->sim.table.pair_interaction(0, 0).normal, NormalModel::thornton_ning);
    EXPECT_DOUBLE_EQ(sc->sim.table.pair_interaction(0, 0).yield_pressure_pa, 1e8);
    EXPECT_DOUBLE_EQ(sc->sim.table.pair_interaction(0, 0).work_of_adhesion_j_m2, 4e-3);
    // ... refused without p_y, with p_y ≤ 0, and p_y with another law
    const std::string tn0 = replace(kBase, pp, "normal_model = \"thornton_ning\"\nrestitution = 0.5\nsliding_friction = 0.57");
    expect_refused(tn0, "interactions[0].yield_pressure_pa", line_of_nth(tn0, "[[interactions]]", 0), "limiting contact pressure", "nothing");
    const std::string tn1 = replace(tn, "yield_pressure_pa = 1e8", "yield_pressure_pa = -1");
    expect_refused(tn1, "interactions[0].yield_pressure_pa", line_of(tn1, "yield_pressure_pa"), "a number in (0", "-1");
    const std::string tn2 = replace(kBase, pp, pp + "\nyield_pressure_pa = 1e8");
    expect_refused(tn2, "interactions[0].yield_pressure_pa", line_of(tn2, "yield_pressure_pa"), "thornton_ning", "jkr_edem_v1");
    // EEPA: all six parameters
    const std::string eepa_keys =
        "normal_model = \"eepa\"\neepa_k1_n_per_m_pow_n = 2.7e7\neepa_plasticity_ratio = 0.5\neepa_exponent = 1.5\n"
        "eepa_constant_pull_off_n = -1e-7\neepa_adhesion_stiffness_n_per_m_pow_chi = 2e3\neepa_adhesion_exponent = 1.0\n"
        "restitution = 0.5\nsliding_friction = 0.57";
    const std::string ee = replace(replace(kBase, pp, eepa_keys), "edem_interfacial_energy_j_m2 = 2e-3\n", "");
    auto se = accepted(ee);
    ASSERT_TRUE(se);
    const Interaction& in = se->sim.table.pair_interaction(0, 0);
    EXPECT_EQ(in.normal, NormalModel::eepa);
    EXPECT_DOUBLE_EQ(in.eepa.k1, 2.7e7);
    EXPECT_DOUBLE_EQ(in.eepa.plasticity_ratio, 0.5);
    EXPECT_DOUBLE_EQ(in.eepa.exponent, 1.5);
    EXPECT_DOUBLE_EQ(in.eepa.constant_pull_off_n, -1e-7);
    EXPECT_DOUBLE_EQ(in.eepa.adhesion_stiffness, 2e3);
    EXPECT_DOUBLE_EQ(in.eepa.adhesion_exponent, 1.0);
    // ... with a work of adhesion (which EEPA would ignore), a positive f0, λ_p = 1, n < 1: refused
    const std::string ew = replace(kBase, pp, eepa_keys);
    expect_refused(ew, "interactions[0].edem_interfacial_energy_j_m2", line_of(ew, "edem_interfacial_energy_j_m2"), "no work of adhesion",
                   "a work of adhesion");
    const std::string ef = replace(ee, "eepa_constant_pull_off_n = -1e-7", "eepa_constant_pull_off_n = 1e-7");
    expect_refused(ef, "interactions[0].eepa_constant_pull_off_n", line_of(ef, "eepa_constant_pull_off_n"), "0]", "1e-07");
    const std::string el = replace(ee, "eepa_plasticity_ratio = 0.5", "eepa_plasticity_ratio = 1.0");
    expect_refused(el, "interactions[0].eepa_plasticity_ratio", line_of(el, "eepa_plasticity_ratio"), "[0, 1)", "1");
    const std::string en = replace(ee, "eepa_exponent = 1.5", "eepa_exponent = 0.8");
    expect_refused(en, "interactions[0].eepa_exponent", line_of(en, "eepa_exponent"), "[1,", "0.8");
    // an EEPA key with another law
    const std::string eh = replace(kBase, pp, pp + "\neepa_exponent = 1.5");
    expect_refused(eh, "interactions[0].eepa_exponent", line_of(eh, "eepa_exponent"), "eepa", "jkr_edem_v1");
    // EEPA without k1
    const std::string ek = replace(ee, "eepa_k1_n_per_m_pow_n = 2.7e7\n", "");
    expect_refused(ek, "interactions[0].eepa_k1_n_per_m_pow_n", line_of_nth(ek, "[[interactions]]", 0), "loading stiffness", "nothing");
}

// Fines: the PA6 log-normal fitted to d10/d50/d90 = 25/55/95 µm runs below the study's 25 µm cut
// down to a stated minimum (5 µm here); the Rayleigh step is that of the smallest particle, so
// it shrinks by exactly min/25 µm (Δt_R ∝ R); an untruncated lower tail is refused.
TEST_F(ConfigErrors, LognormalWithFinesDownToAStatedMinimum) {
    const std::string tg = "{ kind = \"truncated_gaussian\", mean_m = 55e-6, sigma_m = 10e-6, min_m = 25e-6, max_m = 95e-6 }";
    const std::string ln = "{ kind = \"lognormal\", d10_m = 25e-6, d50_m = 55e-6, d90_m = 95e-6, min_m = 5e-6, max_m = 95e-6 }";
    auto base = accepted(kBase);
    auto fines = accepted(replace(kBase, tg, ln));
    ASSERT_TRUE(base && fines);
    const SizeDistribution& sd = fines->sim.species[0].size;
    EXPECT_EQ(sd.kind(), SizeDistributionKind::lognormal);
    EXPECT_DOUBLE_EQ(sd.min_diameter(), 5e-6);
    EXPECT_DOUBLE_EQ(fines->sim.rayleigh_time_step(), tabor::contact::rayleigh_time_step(2.5e-6, 1140.0, 3.4e9, 0.35));
    EXPECT_NEAR(fines->sim.rayleigh_time_step() / base->sim.rayleigh_time_step(), 5.0 / 25.0, 1e-14);
    // the number fraction below the study's 25 µm cut: (Φ(z25) − Φ(z5)) / (Φ(z95) − Φ(z5)),
    // z = ln(d/d50)/σ, σ = ln(95/25)/(2 z90) (fit_lognormal)
    const double sig = std::log(95.0 / 25.0) / (2.0 * kNormalZ90);
    auto z = [&](double d_um) { return std::log(d_um / 55.0) / sig; };
    const double below25 = (normal_cdf(z(25)) - normal_cdf(z(5))) / (normal_cdf(z(95)) - normal_cdf(z(5)));
    EXPECT_NEAR(sd.cdf(25e-6), below25, 1e-12);
    EXPECT_GT(below25, 0.05);  // fines the truncated law leaves out
    // a lognormal without a stated minimum is refused
    const std::string ln0 = replace(kBase, tg, "{ kind = \"lognormal\", d10_m = 25e-6, d50_m = 55e-6, d90_m = 95e-6, max_m = 95e-6 }");
    expect_refused(ln0, "species[0].size_distribution.min_m", line_of(ln0, "size_distribution ="), "a stated minimum diameter > 0", "nothing");
}

TEST_F(ConfigErrors, TabulatedLawKeysAndFile) {
    // the tabulated law (laws/tabulated_law.hpp): file relative to the input, z0 and w required,
    // a missing or malformed file refused naming the file, its line and what was expected
    const std::string pp = "normal_model = \"jkr_edem_v1\"\nrestitution = 0.5\nsliding_friction = 0.57";
    write("# tabor tabulated normal law v1\n# tabor_parameter = 1.0\nbranch,delta_bar,force_bar,contact_radius_bar\n"
          "approach,-3,-0.01,0\napproach,-1,-0.2,0\ncontact,-1,-0.5,0.5\ncontact,0,-0.9,0.8\ncontact,1,0.5,1\n",
          "law.csv");
    const std::string keys = "normal_model = \"tabulated\"\ntabulated_law_file = \"law.csv\"\nequilibrium_distance_m = 4e-10\n"
                             "restitution = 0.5\nsliding_friction = 0.57";
    const std::string ok = replace(kBase, pp, keys);
    auto sc = accepted(ok);
    ASSERT_TRUE(sc);
    const Interaction& in = sc->sim.table.pair_interaction(0, 0);
    EXPECT_EQ(in.normal, NormalModel::tabulated);
    ASSERT_TRUE(in.tabulated);
    EXPECT_DOUBLE_EQ(in.tabulated->tabor_parameter(), 1.0);
    EXPECT_DOUBLE_EQ(in.equilibrium_distance_m, 4e-10);
    EXPECT_DOUBLE_EQ(in.tabulated_tabor_tolerance, 0.10);
    EXPECT_TRUE(contains(in.tabulated_law_file, "law.csv"));
    // missing keys
    const std::string nofile = replace(ok, "tabulated_law_file = \"law.csv\"\n", "");
    expect_refused(nofile, "interactions[0].tabulated_law_file", line_of_nth(nofile, "[[interactions]]", 0), "tabulated law CSV", "nothing");
    const std::string noz0 = replace(ok, "equilibrium_distance_m = 4e-10\n", "");
    expect_refused(noz0, "interactions[0].equilibrium_distance_m", line_of_nth(noz0, "[[interactions]]", 0), "Lennard-Jones range z0", "nothing");
    // a file that is not there, and one with a bad line: the key's line, and the file:line inside
    const std::string missing = replace(ok, "law.csv", "nope.csv");
    ConfigError e = refused(missing);
    EXPECT_EQ(e.key, "interactions[0].tabulated_law_file");
    EXPECT_EQ(e.line, line_of(missing, "tabulated_law_file"));
    EXPECT_TRUE(contains(e.got, "nope.csv") && contains(e.got, "cannot open")) << e.what();
    write("# tabor tabulated normal law v1\n# tabor_parameter = 1.0\nbranch,delta_bar,force_bar,contact_radius_bar\napproach,-3,x,0\n", "bad.csv");
    const std::string bad = replace(ok, "law.csv", "bad.csv");
    e = refused(bad);
    EXPECT_TRUE(contains(e.got, "bad.csv:4: expected a finite number in column 3, got 'x'")) << e.what();
    // a tabulated key with another law
    const std::string stray = replace(kBase, pp, pp + "\nequilibrium_distance_m = 4e-10");
    expect_refused(stray, "interactions[0].equilibrium_distance_m", line_of(stray, "equilibrium_distance_m"), "tabulated", "jkr_edem_v1");
}
