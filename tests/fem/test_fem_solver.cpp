// Tests of the deal.II FEM reference (tabor/fem/solver.hpp) and its input (tabor/fem/input.hpp).
// References: the consistent tangent against central finite differences of the residual (no
// physics); Hertz F = (4/3)E*√R* δ^{3/2} [Johnson 1985 §4.2] for the repulsive law; the mapping
// of two spheres to (R*, E*) [Johnson 1985 §3.4, §4.2] against a run with the mapped values.
// Meshes are coarser than in `tabor verify` (quick); the tolerances say what they still hold.
// Verification (against the closed forms above): FemTangent, FemHertz, FemMapping. Regression
// (against this solver's own earlier output, labelled so at each value): FemAdaptive, FemPath.
#include "support/fixtures.hpp"
#include "tabor/fem/input.hpp"
#include "tabor/fem/solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "tabor/core/config.hpp"

namespace tf = tabor::fem;

namespace {

tf::FemProblem hertz_problem(double R1, double R2, double E1, double nu1, double E2, double nu2) {
    tf::FemProblem p;
    p.contact = tf::fem_contact_from_spheres({R1, E1, nu1, R2, E2, nu2});
    p.law = tf::SurfaceLaw::repulsive;
    p.profile = tf::ProfileShape::spheres;
    const double R = p.contact.effective_radius_m;
    p.path.delta_start_m = 1e-4 * R;
    p.path.delta_max_m = 1e-2 * R;
    p.path.delta_end_m = p.path.delta_max_m;
    p.path.log_spacing = true;
    p.path.steps_per_branch = 4;
    p.mesh.cells_per_radius = 12;
    return p;
}

double hertz(double d, double E, double R) { return 4.0 / 3.0 * E * std::sqrt(R) * std::pow(d, 1.5); }

}  // namespace

TEST(FemTangent, ConsistentTangentMatchesFiniteDifferencesOfTheResidual) {
    tf::FemProblem p;
    p.contact = tf::fem_contact_from_spheres({27.5e-6, 3.4e9, 0.35, 27.5e-6, 3.4e9, 0.35});
    p.law = tf::SurfaceLaw::lennard_jones;
    p.work_of_adhesion_j_m2 = 0.02;
    p.equilibrium_distance_m = tf::equilibrium_distance_for_tabor(p.contact.effective_radius_m, p.contact.effective_modulus_pa, 0.02, 1.0);
    p.path.delta_start_m = -2 * p.equilibrium_distance_m;
    p.path.delta_max_m = 5 * p.equilibrium_distance_m;
    p.path.delta_end_m = p.path.delta_start_m;
    p.mesh.refinement_offset = -2;
    // at δ = −1 z0 the synthetic bump (3 z0) brings gaps from below z0 (repulsion) to the softening tail
    const tf::TangentCheck c = tf::check_tangent_fd(p, -1.0 * p.equilibrium_distance_m, 1e-6);
    EXPECT_TRUE(c.negative_slope_sampled);  // the indefinite part of the tangent is exercised
    EXPECT_LT(c.min_gap_over_z0, 1.2);       // and the repulsive/stiff part too
    // central differences: error O(ε²·|R'''|) plus roundoff O(eps/ε): 1e-6 is far above both
    EXPECT_LT(c.max_rel_error, 1e-6);
}

TEST(FemHertz, RepulsiveLawReproducesHertzOnACoarseMesh) {
    const tf::FemProblem p = hertz_problem(27.5e-6, 27.5e-6, 3.4e9, 0.35, 3.4e9, 0.35);
    const tf::FemResult r = tf::solve_fem(p);
    ASSERT_TRUE(r.completed) << r.message;
    ASSERT_GE(r.points.size(), 5u);  // 4 nominal geometric steps (halved where Newton needs it)
    for (const auto& pt : r.points) {
        const double ref = hertz(pt.delta_m, p.contact.effective_modulus_pa, p.contact.effective_radius_m);
        // coarse quick mesh (12 cells per contact radius): 1 % is the acceptance criterion
        EXPECT_NEAR(pt.force_n / ref, 1.0, 0.01) << pt.delta_m;
        // contact radius √(R*δ): resolved to a fraction of a surface cell (1/12 of a)
        EXPECT_NEAR(pt.contact_radius_m / std::sqrt(p.contact.effective_radius_m * pt.delta_m), 1.0, 0.1) << pt.delta_m;
        EXPECT_GT(pt.elastic_energy_j, 0.0);
    }
    EXPECT_TRUE(r.jumps.empty());
}

TEST(FemMapping, OnlyEstarEntersAndTwoUnequalSpheresEqualTheirEffectiveSphere) {
    // [J85 §3.4]: with frictionless surfaces the normal displacement depends on E/(1−ν²) only, so the
    // FEM half-space's own ν must not matter; and two unequal elastic spheres equal one sphere of
    // radius R* with modulus E* against a rigid flat (up to the O(a²/R²) sag difference of the
    // exact sphere profiles, < 1e-4 at δ/R* = 1e-3).
    auto at = [](tf::FemProblem p, double nu_fem) {
        p.poisson_ratio = nu_fem;
        p.mesh.far_field_factor = 1e4;  // the far-field truncation (u = 0 at |x| = L) depends on ν: push it to 1e-4 of δ
        p.path.delta_start_m = 1e-3 * p.contact.effective_radius_m;
        p.path.delta_max_m = 1.0001 * p.path.delta_start_m;
        p.path.delta_end_m = p.path.delta_max_m;
        p.path.steps_per_branch = 2;
        p.path.log_spacing = false;
        const auto r = tf::solve_fem(p);
        EXPECT_TRUE(r.completed);
        return r.points.front().force_n;
    };
    const tf::FemProblem two = hertz_problem(10e-6, 30e-6, 3.4e9, 0.35, 69e9, 0.33);
    const double f_two_0 = at(two, 0.0), f_two_45 = at(two, 0.45);
    // ν-independence up to the far-field truncation (|x| = 1e4 × contact zone)
    EXPECT_NEAR(f_two_45 / f_two_0, 1.0, 1e-3);
    tf::FemProblem one = hertz_problem(two.contact.effective_radius_m, std::numeric_limits<double>::infinity(), 1.0, 0.0,
                                       std::numeric_limits<double>::infinity(), 0.0);
    one.contact.effective_modulus_pa = two.contact.effective_modulus_pa;  // E1 = E* (1 − 0²): the mapped sphere on a rigid flat
    EXPECT_NEAR(at(one, 0.0) / f_two_0, 1.0, 1e-3);
}

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream(path) << text;
    return path.string();
}
const std::string kGood = tabor::test::fixture_text("fem_lennard_jones.toml");
}  // namespace

TEST(FemInput, ReadsPresetStyleInputAndConvertsGammaAndUnits) {
    const tf::FemRun run = tf::load_fem_input(write_temp("tabor_fem_good.toml", kGood));
    EXPECT_NEAR(run.problem.work_of_adhesion_j_m2, 0.002, 1e-18);  // w = 2Γ (EDEM convention)
    EXPECT_NEAR(run.problem.path.delta_start_m, -3 * 4e-10, 1e-24);
    EXPECT_EQ(run.problem.path.delta_end_m, run.problem.path.delta_start_m);
    EXPECT_EQ(run.problem.law, tf::SurfaceLaw::lennard_jones);
}

// [path] force_jump_test: by default on from μ = 0.3 (the rule of verification/src/cases_fem.cpp),
// off below; the key overrides either way. kGood: R* = 13.75 µm, E* = 3.4e9/(2(1−0.35²)) =
// 1.937e9 Pa, w = 2e-3 J/m², z0 = 0.4 nm, so μ = (R* w²/(E*² z0³))^{1/3} = 0.61; z0 = 4 nm gives 0.061.
TEST(FemInput, ForceJumpTestFollowsTheTaborParameterUnlessSet) {
    const auto path = write_temp("tabor_fem_jump_test.toml", kGood);
    EXPECT_TRUE(tf::load_fem_input(path).problem.path.force_jump_test);
    EXPECT_FALSE(tf::load_fem_input(path, {"surface.equilibrium_distance_m=4e-9"}).problem.path.force_jump_test);
    EXPECT_TRUE(tf::load_fem_input(path, {"surface.equilibrium_distance_m=4e-9", "path.force_jump_test=true"}).problem.path.force_jump_test);
    EXPECT_FALSE(tf::load_fem_input(path, {"path.force_jump_test=false"}).problem.path.force_jump_test);
    EXPECT_THROW(tf::load_fem_input(path, {"path.force_jump_test=2"}), tabor::ConfigError);
}

TEST(FemInput, AdaptiveKeysAreOptInAndRefusedForTheRepulsiveLaw) {
    const auto path = write_temp("tabor_fem_adaptive.toml", kGood);
    EXPECT_FALSE(tf::load_fem_input(path).problem.mesh.adaptive);  // default: the a-priori mesh
    const tf::FemRun a = tf::load_fem_input(path, {"mesh.adaptive=true", "mesh.adaptive_start_factor=8", "mesh.adaptive_coarsen=false"});
    EXPECT_TRUE(a.problem.mesh.adaptive);
    EXPECT_EQ(a.problem.mesh.adaptive_start_factor, 8.0);
    EXPECT_FALSE(a.problem.mesh.adaptive_coarsen);
    EXPECT_THROW(tf::load_fem_input(path, {"mesh.adaptive=1"}), tabor::ConfigError);
    EXPECT_THROW(tf::load_fem_input(path, {"mesh.adaptive_start_factor=0.5"}), tabor::ConfigError);
    const auto hertz = std::string(TABOR_SOURCE_DIR) + "/examples/fem/hertz.toml";
    EXPECT_NO_THROW(tf::load_fem_input(hertz, {"mesh.adaptive=false"}));
    try {
        tf::load_fem_input(hertz, {"mesh.adaptive=true"});
        FAIL() << "accepted adaptive refinement for the repulsive law";
    } catch (const tabor::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("mesh.adaptive"), std::string::npos) << e.what();
    }
}

// Adaptive refinement at the contact edge (MeshSpec::adaptive) on the μ = 1 preset
// (examples/fem/maugis.toml: the verification's μ = 1 PA6 pair, Δ̄ to 1 and back past the jump-out)
// at refinement_offset −2, the coarsest of the adaptive mesh study (docs/fem_reference.md).
// REGRESSION value, not a verification: the reference is this solver's own a-priori mesh at
// refinement_offset 0 on the same path, pull-off 1.67020 πwR*
// (`tabor fem examples/fem/maugis.toml`; 1.670 in the verification case fem_maugis, and its own
// mesh study changed it by 0.005 % on the last refinement). Measured: adaptive at −2
// gives 1.670136 (−0.004 %); the adaptive study at −2, −1, 0, 1, 2 gives 1.670136, 1.670202,
// 1.670223, 1.670226, 1.670226 (changes ≤ 0.004 %), so −2 is 0.0054 % below its converged value.
// The tolerance 0.1 % is about 20× that (room for a path that halves its steps differently on
// another platform: the a-priori −2 run sampled one more point and moved by 0.014 %) and 5× below
// the 0.5 % mesh acceptance of the FEM reference (docs/fem_reference.md).
TEST(FemAdaptive, EdgeEndsFinerThanItStartedAndMatchesTheFineAPrioriPullOff) {
    const tf::FemRun run = tf::load_fem_input(std::string(TABOR_SOURCE_DIR) + "/examples/fem/maugis.toml",
                                              {"mesh.adaptive=true", "mesh.refinement_offset=-2"});
    const tf::FemResult r = tf::solve_fem(run.problem);
    ASSERT_TRUE(r.completed) << r.message;
    EXPECT_GE(r.refinement_events, 1);
    EXPECT_GT(r.n_cells, r.initial_cells);
    EXPECT_GE(r.max_dofs, r.n_dofs);
    // the cell at the final contact edge (the axis: the path ends separated, after the jump-out):
    // the starting band cell is 4× the a-priori one, the edge cell min(s, neck)/4 or neck/40, so at
    // least 4× finer than where it started
    EXPECT_EQ(r.final_edge_radius_m, 0.0);
    EXPECT_LE(r.edge_cell_final_m, 0.25 * r.edge_cell_initial_m) << r.edge_cell_initial_m << " -> " << r.edge_cell_final_m;
    const tf::FemProblem& p = run.problem;
    const double pull_off = r.pull_off_force_n / (std::numbers::pi * p.work_of_adhesion_j_m2 * p.contact.effective_radius_m);
    constexpr double kRegressionPullOff = 1.67020;  // πwR*: this solver, a-priori mesh at offset 0 (above)
    EXPECT_NEAR(pull_off / kRegressionPullOff, 1.0, 1e-3) << pull_off;
    EXPECT_EQ(r.jumps.size(), 2u);  // one jump-in, one jump-out, as on the a-priori mesh
}

// Regression (a behaviour of this solver, no reference value): a deep, coarse path whose unloading branch starts steep (Δ̄ ≈ 11, F ≈ 40
// πwR* at the turn). Before the turn-secant rule in solve_fem every smallest step after the turn
// changed F by more than the 0.05 πwR* jump threshold and was recorded as a jump-out (151 of them),
// after which the DEM table could not be built. The physics has one jump-in and one jump-out.
TEST(FemPath, SteepTurnToUnloadingIsNotAJumpOut) {
    const tf::FemRun run = tf::load_fem_input(std::string(TABOR_SOURCE_DIR) + "/examples/fem/maugis.toml",
                                              {"mesh.refinement_offset=-3", "path.steps_per_branch=40", "path.delta_max_over_z0=20"});
    const tf::FemResult r = tf::solve_fem(run.problem);
    ASSERT_TRUE(r.completed) << r.message;
    ASSERT_EQ(r.jumps.size(), 2u);
    EXPECT_EQ(r.jumps[0].branch, +1);
    EXPECT_EQ(r.jumps[1].branch, -1);
    EXPECT_NO_THROW(tf::tabulated_law_from_fem(run.problem, r));
}

TEST(FemInput, BadInputNamesFileLineKeyAndExpectation) {
    std::string bad = kGood;
    bad.replace(bad.find("\"lennard_jones\""), 15, "\"lennard\"");
    const auto path = write_temp("tabor_fem_bad_law.toml", bad);
    try {
        tf::load_fem_input(path);
        FAIL() << "accepted an unknown law";
    } catch (const tabor::ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(path + ":6"), std::string::npos) << m;
        EXPECT_NE(m.find("surface.law"), std::string::npos) << m;
        EXPECT_NE(m.find("lennard_jones"), std::string::npos) << m;
    }
    std::string both = kGood;
    both += "";
    both.insert(both.find("equilibrium_distance_m"), "tabor_parameter = 2\n");
    EXPECT_THROW(tf::load_fem_input(write_temp("tabor_fem_both.toml", both)), tabor::ConfigError);
    std::string typo = kGood;
    typo += "[mesh]\nrefinement_ofset = 1\n";
    EXPECT_THROW(tf::load_fem_input(write_temp("tabor_fem_typo.toml", typo)), tabor::ConfigError);
    std::string order = kGood;
    order.replace(order.find("delta_max_maugis = 1.0"), 22, "delta_max_maugis = -9.");
    EXPECT_THROW(tf::load_fem_input(write_temp("tabor_fem_order.toml", order)), tabor::ConfigError);
}
