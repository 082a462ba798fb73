// The DEM probe (single contacts through the real engine) against closed forms: the quantities
// the verification harness later compares with the ODE references.
#include <gtest/gtest.h>

#include <cmath>

#include "tabor/dem/contact_laws.hpp"
#include "tabor/verification/dem_probe.hpp"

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
