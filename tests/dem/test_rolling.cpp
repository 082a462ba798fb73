// Rolling resistance through the engine (type A): the spin decay of a sphere resting on a plane.
#include <gtest/gtest.h>

#include <cmath>

#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/simulation.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {
/// A 1 mm PA6 sphere resting on a rigid plane under gravity at its static Hertz overlap
/// δ = (3 m g / (4 E* √R))^{2/3}, spinning about x with ω0, sliding friction off.
std::unique_ptr<dem::Simulation> spinning_sphere(double mu_r, double omega0) {
    auto sim = std::make_unique<dem::Simulation>();
    dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0};
    const double r = 0.5e-3;
    sim->species.push_back({"p", pa6, dem::SizeDistribution::mono(2 * r)});
    sim->domain.lo = {-0.01, -0.01, -0.01};
    sim->domain.hi = {0.01, 0.01, 0.01};
    sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "floor", 0));
    dem::Interaction in;
    in.normal = dem::NormalModel::hertz;
    in.restitution = 0.5;
    in.sliding_friction = 0.0;
    in.rolling_friction = mu_r;
    in.rolling = dem::RollingModel::type_a;
    sim->table = dem::InteractionTable({pa6}, {dem::Material{"rigid", INFINITY, 0.0, 0.0}});
    sim->table.set_pair(0, 0, in);
    sim->table.set_wall(0, 0, in);
    sim->gravity = {0, 0, -9.81};
    sim->timestep_fraction = 0.2;
    const double m = 1140.0 * 4.0 / 3.0 * M_PI * r * r * r;
    const double es = contact::effective_modulus(3.4e9, 0.35, INFINITY, 0.0);
    const double d = std::pow(3.0 * m * 9.81 / (4.0 * es * std::sqrt(r)), 2.0 / 3.0);
    sim->add_particle(0, r, {0, 0, r - d});
    sim->particles.omega[0] = {omega0, 0, 0};
    sim->initialize();
    return sim;
}
}  // namespace

// Type A, μ = 0: the only torque is −μ_r N R ω̂ with N = m g, so I dω/dt = −μ_r m g R with
// I = (2/5) m R²: ω(t) = ω0 − 5 μ_r g t/(2R) (data/impact_benchmarks.md), then ω stays 0 — the
// per-step cap keeps the constant torque from reversing the spin.
TEST(RollingTypeA, SpinDecaysLinearlyAndStops) {
    const double mu_r = 0.1, omega0 = 50.0, r = 0.5e-3, g = 9.81;
    auto sim = spinning_sphere(mu_r, omega0);
    const double rate = 5.0 * mu_r * g / (2.0 * r);  // rad/s²
    const double t_stop = omega0 / rate;
    // halfway: linear decay within 0.5 % of ω0 (N fluctuates slightly around m g as the contact settles)
    while (sim->time < 0.5 * t_stop) ASSERT_FALSE(sim->advance());
    EXPECT_NEAR(sim->particles.omega[0].x, omega0 - rate * sim->time, 5e-3 * omega0);
    // after t_stop: stopped (to rounding: the cap uses the predicted spin, leaving ~1e-20 rad/s), never reversed
    double lowest = 0.0;
    while (sim->time < 1.5 * t_stop) {
        ASSERT_FALSE(sim->advance());
        if (sim->time > 1.01 * t_stop) lowest = std::min(lowest, sim->particles.omega[0].x);
    }
    EXPECT_LT(std::abs(sim->particles.omega[0].x), 1e-12 * omega0) << "spin must stop";
    EXPECT_GT(lowest, -1e-12 * omega0) << "spin must not reverse (chatter of the sign function)";
    EXPECT_NEAR(sim->particles.x[0].x, 0.0, 1e-12);
}
