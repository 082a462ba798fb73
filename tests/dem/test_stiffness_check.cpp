// The stiffness time-step check (Simulation::stiffness_check, simulation.hpp): the normal tangent
// stiffness each law reports, and the Gershgorin bound of ω_max Δt that the engine records from it.
// References: the Hertz tangent dF/dδ = 2E*a with a = √(R*δ) (PHYSICS_NOTES §Hertz), the EEPA
// branch tangents n k δ^{n−1} (k1 loading, k2 = k1/(1 − λ_p) unloading, Thakur et al. 2014), and
// ω² = k (1/m_i + 1/m_j) of two free bodies on one spring, which the bound equals for equal masses.
#include <gtest/gtest.h>

#include <cmath>

#include "support/two_body.hpp"
#include "tabor/dem/contact_force.hpp"
#include "tabor/laws/contact_laws.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {

const dem::Material kPa6{"pa6", 3.4e9, 0.35, 1140.0};
constexpr double kR = 27.5e-6;

dem::Interaction hertz() {
    dem::Interaction in;
    in.normal = dem::NormalModel::hertz;
    in.restitution = 0.5;
    return in;
}

dem::Interaction eepa(double k1, double lambda_p, double f0 = 0.0) {
    dem::Interaction in;
    in.normal = dem::NormalModel::eepa;
    in.restitution = 0.5;
    in.eepa.k1 = k1;
    in.eepa.plasticity_ratio = lambda_p;
    in.eepa.exponent = 1.5;
    in.eepa.constant_pull_off_n = f0;
    return in;
}

/// Two equal PA6 spheres at rest, overlapping by `overlap_m`, fixed time step.
std::unique_ptr<dem::Simulation> pressed_pair(const dem::Interaction& in, double overlap_m, double dt_s) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"p", kPa6, dem::SizeDistribution::mono(2 * kR)});
    sim->domain.lo = {-1e-3, -1e-3, -1e-3};
    sim->domain.hi = {1e-3, 1e-3, 1e-3};
    sim->table = dem::InteractionTable({kPa6}, {});
    sim->table.set_pair(0, 0, in);
    sim->dt = dt_s;
    sim->stiffness_check.interval_steps = 1;
    sim->add_particle(0, kR, {-kR + 0.5 * overlap_m, 0, 0});
    sim->add_particle(0, kR, {kR - 0.5 * overlap_m, 0, 0});
    sim->initialize();
    return sim;
}

double overlap_of(const dem::Simulation& s) {
    return s.particles.radius_m[0] + s.particles.radius_m[1] - tabor::norm(s.particles.x[1] - s.particles.x[0]);
}

}  // namespace

// One Hertz contact between equal spheres: the bound is exact, ω Δt = Δt √(2E*a (2/m)).
TEST(StiffnessCheck, OneHertzContactBoundIsTheTwoBodyFrequency) {
    const double dt = 1e-9;
    auto sim = pressed_pair(hertz(), 1e-3 * kR, dt);
    ASSERT_FALSE(sim->advance());
    ASSERT_EQ(sim->stiffness_check.samples, 1u);
    const double es = contact::effective_modulus(kPa6.youngs_modulus_pa, kPa6.poisson_ratio, kPa6.youngs_modulus_pa, kPa6.poisson_ratio);
    const double a = std::sqrt(0.5 * kR * overlap_of(*sim));  // the overlap at which the forces were evaluated
    const double m = sim->particles.mass_kg[0];
    const double expected = dt * std::sqrt(2.0 * es * a * 2.0 / m);
    EXPECT_NEAR(sim->stiffness_check.last_omega_dt, expected, 1e-12 * expected);
    EXPECT_DOUBLE_EQ(sim->stiffness_check.max_omega_dt, sim->stiffness_check.last_omega_dt);
}

// EEPA reports the tangent of its branch: k1 on virgin loading, k2 = k1/(1 − λ_p) once unloaded.
TEST(StiffnessCheck, EepaReportsTheUnloadingStiffnessAfterLoading) {
    const double k1 = 1.23e5, lp = 0.5, d = 1e-7;
    const dem::Interaction in = eepa(k1, lp);
    dem::InteractionTable table({kPa6}, {});
    table.set_pair(0, 0, in);
    const dem::PairCoefficients& c = table.pair(0, 0);
    dem::ContactInput q;
    q.overlap_m = d;
    q.normal = {1, 0, 0};
    q.r_star_m = 0.5 * kR;
    q.mass_i = q.mass_j = 1e-10;
    q.m_star_kg = 0.5e-10;
    q.radius_i_m = q.radius_j_m = kR;
    q.lever_i_m = q.lever_j_m = kR;
    q.inertia_i = q.inertia_j = 1e-20;
    dem::ContactState h;
    const dem::ContactResult load = dem::evaluate_contact(c, q, h, 1e-9);
    EXPECT_NEAR(load.normal_stiffness_n_m, 1.5 * k1 * std::sqrt(d), 1e-12 * k1 * std::sqrt(d));
    q.overlap_m = 0.9 * d;  // below δ_max: the unloading branch
    const dem::ContactResult unload = dem::evaluate_contact(c, q, h, 1e-9);
    EXPECT_NEAR(unload.normal_stiffness_n_m, 1.5 * k1 / (1.0 - lp) * std::sqrt(0.9 * d), 1e-12 * k1 * std::sqrt(d));
}

// The check sees what the Rayleigh step cannot: at 20 % of the Rayleigh step and δ = 0.01 R, EEPA
// with the Hertz k1 stays below the warning level and EEPA 100× stiffer exceeds it (by √100 = 10×).
// The constant pull-off f0 = −k1 δ^{3/2} makes δ the pair's resting overlap, so the bodies stay put
// however large ωΔt is. With abort_above set (--strict) advance() stops with a diagnosis that names
// the stiffness check.
TEST(StiffnessCheck, StiffEepaIsCaughtAndStrictStops) {
    const double es = contact::effective_modulus(kPa6.youngs_modulus_pa, kPa6.poisson_ratio, kPa6.youngs_modulus_pa, kPa6.poisson_ratio);
    const double k_hertz = 4.0 / 3.0 * es * std::sqrt(0.5 * kR);  // EEPA k1 of the Hertz curve
    const double dt = 0.2 * contact::rayleigh_time_step(kR, kPa6.density_kg_m3, kPa6.youngs_modulus_pa, kPa6.poisson_ratio);
    const double d = 1e-2 * kR;
    auto soft = pressed_pair(eepa(k_hertz, 0.0, -k_hertz * std::pow(d, 1.5)), d, dt);
    auto stiff = pressed_pair(eepa(100.0 * k_hertz, 0.0, -100.0 * k_hertz * std::pow(d, 1.5)), d, dt);
    ASSERT_FALSE(soft->advance());
    ASSERT_FALSE(stiff->advance());
    // each bound is the two-body frequency of the EEPA tangent 1.5 k1 √δ at the evaluated overlap
    const double m = soft->particles.mass_kg[0];
    for (const auto& [sim, k1] : {std::pair{soft.get(), k_hertz}, std::pair{stiff.get(), 100.0 * k_hertz}}) {
        EXPECT_NEAR(overlap_of(*sim), d, 1e-9 * d) << "the pair rests at its equilibrium overlap";
        const double expected = dt * std::sqrt(1.5 * k1 * std::sqrt(overlap_of(*sim)) * 2.0 / m);
        EXPECT_NEAR(sim->stiffness_check.last_omega_dt, expected, 1e-9 * expected);
    }
    EXPECT_LT(soft->stiffness_check.last_omega_dt, dem::Simulation::kStiffnessWarnAbove);
    EXPECT_GT(stiff->stiffness_check.last_omega_dt, dem::Simulation::kStiffnessWarnAbove);
    stiff->stiffness_check.abort_above = 0.5 * stiff->stiffness_check.last_omega_dt;
    const auto diag = stiff->advance();
    ASSERT_TRUE(diag);
    EXPECT_NE(diag->message.find("stiffness check"), std::string::npos) << diag->message;
    EXPECT_NE(diag->message.find("timestep_fraction_of_rayleigh"), std::string::npos) << diag->message;
}

// A sphere pressed on a plane wall: the wall counts with infinite mass, ω² = 2E*a/m (a = √(Rδ)).
TEST(StiffnessCheck, WallContactCountsWithTheParticleMassOnly) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"p", kPa6, dem::SizeDistribution::mono(2 * kR)});
    sim->domain.lo = {-1e-3, -1e-3, -1e-3};
    sim->domain.hi = {1e-3, 1e-3, 1e-3};
    const dem::Material steel{"steel", 210e9, 0.3, 7800.0};
    sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "floor", 0));
    sim->table = dem::InteractionTable({kPa6}, {steel});
    sim->table.set_wall(0, 0, hertz());
    sim->dt = 1e-9;
    sim->stiffness_check.interval_steps = 1;
    const double d0 = 1e-3 * kR;
    sim->add_particle(0, kR, {0, 0, kR - d0});
    sim->initialize();
    ASSERT_FALSE(sim->advance());
    const double es = contact::effective_modulus(kPa6.youngs_modulus_pa, kPa6.poisson_ratio, steel.youngs_modulus_pa, steel.poisson_ratio);
    const double d = kR - sim->particles.x[0].z;
    const double expected = sim->dt * std::sqrt(2.0 * es * std::sqrt(kR * d) / sim->particles.mass_kg[0]);
    EXPECT_NEAR(sim->stiffness_check.last_omega_dt, expected, 1e-12 * expected);
}
