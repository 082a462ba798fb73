// Tests of the references for the elasto-plastic laws (tabor/verification/plastic.hpp): the closed
// forms against independent results (Thornton 1997's printed e(v); the JKR cycle energy 7.09
// (w⁵R*⁴/E*²)^{1/3} of analytic.hpp below yield; elementary limits of EEPA), and the CVODE impact
// ODE with history against the closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/analytic.hpp"
#include "tabor/verification/plastic.hpp"

using namespace tabor;
using namespace tabor::verification;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// PA6 sphere on a rigid flat (data/pa6_sls_powder.toml), w = 4 mJ/m², p_y = 100 MPa (illustrative)
const double kR = 27.5e-6, kRho = 1140.0, kE = 3.4e9, kNu = 0.35, kW = 4e-3, kPy = 1e8;
ContactPair pair() { return make_pair(sphere(kR, kRho), kE, kNu, wall(), kInf, 0.0); }
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

dem::Interaction tn(double w) {
    dem::Interaction in;
    in.normal = dem::NormalModel::thornton_ning;
    in.work_of_adhesion_j_m2 = w;
    in.yield_pressure_pa = kPy;
    in.restitution = 1.0;
    return in;
}
dem::Interaction eepa(const contact::EepaParameters& p) {
    dem::Interaction in;
    in.normal = dem::NormalModel::eepa;
    in.eepa = p;
    in.restitution = 1.0;
    return in;
}
contact::EepaParameters eepa_hertzian() {
    contact::EepaParameters p;
    p.k1 = 4.0 / 3.0 * pair().e_star * std::sqrt(pair().r_star);
    p.plasticity_ratio = 0.5;
    p.exponent = 1.5;
    p.constant_pull_off_n = -1e-7;
    p.adhesion_stiffness = 2e3;
    p.adhesion_exponent = 1.0;
    return p;
}
}  // namespace

TEST(ThorntonNingReference, EnergyIntegralsReproduceThornton1997) {
    const ContactPair p = pair();
    const double vy = thornton_ning_cycle(0.0, p.e_star, p.r_star, kPy, 0.0, p.m_star).yield_velocity;
    // v_y = 1.56 (p_y⁵/(E*⁴ρ))^{1/2} [T97] for a sphere on a rigid wall (1.56 is rounded: 3e-4)
    EXPECT_LT(rel(vy, 1.56 * std::sqrt(std::pow(kPy, 5) / (std::pow(p.e_star, 4) * kRho))), 1e-3);
    for (double x : {1.01, 1.5, 3.0, 10.0, 100.0}) {
        const TnImpactReference r = thornton_ning_impact(0.0, p.e_star, p.r_star, p.m_star, kPy, x * vy);
        EXPECT_LT(rel(r.restitution, thornton_1997_restitution(x)), 1e-12) << x;
    }
}

TEST(ThorntonNingReference, BelowYieldTheCycleIsTheJkrHysteresis) {
    const ContactPair p = pair();
    const double dy = thornton_ning_cycle(kW, p.e_star, p.r_star, kPy, 0.0, p.m_star).yield_overlap;
    for (double k : {0.1, 0.5, 0.99}) {
        const TnCycleReference c = thornton_ning_cycle(kW, p.e_star, p.r_star, kPy, k * dy, p.m_star);
        EXPECT_LT(rel(c.dissipated_energy, jkr_cycle_energy(kW, p.e_star, p.r_star)), 1e-9) << k;
        EXPECT_DOUBLE_EQ(c.plastic_radius, p.r_star);
        EXPECT_LT(rel(c.pull_off_force, jkr_special_points(kW, p.e_star, p.r_star).pull_off_force), 1e-14);
        EXPECT_LT(rel(c.separation_overlap, jkr_special_points(kW, p.e_star, p.r_star).critical_overlap), 1e-9);
    }
    // above yield the cycle dissipates more and the pull-off grows
    const TnCycleReference c = thornton_ning_cycle(kW, p.e_star, p.r_star, kPy, 5.0 * dy, p.m_star);
    EXPECT_GT(c.dissipated_energy, 10.0 * jkr_cycle_energy(kW, p.e_star, p.r_star));
    EXPECT_GT(c.pull_off_force, jkr_special_points(kW, p.e_star, p.r_star).pull_off_force);
}

TEST(EepaReference, ElementaryLimits) {
    contact::EepaParameters p;
    p.k1 = 1e4;
    p.exponent = 1.0;
    // elastic: λ_p = 0, no adhesion → no dissipation, e = 1
    EXPECT_NEAR(eepa_cycle(p, 1e-7).dissipated_energy, 0.0, 1e-15 * eepa_cycle(p, 1e-7).loading_work);
    // n = 1 without adhesion: loading ½k1δ², unloading ½k2(δ − λ_pδ)² = (1 − λ_p)·½k1δ²  ⇒  e = √(1 − λ_p)
    p.plasticity_ratio = 0.6;
    for (double v : {0.1, 1.0, 10.0}) EXPECT_LT(rel(eepa_impact(p, 1e-10, v).restitution, std::sqrt(1.0 - 0.6)), 1e-12);
    // linear adhesive branch: the pull-off after δ_max is k_adh k2 λ_p δ_max/(k2 + k_adh) − f0
    p.constant_pull_off_n = -1e-7;
    p.adhesion_stiffness = 2e3;
    const double k2 = 1e4 / 0.4;
    EXPECT_LT(rel(eepa_cycle(p, 1e-7).pull_off_force, 1e-7 + 2e3 * k2 * 0.6e-7 / (k2 + 2e3)), 1e-12);
    // the bisection path (χ ≠ 1) agrees with the closed form when χ → 1 from either side
    contact::EepaParameters q = p;
    q.adhesion_exponent = 1.0 + 1e-9;
    EXPECT_LT(rel(eepa_cycle(q, 1e-7).pull_off_force, eepa_cycle(p, 1e-7).pull_off_force), 1e-6);
}

TEST(PlasticOde, MatchesTheClosedForms) {
    const ContactPair p = pair();
    const double vy0 = thornton_ning_cycle(0.0, p.e_star, p.r_star, kPy, 0.0, p.m_star).yield_velocity;
    const double vyw = thornton_ning_cycle(kW, p.e_star, p.r_star, kPy, 0.0, p.m_star).yield_velocity;
    struct Case { dem::Interaction law; double v; double e_ref; double dmax_ref; };
    const TnImpactReference t0 = thornton_ning_impact(0.0, p.e_star, p.r_star, p.m_star, kPy, 5.0 * vy0);
    const TnImpactReference tw = thornton_ning_impact(kW, p.e_star, p.r_star, p.m_star, kPy, 3.0 * vyw);
    const EepaImpactReference ee = eepa_impact(eepa_hertzian(), p.m_star, 0.5);
    for (const Case& c : {Case{tn(0.0), 5.0 * vy0, t0.restitution, t0.cycle.max_overlap}, Case{tn(kW), 3.0 * vyw, tw.restitution, tw.cycle.max_overlap},
                          Case{eepa(eepa_hertzian()), 0.5, ee.restitution, ee.max_overlap}}) {
        const NormalImpactResult r = plastic_normal_impact(p, c.law, c.v);
        ASSERT_TRUE(r.separated);
        EXPECT_LT(rel(r.restitution, c.e_ref), 1e-8);
        EXPECT_LT(rel(r.peak_overlap, c.dmax_ref), 1e-8);
        EXPECT_LT(r.max_energy_error, 1e-9);
    }
}

TEST(PlasticOde, CapturedWhereTheClosedFormSaysSo) {
    const ContactPair p = pair();
    const contact::EepaParameters q = eepa_hertzian();
    int captured = 0;
    for (double v : {0.002, 0.01, 0.05, 0.5}) {
        const EepaImpactReference cf = eepa_impact(q, p.m_star, v);
        const NormalImpactResult r = plastic_normal_impact(p, eepa(q), v);
        EXPECT_EQ(r.captured, cf.captured) << v;
        captured += cf.captured;
    }
    EXPECT_GE(captured, 1) << "the speeds must include a capture for the test to mean anything";
    EXPECT_THROW(plastic_normal_impact(p, [] { dem::Interaction in = tn(kW); in.restitution = 0.5; return in; }(), 1.0), std::invalid_argument);
}
