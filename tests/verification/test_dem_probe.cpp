// The DEM probe (single contacts through the real engine) against closed forms: the quantities
// the verification harness later compares with the ODE references.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "tabor/laws/contact_laws.hpp"
#include "tabor/verification/benchmarks.hpp"
#include "tabor/verification/dem_probe.hpp"
#include "tabor/verification/single_contact_ode.hpp"

using namespace tabor;

namespace {
const dem::Material kPa6{"pa6", 3.4e9, 0.35, 1140.0};
const dem::Material kRigid{"rigid", INFINITY, 0.0, 0.0};

/// A PA6 sphere (R = 27.5 µm, w = 4e-3 J/m², undamped, frictionless) pulled off a rigid flat under
/// displacement control to 4|δ_c| and back, at 1e-3 |δ_c| per step (quasi-static), through the engine.
struct PullOff {
    verification::PullOffOutcome out;
    double fc, dc, cycle_energy;  ///< 1.5πwR*, δ_c, 7.09 (w⁵R*⁴/E*²)^{1/3}
};
PullOff pa6_wall_pull_off(dem::NormalModel law_kind) {
    verification::ProbeBodies b{kPa6, kRigid, 27.5e-6, INFINITY};
    dem::Interaction law;
    law.normal = law_kind;
    law.work_of_adhesion_j_m2 = 4e-3;
    law.restitution = 1.0;
    law.sliding_friction = 0.0;
    law.rolling_friction = 0.0;
    const double es = contact::effective_modulus(3.4e9, 0.35, INFINITY, 0.0);
    PullOff p;
    p.dc = contact::jkr_critical_overlap(4e-3, es, 27.5e-6);
    p.fc = contact::jkr_pull_off_force(4e-3, 27.5e-6);
    p.cycle_energy = contact::jkr_hysteresis_energy(4e-3, es, 27.5e-6);
    const double dt_probe = 0.1 * contact::rayleigh_time_step(27.5e-6, 1140.0, 3.4e9, 0.35);
    p.out = verification::dem_pull_off(b, law, 4.0 * std::abs(p.dc), 1e-3 * std::abs(p.dc) / dt_probe, 0.1);
    return p;
}
}  // namespace

// Displacement-controlled JKR cycle, sphere against a rigid flat (R* = R, E* = E/(1 − ν²)): the
// pull-off is 1.5πwR* (Johnson et al. 1971) and the energy lost per cycle 7.09 (w⁵R*⁴/E*²)^{1/3}
// (Thornton & Ning 1998; the constant π^{5/3}(6·2^{2/3}+1)/10 = 7.0922 is derived in contact_laws.cpp).
// The pull-off point lies on the stable branch at δ < 0, so displacement control passes through it.
TEST(DemProbe, JkrHystereticPullOffAndCycleEnergy) {
    const PullOff p = pa6_wall_pull_off(dem::NormalModel::jkr_hysteretic);
    EXPECT_NEAR(p.out.pull_off_force_n / p.fc, 1.0, 1e-3);
    EXPECT_NEAR(p.out.separation_overlap_m / p.dc, 1.0, 2e-3);
    EXPECT_NEAR(p.out.dissipated_energy_j / p.cycle_energy, 1.0, 5e-3);
}

// EDEM's V1 law has no hysteresis: the same curve on approach and withdrawal, so the cycle
// dissipates nothing (to the quadrature error), while the pull-off is still 1.5πwR*.
TEST(DemProbe, JkrEdemV1NoHysteresis) {
    const PullOff p = pa6_wall_pull_off(dem::NormalModel::jkr_edem_v1);
    EXPECT_NEAR(p.out.pull_off_force_n / p.fc, 1.0, 1e-3);
    EXPECT_LT(std::abs(p.out.dissipated_energy_j), 1e-3 * p.cycle_energy);
}

// Elastic Hertz impact of two PA6 spheres through the probe: rebound with e = 1 (0.1 %), and the
// Hertz peak overlap (Johnson 1985) within 1 %.
TEST(DemProbe, HertzPairImpact) {
    verification::ImpactCase c;
    c.bodies = {kPa6, kPa6, 27.5e-6, 27.5e-6};
    c.law.normal = dem::NormalModel::hertz;
    c.law.restitution = 1.0;
    c.law.sliding_friction = 0.0;
    c.law.rolling_friction = 0.0;
    c.normal_speed_m_s = 1.0;
    c.timestep_fraction = 0.05;
    const auto out = verification::dem_impact(c);
    ASSERT_TRUE(out.separated);
    EXPECT_NEAR(out.normal_restitution, 1.0, 1e-3);
    const double es = contact::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35), rs = 13.75e-6;
    const double m = 1140.0 * 4.0 / 3.0 * M_PI * std::pow(27.5e-6, 3), ms = 0.5 * m;
    const double alpha = std::pow(15.0 * ms / (16.0 * es * std::sqrt(rs)), 0.4);
    EXPECT_NEAR(out.peak_overlap_m / alpha, 1.0, 1e-2);
    EXPECT_NEAR(out.dissipated_energy_j, 0.0, 1e-4 * 0.5 * ms);
}

// The oblique CVODE reference models the Δt → 0 limit of the DEM's slip rule (the spring alone
// carries the cap), including gross slip from a damped first touch and cap-limited stick after
// v_t reverses (single_contact_ode.hpp). Check it: at 0.1 % of the Rayleigh step the DEM lies within
// 0.2 % of μ(1+e)v_n of it (at 20 % the errors are 1–1.3 %), while the reference with the LAMMPS-type
// rule (spring + damper carry the cap) is 1.1 % and 3 % away — more than 0.5 % is required, so the
// check tells the two rules apart.
namespace {
struct ObliquePoint {
    int test;
    const char* material;
    std::size_t impact;
};
void expect_dem_converges_to_reference(const ObliquePoint& pt, bool expect_resets) {
    using namespace verification;
    std::optional<BenchmarkCase> bc;
    for (const BenchmarkCase& c : chung_ooi_cases())
        if (c.chung_ooi_test == pt.test && c.material_i.name == pt.material) bc = c;
    ASSERT_TRUE(bc.has_value());
    const ContactPair pair = benchmark_pair(*bc);
    const ObliqueInitial& imp = bc->impacts.at(pt.impact);
    const ObliqueImpactResult ref = oblique_impact(pair, bc->model, imp);
    ObliqueSpec lammps = bc->model;
    lammps.slip_rule = SlipRule::spring_and_damper_carry_cap;
    const ObliqueImpactResult other = oblique_impact(pair, lammps, imp);
    ASSERT_TRUE(ref.separated);
    EXPECT_TRUE(ref.singular_start);  // a damped first touch in gross slip
    if (expect_resets) {
        EXPECT_GT(ref.spring_resets, 0);
    }

    ImpactCase c;
    c.bodies = {{"i", bc->material_i.E, bc->material_i.nu, bc->material_i.rho},
                {"j", bc->material_j.E, bc->material_j.nu, bc->material_j.rho},
                bc->radius_i,
                bc->j_is_wall ? INFINITY : bc->radius_j};
    c.law.normal = bc->model.normal.law;
    c.law.restitution = bc->model.normal.restitution;
    c.law.sliding_friction = bc->model.friction;
    c.law.rolling_friction = 0.0;
    c.normal_speed_m_s = imp.normal_speed;
    c.tangential_speed_m_s = imp.tangential_velocity;
    c.spin_a_rad_s = {0, imp.omega_i, 0};
    c.spin_b_rad_s = {0, imp.omega_j, 0};
    c.timestep_fraction = 0.001;
    const ImpactOutcome d = dem_impact(c);
    const double scale = bc->model.friction * (1.0 + bc->model.normal.restitution) * imp.normal_speed;
    EXPECT_LT(std::abs(d.centre_tangential_velocity_after_m_s - ref.vt_out) / scale, 2e-3);
    EXPECT_LT(std::abs(d.spin_a_after_rad_s - ref.omega_i_out) * bc->radius_i / scale, 2e-3);
    EXPECT_GT(std::abs(d.spin_a_after_rad_s - other.omega_i_out) * bc->radius_i / scale, 5e-3);
}
}  // namespace

TEST(DemProbe, ObliqueDemConvergesToTheSpringCarriesCapReference) {
    // Chung & Ooi test 4 (alumina, 10° incidence): gross slip → stick → gross slip
    expect_dem_converges_to_reference({4, "alumina", 1}, false);
    // Chung & Ooi test 6 (Al alloy, ω = −1 rad/s): gross slip, stick, gross slip, cap-limited stick
    expect_dem_converges_to_reference({6, "aluminium alloy", 2}, true);
}
