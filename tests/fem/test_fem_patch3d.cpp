// Tests of the 3-D elastic block under a rigid circular patch (tabor/fem/patch3d.hpp): the closed
// forms, the normal and tangential stiffness on a small mesh against them, the upper-bound property
// of the displacement-driven FE energy, and the same answer on all ranks together and on each rank
// alone (ctest also runs this binary under mpirun with 2 ranks: tests/CMakeLists.txt).
//
// Reference values: Johnson, Contact Mechanics (1985): rigid flat circular punch, Boussinesq,
// k_n = 2aE/(1−ν²) (ch. 3); no-slip tangential displacement of a circle, Mindlin (1949),
// k_t = 8Ga/(2−ν) (§3.6, §7.2); Hertz, a rigid sphere, P = (4/3) a E/(1−ν²) δ (ch. 4). The tolerances come from the mesh and block-size study in
// docs/fem_reference.md ("3-D patch stiffness").
#include "tabor/fem/patch3d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "tabor/fem/partial_slip.hpp"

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

// Partial slip on the small mesh: L/a = 8, Q1, 2 patch refinements (89 patch nodes, cells ≈ a/4
// on the patch, 10665 dofs), P = 10 mN, μ_f = 0.5, cycles at Q*/μP = 0.2, 0.4, 0.6, 0.8, 0.95 with
// 8 steps a branch. Measured there (docs/fem_reference.md, "Partial slip"; tabor_partial_slip_study
// 8 2 2 8), and the bounds:
//  - no-slip stiffness k_FEM/(8Ga/(2−ν)) − 1 = +22.6 % (block c·a/L ≈ 13 % at L/a = 8, and Q1):
//    bound (0, 24 %).
//  - δ(Q*) × k_FEM/k_closed against Cattaneo–Mindlin: +1.9 … +8.7 % (largest at 0.95): bound 10 %.
//    One patch level coarser gives up to +13.8 %, so a lost level fails.
//  - c/a from the stick set's nodal area: within 0.075 of (1 − x)^{1/3} (the stick set moves by
//    rings of nodes a/4 apart): bound 0.10.
//  - loop area × k_FEM/k_closed against Mindlin–Deresiewicz, only where the slip annulus a − c
//    spans two cells or more (x ≥ 0.6): +38.4, +22.5, +21.9 %: bound 42 %. At x = 0.2 and 0.4 the
//    annulus (0.07a, 0.16a) lies within one ring of cells and the loss is off by +212 % and +65 %:
//    not checked here (the finer meshes of `tabor verify` show it converging).
//  - loop area (trapezoids, 8 steps) against the frictional work Σ f Δs: −1.2 … −2.7 %: bound 3.5 %.
//  - discrete normal force P_h/P − 1 = 3.3e-4: bound 1e-3.
constexpr int kSlipTestLevel = 2;
constexpr double kSlipTestBlock = 8.0;
constexpr double kSlipTestStiffness = 0.24, kSlipTestNormalForce = 1e-3, kSlipTestDisplacement = 0.10, kSlipTestStickRadius = 0.10,
                 kSlipTestDissipation = 0.42, kSlipTestWorkBalance = 0.035, kSlipTestResolvedAmplitude = 0.6;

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

TEST(FemPatch3d, PatchReactionIsTheEnergyStiffnessAndTheDirectSolveAgrees) {
    // Two ways to the same discrete number: the patch reaction a(u, v) and the energy 2W/δ (for
    // uniform patch data and the discrete equilibrium both equal k·δ; CG to 1e-10 leaves far less
    // than 1e-8 between them). Amesos KLU on the same matrix gives the same k to that level.
    for (const auto load : {tf::PatchLoad::normal, tf::PatchLoad::tangential}) {
        auto p = small_problem(load);
        p.edge_refinements = 2;
        const tf::Patch3dResult cg = tf::solve_patch3d(p, tf::PatchCommunicator::self);
        EXPECT_NEAR(cg.patch_force_n / (cg.stiffness_n_m * p.displacement_m), 1.0, 1e-8);
        EXPECT_GT(cg.cg_iterations, 0);
        if (load != tf::PatchLoad::normal) continue;  // one factorisation is enough (6 s on 14k dofs)
        p.solver = tf::PatchSolver::direct;
        const tf::Patch3dResult direct = tf::solve_patch3d(p, tf::PatchCommunicator::self);
        EXPECT_NEAR(direct.stiffness_n_m / cg.stiffness_n_m, 1.0, 1e-8);
        EXPECT_EQ(direct.cg_iterations, 0);
    }
}

// Hertz on the small mesh (Q1, 2 edge levels) at L/a = 16 and 32. The finite block's excess is
// c·a/L (block-size study, docs/fem_reference.md "Normal Hertz in 3-D"; for a fixed approach it is
// the same c as the flat punch's, since both see the far field of the same total force), so the
// first-order extrapolation 2 P(32) − P(16) takes it out and leaves the Q1 error. Measured
// (tabor_patch3d_study hertz mixed 16|32 2 2 1): P/P_Hertz − 1 = +12.15 % and +8.41 %, extrapolated
// +4.67 % (the Q1 bulk error; Q2 on the same cells extrapolates to −0.14 %); ∫p r² dA/(P a²) =
// 0.4339 and 0.4244, extrapolated 0.4149 (Hertz 0.4; uniform pressure 0.5, flat punch 2/3); the
// smallest gap outside the patch +0.028 and +0.034 δ (the closed-form gap grows as
// ≈ 1.2 (r/a − 1)^{3/2} δ from the edge: 0.028–0.038 δ at r/a = 1.08–1.10, where the first vertex
// ring outside lies at this resolution). Bounds: the extrapolated force within
// (0, 6 %): stiffer than Hertz (Q1) but by less than the Q1 error of the punch (4–6 %); the raw force
// at L/a = 16 below +13 % (a lost edge level adds +0.45 points, an L/a of 8 about +7); the moment
// within 0.4 ± 0.02; the gap within (−0.01, 0.06) δ, so a patch larger or smaller than the true
// contact (a negative gap, or a wide one) fails.
TEST(FemPatch3d, HertzSphereAgainstTheClosedFormWithTheBlockTermRemoved) {
    auto p = small_problem(tf::PatchLoad::hertz);
    p.edge_refinements = 2;
    const tf::Patch3dResult r16 = tf::solve_patch3d(p, tf::PatchCommunicator::self);
    p.block_size_over_radius = 32.0;
    const tf::Patch3dResult r32 = tf::solve_patch3d(p, tf::PatchCommunicator::self);
    const double P_hertz = tf::hertz_rigid_sphere_force(3.4e9, 0.35, 1e-5, 1e-8);
    EXPECT_NEAR(r16.closed_form_n_m * 1e-8, P_hertz, 1e-12 * P_hertz);
    const double e16 = r16.patch_force_n / P_hertz - 1.0, e32 = r32.patch_force_n / P_hertz - 1.0;
    EXPECT_GT(e32, 0.0);
    EXPECT_LT(e32, e16);  // the larger block is softer
    EXPECT_LT(e16, 0.13);
    const double e_inf = 2.0 * e32 - e16;
    EXPECT_GT(e_inf, 0.0);
    EXPECT_LT(e_inf, 0.06);
    const double m_inf = 2.0 * r32.second_moment_over_force_a2 - r16.second_moment_over_force_a2;
    EXPECT_NEAR(m_inf, tf::kHertzSecondMomentRatio, 0.02);
    for (const auto* r : {&r16, &r32}) {
        EXPECT_GT(r->min_gap_outside_over_delta, -0.01);
        EXPECT_LT(r->min_gap_outside_over_delta, 0.06);
    }
}

TEST(FemPatch3d, HertzLoadIsFrictionless) {
    auto p = small_problem(tf::PatchLoad::hertz);
    p.condition = tf::PatchCondition::bonded;
    EXPECT_THROW(tf::solve_patch3d(p), std::invalid_argument);
}

TEST(FemPatch3dMpi, SameAnswerOnAllRanksAndOnOneRank) {
    // on the world communicator (1 rank under plain ctest, 2 under the mpirun test) and on each
    // rank alone: the same mesh and equations, a different partition and AMG hierarchy; CG to a
    // relative residual of 1e-10 leaves an energy difference far below 1e-8
    for (const auto load : {tf::PatchLoad::normal, tf::PatchLoad::tangential, tf::PatchLoad::hertz}) {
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

// ---- Cattaneo–Mindlin partial slip (tabor/fem/partial_slip.hpp) ---------------------------------
//
// References: Johnson, Contact Mechanics (1985) §7.2 (Cattaneo–Mindlin: c = a(1 − Q/μP)^{1/3},
// δ = 3μP/(16G1*a)[1 − (1 − Q/μP)^{2/3}]) and §7.3 (Mindlin & Deresiewicz 1953: the loop and its
// area); one body on a rigid indenter, G1* = G/(2 − ν).

namespace {

tf::Patch3dProblem slip_problem(int patch_refinements, double block) {
    tf::Patch3dProblem p;
    p.youngs_modulus_pa = 3.4e9;
    p.poisson_ratio = 0.35;
    p.radius_m = 1e-5;
    p.displacement_m = 1e-8;
    p.load = tf::PatchLoad::tangential;
    p.block_size_over_radius = block;
    p.patch_refinements = patch_refinements;
    p.edge_refinements = 0;
    return p;
}

tf::PartialSlipLoading slip_loading(std::vector<double> amplitudes, int steps) {
    tf::PartialSlipLoading l;
    l.normal_force_n = 1e-2;
    l.friction_coefficient = 0.5;
    l.amplitudes_over_mu_p = std::move(amplitudes);
    l.steps_per_branch = steps;
    return l;
}

}  // namespace

TEST(FemPartialSlip, ClosedForms) {
    const double muP = 2.0, G1 = 3.0, a = 0.5;
    // c(0) = a; c(1) = 0
    EXPECT_DOUBLE_EQ(tf::cattaneo_mindlin_stick_radius(a, 0.0), a);
    EXPECT_NEAR(tf::cattaneo_mindlin_stick_radius(a, 1.0), 0.0, 1e-15);
    // the slope at Q = 0 is the no-slip compliance 1/(8 G1* a): δ(x) ≈ x μP/(8G1* a)
    const double x = 1e-7;
    EXPECT_NEAR(tf::cattaneo_mindlin_displacement(muP, G1, a, x) / (x * muP / (8.0 * G1 * a)), 1.0, 1e-6);
    // 8 G1* a is the one-body no-slip stiffness patch_tangential_stiffness, 8Ga/(2 − ν)
    EXPECT_NEAR(8.0 * tf::one_body_tangential_modulus(3.4e9, 0.35) * 1e-5, tf::patch_tangential_stiffness(3.4e9, 0.35, 1e-5), 1e-9);
    // the MD unloading branch runs from (Q*, δ*) to (−Q*, −δ*)
    const double xs = 0.7, ds = tf::cattaneo_mindlin_displacement(muP, G1, a, xs);
    EXPECT_NEAR(tf::mindlin_deresiewicz_unloading_displacement(muP, G1, a, xs, xs), ds, 1e-15);
    EXPECT_NEAR(tf::mindlin_deresiewicz_unloading_displacement(muP, G1, a, xs, -xs), -ds, 1e-15);
    // W is the area between the two branches: midpoint rule with 1e5 intervals (error ~1e-9)
    for (double amp : {0.1, 0.5, 0.95}) {
        const int n = 100000;
        double area = 0.0;
        for (int k = 0; k < n; ++k) {
            const double q = -amp + (k + 0.5) * 2.0 * amp / n;
            area += (tf::mindlin_deresiewicz_unloading_displacement(muP, G1, a, amp, q) + tf::mindlin_deresiewicz_unloading_displacement(muP, G1, a, amp, -q)) *
                    (2.0 * amp * muP / n);
        }
        EXPECT_NEAR(area / tf::mindlin_deresiewicz_dissipation(muP, G1, a, amp), 1.0, 1e-6) << amp;
    }
    // small amplitudes: W → Q*³/(36 G1* a μP); gross slip: W = (3/20) μ²P²/(G1* a)
    EXPECT_NEAR(tf::mindlin_deresiewicz_dissipation(muP, G1, a, 1e-3) / (std::pow(1e-3 * muP, 3) / (36.0 * G1 * a * muP)), 1.0, 2e-3);
    EXPECT_NEAR(tf::mindlin_deresiewicz_dissipation(muP, G1, a, 1.0), 0.15 * muP * muP / (G1 * a), 1e-14);
}

TEST(FemPartialSlip, IndependentSpringsHaveTheElasticPlasticLoop) {
    // A hand-made condensed model with a diagonal compliance: each node is a spring k_i = 1/C_ii
    // with the Coulomb limit F_i = μ p0 w_i, independent of the others. Virgin loading: Q(δ) =
    // Σ min(k_i δ, F_i); a cycle ±δ* of one elastic–perfectly-plastic spring dissipates
    // 4 F_i (δ* − F_i/k_i) where k_i δ* > F_i, else nothing: exact for the frictional work
    // (the slip force is F_i throughout), and the active set must find it.
    tf::PatchCompliance m;
    m.radius_m = 1.0;
    const std::vector<double> k = {1.0, 2.0, 4.0, 8.0}, w = {0.1, 0.3, 0.2, 0.4};
    const std::size_t n = k.size();
    m.compliance_m_per_n.assign(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        m.x_m.push_back(0.1 * i);
        m.y_m.push_back(0.0);
        m.area_m2.push_back(1.0);
        m.hertz_weight_m2.push_back(w[i]);
        m.compliance_m_per_n[i * n + i] = 1.0 / k[i];
    }
    tf::PartialSlipLoading l;
    l.normal_force_n = 2.0 * std::numbers::pi / 3.0;  // p0 = 3P/(2π a²) = 1
    l.friction_coefficient = 1.0;                     // F_i = w_i; μP_h = Σ w = 1
    l.amplitudes_over_mu_p = {0.6, 0.9};
    l.steps_per_branch = 7;
    const tf::PartialSlipResult r = tf::run_partial_slip(m, l, 1.0, 0.25);
    EXPECT_NEAR(r.mu_p_n, 1.0, 1e-12);
    EXPECT_NEAR(r.no_slip_stiffness_n_m, 15.0, 1e-12);
    for (const auto& c : r.cycles) {
        // δ* from Q* = Σ min(k_i δ*, F_i), by bisection
        double lo = 0.0, hi = 10.0;
        for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi);
            double q = 0.0;
            for (std::size_t i = 0; i < n; ++i) q += std::min(k[i] * mid, w[i]);
            (q < c.amplitude_n ? lo : hi) = mid;
        }
        const double ds = 0.5 * (lo + hi);
        double W = 0.0;
        for (std::size_t i = 0; i < n; ++i)
            if (k[i] * ds > w[i]) W += 4.0 * w[i] * (ds - w[i] / k[i]);
        EXPECT_NEAR(c.displacement_at_amplitude_m, ds, 1e-12 * ds);
        EXPECT_NEAR(c.frictional_work_j, W, 1e-12);
        EXPECT_NEAR(c.closure_error_m, 0.0, 1e-12);
    }
}

TEST(FemPartialSlip, RejectsEdgeRefinementAndQ2) {
    auto p = slip_problem(1, 8.0);
    p.edge_refinements = 1;
    EXPECT_THROW(tf::compute_patch_compliance(p, tf::PatchCommunicator::self), std::invalid_argument);
    p.edge_refinements = 0;
    p.degree = 2;
    EXPECT_THROW(tf::compute_patch_compliance(p, tf::PatchCommunicator::self), std::invalid_argument);
    auto l = slip_loading({0.5, 0.4}, 4);  // not increasing
    tf::PatchCompliance m;
    m.radius_m = 1.0;
    m.x_m = m.y_m = m.area_m2 = m.hertz_weight_m2 = {1.0};
    m.compliance_m_per_n = {1.0};
    EXPECT_THROW(tf::run_partial_slip(m, l, 1.0, 0.25), std::invalid_argument);
    l.amplitudes_over_mu_p = {1.0};  // gross slip
    EXPECT_THROW(tf::run_partial_slip(m, l, 1.0, 0.25), std::invalid_argument);
}

TEST(FemPartialSlip, CondensedNoSlipStiffnessIsTheDirectSolve) {
    // all nodes stick: 1ᵀC⁻¹1 of the condensed model is the tangential "mixed" solve of
    // solve_patch3d on the same mesh (u_x = δ on the patch, u_y, u_z free), to the CG tolerance
    const auto p = slip_problem(1, 8.0);
    const tf::PatchCompliance m = tf::compute_patch_compliance(p, tf::PatchCommunicator::self);
    const tf::PartialSlipResult r = tf::run_partial_slip(m, slip_loading({0.5}, 2), p.youngs_modulus_pa, p.poisson_ratio);
    const tf::Patch3dResult d = tf::solve_patch3d(p, tf::PatchCommunicator::self);
    EXPECT_EQ(m.n_dofs, d.n_dofs);
    EXPECT_NEAR(r.no_slip_stiffness_n_m / d.stiffness_n_m, 1.0, 1e-7);
}

TEST(FemPartialSlip, SmallMeshAgainstCattaneoMindlin) {
    const auto p = slip_problem(kSlipTestLevel, kSlipTestBlock);
    const tf::PatchCompliance m = tf::compute_patch_compliance(p, tf::PatchCommunicator::self);
    const tf::PartialSlipResult r = tf::run_partial_slip(m, slip_loading({0.2, 0.4, 0.6, 0.8, 0.95}, 8), p.youngs_modulus_pa, p.poisson_ratio);
    const double scale = r.no_slip_stiffness_n_m / r.closed_form_stiffness_n_m;
    EXPECT_GT(scale, 1.0);  // the finite block and Q1 are stiffer than the half-space
    EXPECT_LT(scale - 1.0, kSlipTestStiffness);
    EXPECT_NEAR(r.normal_force_over_p, 1.0, kSlipTestNormalForce);
    for (const auto& c : r.cycles) {
        EXPECT_NEAR(scale * c.displacement_at_amplitude_m / c.closed_form_displacement_m, 1.0, kSlipTestDisplacement) << c.amplitude_over_mu_p;
        EXPECT_NEAR((c.stick_radius_at_amplitude_m - c.closed_form_stick_radius_m) / p.radius_m, 0.0, kSlipTestStickRadius) << c.amplitude_over_mu_p;
        EXPECT_GT(c.loop_area_j, 0.0) << c.amplitude_over_mu_p;
        EXPECT_NEAR(c.loop_area_j / c.frictional_work_j, 1.0, kSlipTestWorkBalance) << c.amplitude_over_mu_p;
        if (c.amplitude_over_mu_p >= kSlipTestResolvedAmplitude) {
            EXPECT_NEAR(scale * c.loop_area_j / c.closed_form_dissipation_j, 1.0, kSlipTestDissipation) << c.amplitude_over_mu_p;
        }
    }
}

TEST(FemPatch3dMpi, PartialSlipSameAnswerOnAllRanksAndOnOneRank) {
    // the condensed model on the world communicator and on each rank alone: another partition and
    // node order, the same matrix to the CG tolerance, hence the same history
    const auto p = slip_problem(1, 8.0);
    const auto l = slip_loading({0.5, 0.9}, 6);
    const tf::PatchCompliance all = tf::compute_patch_compliance(p, tf::PatchCommunicator::world);
    const tf::PatchCompliance one = tf::compute_patch_compliance(p, tf::PatchCommunicator::self);
    EXPECT_EQ(all.n_ranks, tf::MpiSession::world_size());
    ASSERT_EQ(all.size(), one.size());
    const tf::PartialSlipResult ra = tf::run_partial_slip(all, l, p.youngs_modulus_pa, p.poisson_ratio);
    const tf::PartialSlipResult ro = tf::run_partial_slip(one, l, p.youngs_modulus_pa, p.poisson_ratio);
    EXPECT_NEAR(ra.no_slip_stiffness_n_m / ro.no_slip_stiffness_n_m, 1.0, 1e-8);
    ASSERT_EQ(ra.points.size(), ro.points.size());
    for (std::size_t i = 0; i < ra.points.size(); ++i) {
        EXPECT_NEAR(ra.points[i].displacement_m, ro.points[i].displacement_m, 1e-8 * std::abs(ro.cycles.back().displacement_at_amplitude_m));
        EXPECT_EQ(ra.points[i].stick_nodes, ro.points[i].stick_nodes);
    }
    for (std::size_t c = 0; c < ra.cycles.size(); ++c) EXPECT_NEAR(ra.cycles[c].loop_area_j / ro.cycles[c].loop_area_j, 1.0, 1e-7);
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
