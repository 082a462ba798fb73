// The FEM input on the edges of what a direct solver can do: an input whose mesh would be
// degenerate (UMFPACK then failed with an uncaught deal.II ExcUMFPACKError, exit 134) or whose
// mesh would not fit in memory (3.8 GB in 30 s at μ = 1e300) is refused before any deal.II work,
// by the input reader (ConfigError, exit 2) or by the solver's set-up (std::invalid_argument,
// exit 2).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "tabor/core/config.hpp"
#include "tabor/fem/input.hpp"
#include "tabor/fem/solver.hpp"

namespace {

std::string example(const std::string& name) { return std::string(TABOR_SOURCE_DIR) + "/examples/fem/" + name; }

/// How the input ends before any solve: "input" (ConfigError), "setup" (invalid_argument from
/// solve_fem, which sets up the mesh before it assembles anything) or "" (accepted).
std::string refusal(const std::string& file, const std::string& set) {
    tabor::fem::FemRun run;
    try {
        run = tabor::fem::load_fem_input(file, {set});
    } catch (const tabor::ConfigError&) {
        return "input";
    }
    const auto t0 = std::chrono::steady_clock::now();
    try {
        // a first progress point means the solve started: stop there (an accepted input)
        struct Started {};
        tabor::fem::solve_fem(run.problem, [](const tabor::fem::FemPoint&) { throw Started{}; });
    } catch (const std::invalid_argument&) {
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << "refused late: " << set;
        return "setup";
    } catch (...) {
    }
    return "";
}

}  // namespace

TEST(FemHostileInput, DegenerateMeshSizes) {
    EXPECT_EQ(refusal(example("hertz.toml"), "mesh.zone_radius_m=1e-300"), "setup");
    EXPECT_EQ(refusal(example("hertz.toml"), "mesh.band_radius_m=1e-300"), "setup");
    EXPECT_EQ(refusal(example("jkr_limit.toml"), "mesh.zone_radius_m=1e-300"), "setup");
}

TEST(FemHostileInput, ContactSizesOutOfRange) {
    EXPECT_EQ(refusal(example("hertz.toml"), "contact.radius_m=1e300"), "input");
    EXPECT_EQ(refusal(example("hertz.toml"), "contact.radius_m=1e-300"), "input");
    EXPECT_EQ(refusal(example("hertz.toml"), "contact.youngs_modulus_pa=1e300"), "input");
    EXPECT_EQ(refusal(example("hertz.toml"), "path.delta_max_over_radius=1e300"), "input");
    EXPECT_EQ(refusal(example("jkr_limit.toml"), "path.delta_max_over_radius=1e300"), "input");
}

TEST(FemHostileInput, LennardJonesOutOfRange) {
    EXPECT_EQ(refusal(example("jkr_limit.toml"), "surface.tabor_parameter=1e-300"), "input");
    EXPECT_EQ(refusal(example("jkr_limit.toml"), "surface.tabor_parameter=1e300"), "input");
    EXPECT_EQ(refusal(example("jkr_limit.toml"), "surface.work_of_adhesion_j_m2=1e300"), "input");
}

// The shipped presets stay accepted (their first point is computed).
TEST(FemHostileInput, PresetsAreAccepted) {
    EXPECT_EQ(refusal(example("hertz.toml"), "run.name=\"x\""), "");
    EXPECT_EQ(refusal(example("jkr_limit.toml"), "run.name=\"x\""), "");
}
