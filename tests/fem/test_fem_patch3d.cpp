// Tests of the 3-D elastic block under a rigid circular patch (tabor/fem/patch3d.hpp): the closed
// forms, the normal and tangential stiffness on a small mesh against them, the upper-bound property
// of the displacement-driven FE energy, and the same answer on all ranks together and on each rank
// alone (ctest also runs this binary under mpirun with 2 ranks: tests/CMakeLists.txt).
//
// Reference values: Johnson, Contact Mechanics (1985): rigid flat circular punch, Boussinesq,
// k_n = 2aE/(1−ν²) (ch. 3); no-slip tangential displacement of a circle, Mindlin (1949),
// k_t = 8Ga/(2−ν) (§3.6, §7.2). The tolerances come from the mesh and block-size study in
// docs/fem_reference.md ("3-D patch stiffness").
#include "tabor/fem/patch3d.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tabor/laws/contact_laws.hpp"

namespace tf = tabor::fem;

// Upper bounds of k/k_closed − 1 on the small mesh (Q1, L/a = 16, 3 edge refinements), from the
// study in docs/fem_reference.md. The excess has two parts: the finite block, c·a/L with c ≈ 1.0
// (tangential) to 1.1 (normal) from the block-size series (L/a = 16…128 on one mesh), ≈ 6.5–7 %
// at L/a = 16; and the Q1 discretisation at this mesh, ≈ 5–6 % (Q1 against Q2 on the same cells).
// Measured: +13.75 % normal, +11.69 % tangential. The bounds add 0.75 points for CG/AMG and
// platform differences: a third of what one edge refinement changes (2 → 3 levels: −2.3 and
// −2.8 points), so a mesh that lost a level of resolution fails.
constexpr double kNormalBound = 0.145;
constexpr double kTangentialBound = 0.125;

namespace {

// PA6-like material (data/pa6_sls_powder.toml: E = 3.4 GPa, ν = 0.35), a 10 µm contact radius
tf::Patch3dProblem small_problem(tf::PatchLoad load) {
    tf::Patch3dProblem p;
    p.youngs_modulus_pa = 3.4e9;
    p.poisson_ratio = 0.35;
    p.radius_m = 1e-5;
    p.displacement_m = 1e-8;
    p.load = load;
    p.block_size_over_radius = 16.0;
    p.global_refinements = 0;
    p.edge_refinements = 3;
    return p;
}

}  // namespace

TEST(FemPatch3d, ClosedForms) {
    // ν = 0: E* = E and G = E/2, so k_n = 2aE and k_t = 8(E/2)a/2 = 2aE: the two agree
    EXPECT_DOUBLE_EQ(tf::punch_normal_stiffness(2.0, 0.0, 3.0), 12.0);
    EXPECT_DOUBLE_EQ(tf::patch_tangential_stiffness(2.0, 0.0, 3.0), 12.0);
    // ν = 0.5: k_t/k_n = (8Ga/(3/2))/(2aE/(3/4)) = (16G/3)/(8E/3) = 2G/E = 1/(1+ν) = 2/3
    EXPECT_NEAR(tf::patch_tangential_stiffness(1.0, 0.5, 1.0) / tf::punch_normal_stiffness(1.0, 0.5, 1.0), 2.0 / 3.0, 1e-15);
    // two identical bodies in series: half the one-body stiffness, the DEM's 8G*a (contact_laws.hpp)
    const double E = 3.4e9, nu = 0.35, a = 1e-5;
    const double Gstar = tabor::contact::effective_shear_modulus(E, nu, E, nu);
    EXPECT_NEAR(tabor::contact::tangential_contact_stiffness(a, Gstar), 0.5 * tf::patch_tangential_stiffness(E, nu, a),
                1e-12 * tf::patch_tangential_stiffness(E, nu, a));
}

TEST(FemPatch3d, NormalStiffnessOnASmallMesh) {
    const tf::Patch3dResult r = tf::solve_patch3d(small_problem(tf::PatchLoad::normal), tf::PatchCommunicator::self);
    EXPECT_DOUBLE_EQ(r.closed_form_n_m, tf::punch_normal_stiffness(3.4e9, 0.35, 1e-5));
    // the finite block with fixed far faces and the FE space are both stiffer than the half-space
    EXPECT_GT(r.relative_error, 0.0);
    EXPECT_LT(r.relative_error, kNormalBound);
}

TEST(FemPatch3d, TangentialStiffnessOnASmallMesh) {
    const tf::Patch3dResult r = tf::solve_patch3d(small_problem(tf::PatchLoad::tangential), tf::PatchCommunicator::self);
    EXPECT_DOUBLE_EQ(r.closed_form_n_m, tf::patch_tangential_stiffness(3.4e9, 0.35, 1e-5));
    EXPECT_GT(r.relative_error, 0.0);
    EXPECT_LT(r.relative_error, kTangentialBound);
}

TEST(FemPatch3d, RefinementLowersTheStiffness) {
    // displacement data: the FE energy of a nested (refined) space is lower, k decreases towards
    // the block's exact value
    auto p = small_problem(tf::PatchLoad::tangential);
    p.edge_refinements = 2;
    const double coarse = tf::solve_patch3d(p, tf::PatchCommunicator::self).stiffness_n_m;
    p.edge_refinements = 3;
    const double fine = tf::solve_patch3d(p, tf::PatchCommunicator::self).stiffness_n_m;
    EXPECT_LT(fine, coarse);
}

TEST(FemPatch3d, BondedPatchIsStifferThanMixed) {
    // holding the unloaded components adds constraints: the energy (and k) can only grow
    auto p = small_problem(tf::PatchLoad::normal);
    p.edge_refinements = 2;
    const double mixed = tf::solve_patch3d(p, tf::PatchCommunicator::self).stiffness_n_m;
    p.condition = tf::PatchCondition::bonded;
    const double bonded = tf::solve_patch3d(p, tf::PatchCommunicator::self).stiffness_n_m;
    EXPECT_GT(bonded, mixed);
}

TEST(FemPatch3d, RejectsIncompressibleMaterial) {
    auto p = small_problem(tf::PatchLoad::normal);
    p.poisson_ratio = 0.5;
    EXPECT_THROW(tf::solve_patch3d(p), std::invalid_argument);
}

TEST(FemPatch3dMpi, SameAnswerOnAllRanksAndOnOneRank) {
    // on the world communicator (1 rank under plain ctest, 2 under the mpirun test) and on each
    // rank alone: the same mesh and equations, a different partition and AMG hierarchy; CG to a
    // relative residual of 1e-10 leaves an energy difference far below 1e-8
    for (const auto load : {tf::PatchLoad::normal, tf::PatchLoad::tangential}) {
        auto p = small_problem(load);
        p.edge_refinements = 2;
        const tf::Patch3dResult all = tf::solve_patch3d(p, tf::PatchCommunicator::world);
        const tf::Patch3dResult one = tf::solve_patch3d(p, tf::PatchCommunicator::self);
        EXPECT_EQ(all.n_ranks, tf::MpiSession::world_size());
        EXPECT_EQ(one.n_ranks, 1);
        EXPECT_EQ(all.n_dofs, one.n_dofs);
        EXPECT_NEAR(all.stiffness_n_m / one.stiffness_n_m, 1.0, 1e-8);
    }
}

int main(int argc, char** argv) {
    const tf::MpiSession mpi(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    // every rank runs the tests (the world solves need all of them); only rank 0 prints
    if (tf::MpiSession::world_rank() != 0) {
        auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
    }
    return RUN_ALL_TESTS();
}
