// Tests of the elasto-plastic adhesive laws (tabor/laws/contact_laws.hpp): Thornton–Ning 1998 and
// EEPA (Thakur et al. 2014), as pure functions, in the force kernel, and with their history
// across neighbour-list rebuilds.
//
// Reference values come from the closed forms in the header's block comments (Thornton 1997 for
// the non-adhesive limit: a_y = πp_yR*/(2E*), F_y = π³p_y³R*²/(6E*²), R_p = 4E*a_p³/(3F_max);
// Thornton & Ning 1998 for R_p with adhesion and the pull-off 1.5πwR_p; Thakur et al. 2014 for
// δ_p = λ_p δ_max and the branch conditions), re-derived here where used.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "tabor/core/binary_io.hpp"
#include "tabor/dem/contact_force.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/scenarios/drivers.hpp"
#include "tabor/dem/simulation.hpp"

namespace tc = tabor::contact;
using namespace tabor;

namespace {

constexpr double pi = std::numbers::pi;

// PA6 sphere (data/pa6_sls_powder.toml: E = 3.4 GPa, ν = 0.35, d = 55 µm) on a rigid flat; w = 2Γ
// of the data file (4 mJ/m²); p_y = 100 MPa, an illustrative limiting pressure (≈ 1.5–2 × the
// tensile yield strength of PA6), not calibrated.
const double E = tc::effective_modulus(3.4e9, 0.35, INFINITY, 0.0);
const double R = 27.5e-6;
const double w = 4e-3;
const double py = 1e8;

double rel(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

}  // namespace

TEST(ThorntonNing, YieldPointNonAdhesiveIsThornton1997) {
    const tc::ThorntonNingYield y = tc::thornton_ning_yield(0.0, E, R, py);
    const double ay = pi * py * R / (2.0 * E);
    EXPECT_LT(rel(y.contact_radius_m, ay), 1e-15);
    EXPECT_LT(rel(y.overlap_m, ay * ay / R), 1e-14);
    EXPECT_LT(rel(y.force_n, std::pow(pi, 3) * py * py * py * R * R / (6.0 * E * E)), 1e-14);  // [T97]
    // the Hertz maximum pressure 3F/(2πa²) equals p_y there
    EXPECT_LT(rel(3.0 * y.force_n / (2.0 * pi * y.contact_radius_m * y.contact_radius_m), py), 1e-14);
}

TEST(ThorntonNing, ContinuousAtTheYieldPoint) {
    for (double ww : {0.0, w}) {
        const tc::ThorntonNingYield y = tc::thornton_ning_yield(ww, E, R, py);
        ASSERT_GT(y.overlap_m, 0.0);
        const double h = 1e-9 * y.overlap_m;
        const tc::ThorntonNingPoint lo = tc::thornton_ning_loading(y.overlap_m - h, ww, E, R, py);
        const tc::ThorntonNingPoint hi = tc::thornton_ning_loading(y.overlap_m + h, ww, E, R, py);
        const double fscale = y.force_n + tc::jkr_pull_off_force(ww, R);
        // |ΔF| ≤ (slope) · 2h with the larger (elastic) slope 2E*a_y
        EXPECT_LT(std::fabs(hi.force_n - lo.force_n), 2.0 * E * y.contact_radius_m * 2.0 * h * 1.01) << "w = " << ww;
        EXPECT_LT(std::fabs(hi.contact_radius_m - lo.contact_radius_m), 1e-8 * y.contact_radius_m);
        EXPECT_GT(fscale, 0.0);
        // plastic slope π p_y R* above yield [T97]
        const tc::ThorntonNingPoint hi2 = tc::thornton_ning_loading(y.overlap_m + 1001.0 * h, ww, E, R, py);
        EXPECT_LT(rel((hi2.force_n - hi.force_n) / (1000.0 * h), pi * py * R), 1e-6);
    }
}

TEST(ThorntonNing, BelowYieldItIsHystereticJkr) {
    const double dy = tc::thornton_ning_yield(w, E, R, py).overlap_m;
    const double dmax = 0.7 * dy;
    const tc::ThorntonNingUnloading u = tc::thornton_ning_unloading(dmax, w, E, R, py);
    EXPECT_EQ(u.plastic_radius_m, R);
    EXPECT_EQ(u.plastic_overlap_m, 0.0);
    EXPECT_DOUBLE_EQ(u.separation_overlap_m, tc::jkr_critical_overlap(w, E, R));
    for (double d : {-0.9 * std::fabs(u.separation_overlap_m), 0.0, 0.3 * dmax, dmax}) {
        const tc::ThorntonNingPoint p = tc::thornton_ning_force(d, dmax, w, E, R, py);
        ASSERT_TRUE(p.in_contact);
        EXPECT_LT(std::fabs(p.force_n - tc::jkr_force(tc::jkr_contact_radius(d, w, E, R), w, E, R)), 1e-12 * tc::jkr_pull_off_force(w, R));
    }
}

TEST(ThorntonNing, UnloadingStartsAtTheMaximumLoadAndPullOffGrows) {
    const double dy = tc::thornton_ning_yield(w, E, R, py).overlap_m;
    double last_rp = R, last_dp = 0.0;
    for (double k : {1.0, 1.5, 3.0, 10.0, 30.0}) {
        const double dmax = k * dy;
        const tc::ThorntonNingUnloading u = tc::thornton_ning_unloading(dmax, w, E, R, py);
        const tc::ThorntonNingPoint at = tc::thornton_ning_force(dmax, dmax, w, E, R, py);  // loading
        EXPECT_LT(rel(at.force_n, u.max_force_n), 1e-13);
        // continuity loading → unloading: just below δ_max on the unloading curve
        const double h = 1e-8 * dmax;
        const tc::ThorntonNingPoint un = tc::thornton_ning_force(dmax - h, dmax, w, E, R, py);
        ASSERT_TRUE(un.in_contact);
        EXPECT_LT(std::fabs(un.force_n - u.max_force_n), 2.0 * E * u.contact_radius_at_max_m * h * 1.01 + 1e-12 * u.max_force_n) << k;
        // the unloading curve is the JKR curve of R_p through (a_p, F_max) [TN98]
        EXPECT_LT(rel(4.0 * E * std::pow(u.contact_radius_at_max_m, 3) / (3.0 * u.plastic_radius_m) -
                          std::sqrt(8.0 * pi * w * E * std::pow(u.contact_radius_at_max_m, 3)),
                      u.max_force_n),
                  1e-12);
        EXPECT_GE(u.plastic_radius_m, last_rp);
        EXPECT_GE(u.plastic_overlap_m, last_dp);
        EXPECT_LT(rel(u.pull_off_force_n, 1.5 * pi * w * u.plastic_radius_m), 1e-15);
        last_rp = u.plastic_radius_m;
        last_dp = u.plastic_overlap_m;
        // the contact breaks at δ_sep = δ_p + δ_c(R_p), with F = −(5/9)(3/2)πwR_p just before
        const double ds = u.separation_overlap_m;
        const double dc_p = tc::jkr_critical_overlap(w, E, u.plastic_radius_m);
        const tc::ThorntonNingPoint before = tc::thornton_ning_force(ds + 1e-10 * std::fabs(dc_p), dmax, w, E, R, py);
        ASSERT_TRUE(before.in_contact);
        EXPECT_LT(rel(before.force_n, -5.0 / 9.0 * u.pull_off_force_n), 1e-3);
        EXPECT_FALSE(tc::thornton_ning_force(ds - 1e-6 * std::fabs(dc_p), dmax, w, E, R, py).in_contact);
        // the interaction range covers it
        const double rb = tc::thornton_ning_plastic_radius_bound(w, E, R, py);
        EXPECT_GE(-tc::jkr_critical_overlap(w, E, rb), -ds);
    }
    EXPECT_GT(last_rp, 2.0 * R) << "at 30 δ_y the plastic radius must have grown substantially";
}

TEST(ThorntonNing, NonAdhesiveLimitIsThornton1997) {
    const tc::ThorntonNingYield y = tc::thornton_ning_yield(0.0, E, R, py);
    const double dmax = 8.0 * y.overlap_m;
    const tc::ThorntonNingUnloading u = tc::thornton_ning_unloading(dmax, 0.0, E, R, py);
    const double ap = std::sqrt(R * dmax);  // T97: a² = R*δ on the plastic branch (w = 0)
    const double fmax = y.force_n + pi * py * R * (dmax - y.overlap_m);
    EXPECT_LT(rel(u.contact_radius_at_max_m, ap), 1e-14);
    EXPECT_LT(rel(u.max_force_n, fmax), 1e-14);
    EXPECT_LT(rel(u.plastic_radius_m, 4.0 * E * ap * ap * ap / (3.0 * fmax)), 1e-14);
    EXPECT_LT(rel(u.plastic_overlap_m, dmax - ap * ap / u.plastic_radius_m), 1e-12);
    EXPECT_EQ(u.separation_overlap_m, u.plastic_overlap_m);
    EXPECT_EQ(u.pull_off_force_n, 0.0);
    // Hertz unloading with R_p: F = (4/3)E*√R_p (δ − δ_p)^{3/2}
    const double d = 0.5 * (dmax + u.plastic_overlap_m);
    const tc::ThorntonNingPoint p = tc::thornton_ning_force(d, dmax, 0.0, E, R, py);
    EXPECT_LT(rel(p.force_n, 4.0 / 3.0 * E * std::sqrt(u.plastic_radius_m) * std::pow(d - u.plastic_overlap_m, 1.5)), 1e-12);
    EXPECT_FALSE(tc::thornton_ning_force(0.99 * u.plastic_overlap_m, dmax, 0.0, E, R, py).in_contact);
}

TEST(ThorntonNing, SmallSpheresYieldAtFirstTouchContinuously) {
    // a_y ∝ R*, a_touch ∝ R*^{2/3}: at R* = 50 nm the first touch is already beyond a_y
    const double r = 50e-9;
    ASSERT_LT(pi * py * r / (2.0 * E), tc::jkr_first_touch_contact_radius(w, E, r));
    const tc::ThorntonNingYield y = tc::thornton_ning_yield(w, E, r, py);
    EXPECT_DOUBLE_EQ(y.contact_radius_m, tc::jkr_first_touch_contact_radius(w, E, r));
    EXPECT_NEAR(y.overlap_m, 0.0, 1e-12 * r);
    const tc::ThorntonNingPoint p0 = tc::thornton_ning_loading(0.0, w, E, r, py);
    EXPECT_LT(rel(p0.force_n, -8.0 / 9.0 * tc::jkr_pull_off_force(w, r)), 1e-9);
}

// Softening the modulus (the quick presets' E/s) keeps the Thornton–Ning law the same function of
// force when p_y is scaled by s^(-2/3), with overlaps stretched by s^(2/3):
//   F_soft(δ; E*/s, p_y s^(-2/3)) = F(δ s^(-2/3); E*, p_y).
// Derivation (block comment of contact_laws.hpp): a_y = πp_yR*/(2E*) grows by s^(1/3), so E*a_y³ and
// √(8πwE*a_y³), hence F_y, are unchanged, and δ_y = a_y²/R* − √(2πwa_y/E*) grows by s^(2/3); on the
// plastic branch πp_yR*(δ − δ_y) is unchanged; a_p grows by s^(1/3), so R_p = 4E*a_p³/(3(F_max +
// √(8πwE*a_p³))) and the pull-off 1.5πwR_p are unchanged. Scaling p_y with E* instead (p_y/E* fixed,
// as the uniaxial quick presets do) lowers F_y by s (w = 0; more with adhesion, whose term falls by √s
// only): the softened bed yields at loads s times smaller.
TEST(ThorntonNing, SoftenedModulusMapsWithYieldPressureScaledByTwoThirdsPower) {
    for (const double s : {10.0, 100.0}) {
        const double Es = E / s, pys = py * std::pow(s, -2.0 / 3.0), stretch = std::pow(s, 2.0 / 3.0);
        const tc::ThorntonNingYield y = tc::thornton_ning_yield(w, E, R, py), ys = tc::thornton_ning_yield(w, Es, R, pys);
        EXPECT_LT(rel(ys.force_n, y.force_n), 1e-12) << s;
        EXPECT_LT(rel(ys.overlap_m, y.overlap_m * stretch), 1e-12) << s;
        // p_y/E* fixed: a_y unchanged, F_y = 4E*a_y³/(3R*) (w = 0) falls by s
        EXPECT_LT(rel(tc::thornton_ning_yield(0.0, Es, R, py / s).force_n, tc::thornton_ning_yield(0.0, E, R, py).force_n / s), 1e-12);
        for (const double dmax_over_dy : {0.5, 3.0, 30.0}) {
            const double dmax = dmax_over_dy * y.overlap_m;
            const tc::ThorntonNingUnloading u = tc::thornton_ning_unloading(dmax, w, E, R, py);
            const tc::ThorntonNingUnloading us = tc::thornton_ning_unloading(dmax * stretch, w, Es, R, pys);
            EXPECT_LT(rel(us.max_force_n, u.max_force_n), 1e-10) << s << " " << dmax_over_dy;
            EXPECT_LT(rel(us.plastic_radius_m, u.plastic_radius_m), 1e-10) << s << " " << dmax_over_dy;
            EXPECT_LT(rel(us.pull_off_force_n, u.pull_off_force_n), 1e-10) << s << " " << dmax_over_dy;
            EXPECT_LT(rel(us.separation_overlap_m, u.separation_overlap_m * stretch), 1e-10) << s << " " << dmax_over_dy;
            for (const double f : {1.0, 0.7, 0.2, -0.1}) {  // along the unloading curve, into tension
                const double d = u.plastic_overlap_m + f * (dmax - u.plastic_overlap_m);
                const tc::ThorntonNingPoint p = tc::thornton_ning_force(d, dmax, w, E, R, py);
                const tc::ThorntonNingPoint ps = tc::thornton_ning_force(d * stretch, dmax * stretch, w, Es, R, pys);
                ASSERT_EQ(ps.in_contact, p.in_contact);
                if (p.in_contact) {
                    EXPECT_NEAR(ps.force_n, p.force_n, 1e-9 * u.max_force_n) << s << " " << dmax_over_dy << " " << f;
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// EEPA
// ---------------------------------------------------------------------------------------------

namespace {
tc::EepaParameters eepa_linear() {
    tc::EepaParameters p;
    p.k1 = 1e4;  // N/m (n = 1)
    p.plasticity_ratio = 0.6;
    p.exponent = 1.0;
    p.constant_pull_off_n = -1e-7;
    p.adhesion_stiffness = 2e3;  // N/m (χ = 1)
    p.adhesion_exponent = 1.0;
    return p;
}
}  // namespace

TEST(Eepa, BranchesAndTheirSwitchesLinear) {
    const tc::EepaParameters p = eepa_linear();
    const double k2 = p.k1 / (1.0 - p.plasticity_ratio);
    EXPECT_DOUBLE_EQ(tc::eepa_unloading_stiffness(p), k2);
    const double dmax = 1e-7;
    const double dp = tc::eepa_plastic_overlap(dmax, p);
    EXPECT_LT(rel(dp, p.plasticity_ratio * dmax), 1e-15);  // δ_p = δ_max(1 − k1/k2)^{1/n} = λ_p δ_max (n = 1)
    // loading
    EXPECT_DOUBLE_EQ(tc::eepa_force(0.5 * dmax, 0.5 * dmax, p), p.constant_pull_off_n + p.k1 * 0.5 * dmax);
    EXPECT_DOUBLE_EQ(tc::eepa_force(dmax, dmax, p), p.constant_pull_off_n + p.k1 * dmax);
    // unloading line, continuous at δ_max
    const double d1 = 0.8 * dmax;
    EXPECT_NEAR(tc::eepa_force(d1, dmax, p), p.constant_pull_off_n + k2 * (d1 - dp), 1e-20);
    EXPECT_NEAR(tc::eepa_force(dmax * (1 - 1e-12), dmax, p), tc::eepa_force(dmax, dmax, p), k2 * dmax * 2e-12);
    // the unloading line meets the adhesive branch at k2(δ − δ_p) = −k_adh δ: δ_min = k2δ_p/(k2 + k_adh)
    const double dmin = k2 * dp / (k2 + p.adhesion_stiffness);
    const double fmin = p.constant_pull_off_n - p.adhesion_stiffness * dmin;
    EXPECT_NEAR(tc::eepa_force(dmin * (1 + 1e-9), dmax, p), fmin, 1e-9 * k2 * dmin * 2);
    EXPECT_NEAR(tc::eepa_force(dmin * (1 - 1e-9), dmax, p), fmin, 1e-9 * k2 * dmin * 2);
    // the adhesive branch returns to f0 at δ → 0, and the contact acts for δ > 0 only
    EXPECT_NEAR(tc::eepa_force(1e-6 * dmin, dmax, p), p.constant_pull_off_n, p.adhesion_stiffness * 1e-6 * dmin * 1.01);
    EXPECT_EQ(tc::eepa_force(0.0, dmax, p), 0.0);
    EXPECT_EQ(tc::eepa_force(-1e-9, dmax, p), 0.0);
    // the adhesive force is largest at δ_min: the pull-off after this δ_max
    for (double d : {0.1 * dmin, 0.5 * dmin, 1.5 * dmin, 0.5 * (dp + dmax)}) EXPECT_GT(tc::eepa_force(d, dmax, p), fmin);
    // reloading below δ_max follows the unloading line (no new plastic overlap)
    EXPECT_DOUBLE_EQ(tc::eepa_force(0.9 * dmax, dmax, p), p.constant_pull_off_n + k2 * (0.9 * dmax - dp));
    // Coulomb load measured from the adhesive branch: k1δ + k_adh δ on loading, 0 on the adhesive branch
    EXPECT_NEAR(tc::eepa_coulomb_load(dmax, tc::eepa_force(dmax, dmax, p), p), (p.k1 + p.adhesion_stiffness) * dmax, 1e-20);
    EXPECT_EQ(tc::eepa_coulomb_load(0.5 * dmin, tc::eepa_force(0.5 * dmin, dmax, p), p), 0.0);
}

TEST(Eepa, NonLinearExponentPlasticOverlap) {
    tc::EepaParameters p = eepa_linear();
    p.exponent = 1.5;
    p.k1 = 2.7e7;
    const double dmax = 2e-7;
    const double dp = tc::eepa_plastic_overlap(dmax, p);
    EXPECT_LT(rel(dp, dmax * std::pow(p.plasticity_ratio, 1.0 / 1.5)), 1e-15);
    // at δ_p the unloading branch gives f0 exactly (the adhesive branch is below it there only if k_adh = 0)
    tc::EepaParameters q = p;
    q.adhesion_stiffness = 0.0;
    EXPECT_NEAR(tc::eepa_force(dp, dmax, q), q.constant_pull_off_n, 1e-12 * p.k1 * std::pow(dmax, 1.5));
    EXPECT_NEAR(tc::eepa_force(0.5 * dp, dmax, q), q.constant_pull_off_n, 1e-20);
}

// ---------------------------------------------------------------------------------------------
// In the force kernel and the engine
// ---------------------------------------------------------------------------------------------

TEST(PlasticKernel, ThorntonNingHistoryAndRange) {
    dem::PairCoefficients c;
    c.in.normal = dem::NormalModel::thornton_ning;
    c.in.work_of_adhesion_j_m2 = w;
    c.in.yield_pressure_pa = py;
    c.in.restitution = 1.0;
    c.in.sliding_friction = 0.0;
    c.e_star_pa = E;
    c.g_star_pa = 1e9;
    c.damping_beta = 0.0;
    dem::ContactInput q;
    q.normal = {0, 0, 1};
    q.r_star_m = R;
    q.m_star_kg = 1e-10;
    q.radius_i_m = R;
    q.radius_j_m = INFINITY;
    dem::ContactState h;
    const double dy = tc::thornton_ning_yield(w, E, R, py).overlap_m;
    q.overlap_m = -1e-10;  // approaching: no force before the first touch
    EXPECT_FALSE(dem::evaluate_contact(c, q, h, 1e-9).active);
    double running_max = 0.0;
    for (double d : {0.0, dy, 5.0 * dy, 2.0 * dy}) {
        q.overlap_m = d;
        running_max = std::max(running_max, d);
        const dem::ContactResult r = dem::evaluate_contact(c, q, h, 1e-9);
        ASSERT_TRUE(r.active);
        EXPECT_DOUBLE_EQ(r.normal_force_n, tc::thornton_ning_force(d, running_max, w, E, R, py).force_n);
    }
    EXPECT_DOUBLE_EQ(h.max_overlap_m, 5.0 * dy);
    EXPECT_EQ(h.touching, 1u);
    const tc::ThorntonNingUnloading u = tc::thornton_ning_unloading(5.0 * dy, w, E, R, py);
    q.overlap_m = u.separation_overlap_m * (u.separation_overlap_m < 0 ? 1.001 : 0.999) - 1e-15;
    EXPECT_FALSE(dem::evaluate_contact(c, q, h, 1e-9).active);
    EXPECT_GE(dem::interaction_range_m(c, R), -u.separation_overlap_m);
}

namespace {
/// Two PA6 spheres pressed together beyond yield and released, the pair drifting along z through
/// a periodic box (drift > 0 forces neighbour rebuilds every few steps).
std::unique_ptr<dem::Simulation> pressed_pair(const dem::Interaction& in, double start_overlap, double drift_m_s) {
    auto sim = std::make_unique<dem::Simulation>();
    dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0};
    const double r = 27.5e-6;
    sim->species.push_back({"p", pa6, dem::SizeDistribution::mono(2 * r)});
    sim->domain.lo = {-1e-3, -1e-3, 0.0};
    sim->domain.hi = {1e-3, 1e-3, 0.4e-3};
    sim->domain.periodic[2] = true;
    sim->table = dem::InteractionTable({pa6}, {});
    sim->table.set_pair(0, 0, in);
    sim->timestep_fraction = 0.2;
    sim->add_particle(0, r, {-r + 0.5 * start_overlap, 0, 0.2e-3}, {0, 0, drift_m_s});
    sim->add_particle(0, r, {r - 0.5 * start_overlap, 0, 0.2e-3}, {0, 0, drift_m_s});
    sim->initialize();
    return sim;
}

void expect_history_survives(const dem::Interaction& in, double start_overlap) {
    auto still = pressed_pair(in, start_overlap, 0.0);
    auto moving = pressed_pair(in, start_overlap, 20.0);
    const std::size_t builds0 = moving->neighbors.build_count();
    double max_diff = 0.0, min_overlap = INFINITY;
    for (int s = 0; s < 400; ++s) {
        ASSERT_FALSE(still->advance());
        ASSERT_FALSE(moving->advance());
        ASSERT_EQ(still->pair_contacts(), 1u) << "step " << s;
        ASSERT_EQ(moving->pair_contacts(), 1u) << "step " << s;
        // the largest overlap is the start (rounding of the positions aside); without the carry-over the
        // moving pair would restart from its current, smaller overlap at each rebuild
        ASSERT_NEAR(still->neighbor_list().history[0].max_overlap_m, start_overlap, 1e-9 * start_overlap);
        EXPECT_NEAR(moving->neighbor_list().history[0].max_overlap_m, start_overlap, 1e-9 * start_overlap) << "step " << s;
        const double ds = 2 * 27.5e-6 - tabor::norm(still->particles.x[1] - still->particles.x[0]);
        const double dm = 2 * 27.5e-6 - tabor::norm(moving->domain.min_image(moving->particles.x[1] - moving->particles.x[0]));
        min_overlap = std::min(min_overlap, ds);
        max_diff = std::max(max_diff, std::fabs(ds - dm));
    }
    EXPECT_GT(moving->neighbors.build_count() - builds0, 20u) << "the drift must force rebuilds";
    // the pair has unloaded well below its maximum overlap (a virgin contact would load again)
    ASSERT_LT(min_overlap, 0.9 * start_overlap);
    EXPECT_LT(max_diff, 1e-6 * start_overlap);
}
}  // namespace

TEST(PlasticHistory, ThorntonNingSurvivesNeighbourRebuilds) {
    dem::Interaction in;
    in.normal = dem::NormalModel::thornton_ning;
    in.work_of_adhesion_j_m2 = 0.5;  // with the damping below, keeps the pair together after unloading
    in.yield_pressure_pa = py;
    in.restitution = 0.02;
    in.sliding_friction = 0.0;
    const double es = tc::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35);
    const double dy = tc::thornton_ning_yield(0.5, es, 0.5 * 27.5e-6, py).overlap_m;
    expect_history_survives(in, 2.0 * dy);
}

TEST(PlasticHistory, EepaSurvivesNeighbourRebuilds) {
    dem::Interaction in;
    in.normal = dem::NormalModel::eepa;
    in.eepa = eepa_linear();
    in.eepa.adhesion_stiffness = 5e4;  // keeps the pair together after unloading
    in.restitution = 1.0;
    in.sliding_friction = 0.0;
    expect_history_survives(in, 2e-7);
}

// A checkpoint carries the plastic laws' parameters (checkpoint version 2) and their history: a
// state saved from a Thornton–Ning pair (EEPA on the wall entry, unused here but round-tripped)
// and loaded into a simulation set up with Hertz continues bitwise like the original.
TEST(PlasticHistory, CheckpointCarriesTheLawsAndTheirHistory) {
    dem::Interaction in;
    in.normal = dem::NormalModel::thornton_ning;
    in.work_of_adhesion_j_m2 = 0.5;
    in.yield_pressure_pa = py;
    in.restitution = 0.02;
    in.sliding_friction = 0.0;
    const double es = tc::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35);
    const double dy = tc::thornton_ning_yield(0.5, es, 0.5 * 27.5e-6, py).overlap_m;
    auto a = pressed_pair(in, 2.0 * dy, 0.0);
    for (int s = 0; s < 50; ++s) ASSERT_FALSE(a->advance());
    ASSERT_EQ(a->pair_contacts(), 1u);
    ASSERT_GT(a->neighbor_list().history[0].max_overlap_m, 0.0);
    tabor::BinaryWriter w;
    a->save_state(w);
    dem::Interaction hertz;
    hertz.restitution = 0.5;
    auto b = pressed_pair(hertz, 2.0 * dy, 0.0);
    tabor::BinaryReader r = tabor::BinaryReader::from_image(w.file_image("tabor-test", 1), "memory", "tabor-test", 1);
    b->load_state(r);
    const dem::Interaction& got = b->table.pair_interaction(0, 0);
    EXPECT_EQ(got.normal, dem::NormalModel::thornton_ning);
    EXPECT_EQ(got.yield_pressure_pa, py);
    EXPECT_EQ(b->neighbor_list().history[0].max_overlap_m, a->neighbor_list().history[0].max_overlap_m);
    for (int s = 0; s < 300; ++s) {
        ASSERT_FALSE(a->advance());
        ASSERT_FALSE(b->advance());
    }
    EXPECT_EQ(a->particles.x[0], b->particles.x[0]);
    EXPECT_EQ(a->particles.x[1], b->particles.x[1]);
    // EEPA parameters round-trip too
    dem::Interaction e;
    e.normal = dem::NormalModel::eepa;
    e.eepa = eepa_linear();
    e.eepa.exponent = 1.25;
    e.eepa.adhesion_exponent = 0.75;
    auto c = pressed_pair(e, 1e-7, 0.0);
    tabor::BinaryWriter w2;
    c->save_state(w2);
    auto d = pressed_pair(hertz, 1e-7, 0.0);
    tabor::BinaryReader r2 = tabor::BinaryReader::from_image(w2.file_image("tabor-test", 1), "memory", "tabor-test", 1);
    d->load_state(r2);
    const tc::EepaParameters& q = d->table.pair_interaction(0, 0).eepa;
    EXPECT_EQ(d->table.pair_interaction(0, 0).normal, dem::NormalModel::eepa);
    EXPECT_EQ(q.k1, e.eepa.k1);
    EXPECT_EQ(q.plasticity_ratio, e.eepa.plasticity_ratio);
    EXPECT_EQ(q.exponent, 1.25);
    EXPECT_EQ(q.constant_pull_off_n, e.eepa.constant_pull_off_n);
    EXPECT_EQ(q.adhesion_stiffness, e.eepa.adhesion_stiffness);
    EXPECT_EQ(q.adhesion_exponent, 0.75);
}

// The example inputs load and carry their law (their runs are reported in docs/studies/).
TEST(PlasticExamples, UniaxialQuickPresetsLoad) {
    const std::string dir = std::string(TABOR_SOURCE_DIR) + "/examples/uniaxial/";
    auto tn = scenarios::load(dir + "quick_thornton_ning.toml", {});
    EXPECT_EQ(tn->sim.table.pair_interaction(0, 0).normal, dem::NormalModel::thornton_ning);
    // the preset's p_y stands for 100 MPa at the real E = 3.4 GPa, scaled to its softened E as
    // p_y s^(-2/3) (its header; test SoftenedModulusMapsWithYieldPressureScaledByTwoThirdsPower);
    // the file writes 4 digits
    const double s_soft = 3.4e9 / 3.4e8;
    EXPECT_NEAR(tn->sim.table.pair_interaction(0, 0).yield_pressure_pa, py * std::pow(s_soft, -2.0 / 3.0), 1e-3 * py * std::pow(s_soft, -2.0 / 3.0));
    auto ee = scenarios::load(dir + "quick_eepa.toml", {});
    EXPECT_EQ(ee->sim.table.pair_interaction(0, 0).normal, dem::NormalModel::eepa);
    EXPECT_EQ(ee->sim.table.pair_interaction(0, 0).eepa.exponent, 1.5);
    EXPECT_EQ(ee->sim.table.pair_interaction(0, 0).work_of_adhesion_j_m2, 0.0);
}

// A Thornton–Ning contact that breaks while the bodies still overlap (δ_sep > 0) is remembered
// without force until the bodies touch again at δ_p or part (δ ≤ 0).
TEST(PlasticKernel, ThorntonNingBreakWhileOverlappingIsRemembered) {
    dem::PairCoefficients c;
    c.in.normal = dem::NormalModel::thornton_ning;
    c.in.work_of_adhesion_j_m2 = w;
    c.in.yield_pressure_pa = py;
    c.in.restitution = 1.0;
    c.in.sliding_friction = 0.5;
    c.e_star_pa = E;
    c.g_star_pa = 1e9;
    dem::ContactInput q;
    q.normal = {0, 0, 1};
    q.r_star_m = R;
    q.m_star_kg = 1e-10;
    q.radius_i_m = R;
    q.radius_j_m = INFINITY;
    q.v_rel_increment = {1e-3, 0, 0};  // loads the tangential spring
    dem::ContactState h;
    const double dmax = 10.0 * tc::thornton_ning_yield(w, E, R, py).overlap_m;
    for (double d : {0.0, 0.5 * dmax, dmax}) {
        q.overlap_m = d;
        ASSERT_TRUE(dem::evaluate_contact(c, q, h, 1e-9).active);
    }
    const tc::ThorntonNingUnloading u = tc::thornton_ning_unloading(dmax, w, E, R, py);
    ASSERT_GT(u.separation_overlap_m, 0.0) << "the test needs a break while overlapping";
    q.overlap_m = 0.99 * u.separation_overlap_m;  // breaks
    EXPECT_FALSE(dem::evaluate_contact(c, q, h, 1e-9).active);
    EXPECT_EQ(h.remembered, 1u);
    EXPECT_EQ(h.touching, 0u);
    EXPECT_DOUBLE_EQ(h.max_overlap_m, dmax);
    EXPECT_EQ(h.tangential_displacement_m, (tabor::Vec3{}));
    q.overlap_m = 0.999 * u.plastic_overlap_m;  // back towards δ_p, below it: still no force
    EXPECT_FALSE(dem::evaluate_contact(c, q, h, 1e-9).active);
    EXPECT_EQ(h.remembered, 1u);
    q.overlap_m = u.plastic_overlap_m * (1.0 + 1e-12);  // touches again: the first touch of the R_p curve
    const dem::ContactResult r = dem::evaluate_contact(c, q, h, 1e-9);
    ASSERT_TRUE(r.active);
    EXPECT_LT(rel(r.normal_force_n, -8.0 / 9.0 * u.pull_off_force_n), 1e-4);
    EXPECT_EQ(h.remembered, 0u);
    EXPECT_EQ(h.touching, 1u);
    q.overlap_m = 0.5 * u.separation_overlap_m;  // breaks again, then parts
    EXPECT_FALSE(dem::evaluate_contact(c, q, h, 1e-9).active);
    EXPECT_EQ(h.remembered, 1u);
    q.overlap_m = -1e-12;
    EXPECT_FALSE(dem::evaluate_contact(c, q, h, 1e-9).active);
    EXPECT_EQ(h.remembered, 0u);  // the caller drops it
}

// Through the engine: a non-adhesive Thornton–Ning sphere rebounding from a plane separates at
// δ_p > 0 and must fly off at Thornton's (1997) e(v) without a second kick from a virgin contact
// formed at δ in (0, δ_p) (what happened before records were remembered).
TEST(PlasticHistory, NonAdhesiveReboundHasNoSecondKick) {
    auto sim = std::make_unique<dem::Simulation>();
    dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0}, rigid{"rigid", INFINITY, 0.0, 0.0};
    sim->species.push_back({"a", pa6, dem::SizeDistribution::mono(2 * R)});
    sim->domain.lo = {-1e-3, -1e-3, -1e-3};
    sim->domain.hi = {1e-3, 1e-3, 1e-3};
    sim->geometries.push_back(std::make_unique<dem::Plane>(tabor::Vec3{0, 0, 0}, tabor::Vec3{0, 0, 1}, "wall", 0));
    dem::Interaction in;
    in.normal = dem::NormalModel::thornton_ning;
    in.yield_pressure_pa = py;
    in.restitution = 1.0;
    in.sliding_friction = 0.0;
    in.rolling_friction = 0.0;
    sim->table = dem::InteractionTable({pa6}, {rigid});
    sim->table.set_pair(0, 0, in);
    sim->table.set_wall(0, 0, in);
    sim->timestep_fraction = 0.1;
    // v_y from ½m v_y² = (8/15)E*√R* δ_y^{5/2} (Hertz work to yield); impact at 5 v_y
    const double m = 4.0 / 3.0 * pi * R * R * R * 1140.0;
    const double dy = tc::thornton_ning_yield(0.0, E, R, py).overlap_m;
    const double vy = std::sqrt(2.0 * (8.0 / 15.0) * E * std::sqrt(R) * std::pow(dy, 2.5) / m);
    sim->add_particle(0, R, {0, 0, R + 1e-9}, {0, 0, -5.0 * vy});
    sim->initialize();
    bool was = false;
    int separations = 0;
    for (int s = 0; s < 20000 && sim->particles.x[0].z < R + 2e-6; ++s) {
        ASSERT_FALSE(sim->advance());
        const bool now = sim->wall_contact_count() > 0;
        if (was && !now) ++separations;
        was = now;
    }
    EXPECT_EQ(separations, 1);
    // Thornton (1997): e = (6√3/5)^{1/2}[1 − y²/6]^{1/2}{y/(y + 2√(6/5 − y²/5))}^{1/4}, y = v_y/v_i = 0.2
    const double y = 0.2;
    const double e97 = std::sqrt(6.0 * std::sqrt(3.0) / 5.0) * std::sqrt(1.0 - y * y / 6.0) *
                       std::pow(y / (y + 2.0 * std::sqrt(6.0 / 5.0 - y * y / 5.0)), 0.25);
    EXPECT_LT(rel(sim->particles.v[0].z / (5.0 * vy), e97), 0.01);
}
