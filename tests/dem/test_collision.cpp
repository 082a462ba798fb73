// Engine-level verification of single collisions: the real force loop and velocity-Verlet
// integrator against closed-form Hertz results. Every reference is derived in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "support/two_body.hpp"
#include "tabor/laws/contact_laws.hpp"

using namespace tabor;
using tabor::test::Body;
using tabor::Vec3;

namespace {

dem::Interaction elastic_hertz() {
    dem::Interaction in;
    in.normal = dem::NormalModel::hertz;
    in.restitution = 1.0;
    in.sliding_friction = 0.0;
    in.rolling_friction = 0.0;
    return in;
}

/// Hertz elastic impact, closed form (Johnson 1985, §11.4): with K = 4/3 E* √R*,
/// peak overlap α = (15 m* v² / (16 E* √R*))^{2/5}, peak force P = K α^{3/2},
/// duration t_c = 2 (α/v) ∫₀¹ (1 − x^{5/2})^{−1/2} dx = (α/v) (4/5) B(2/5, 1/2) = 2.9432 α/v.
struct HertzImpact {
    double alpha, force, duration;
};
HertzImpact hertz_impact(double es, double rs, double ms, double v) {
    HertzImpact h;
    h.alpha = std::pow(15.0 * ms * v * v / (16.0 * es * std::sqrt(rs)), 0.4);
    h.force = 4.0 / 3.0 * es * std::sqrt(rs) * std::pow(h.alpha, 1.5);
    const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    h.duration = 0.8 * beta * h.alpha / v;
    return h;
}

}  // namespace

// Chung & Ooi (2011) test 1: two identical glass spheres, R = 0.010 m, ±10 m/s (relative 20 m/s),
// E = 48 GPa, ν = 0.20, ρ = 2800 kg/m³ (inputs: data/impact_benchmarks.md). Tolerance 1 % (the acceptance
// criterion of the contact laws), at 5 % of the Rayleigh step (the contact lasts only ~3 Rayleigh steps here).
TEST(HertzImpact, ChungOoiTest1GlassPeakForceOverlapDuration) {
    Body glass{0.010, {"glass", 48e9, 0.20, 2800.0}};
    auto sim = test::make_pair_collision(glass, glass, elastic_hertz(), 20.0, 0.05);
    const double m = sim->particles.mass_kg[0];
    const double es = contact::effective_modulus(48e9, 0.2, 48e9, 0.2);
    const HertzImpact ref = hertz_impact(es, 0.005, 0.5 * m, 20.0);
    const auto rec = test::run_collision(*sim);
    ASSERT_TRUE(rec.separated);
    EXPECT_NEAR(rec.peak_overlap_m / ref.alpha, 1.0, 0.01);
    EXPECT_NEAR(rec.peak_force_n / ref.force, 1.0, 0.01);
    EXPECT_NEAR((rec.contact_end_s - rec.contact_start_s) / ref.duration, 1.0, 0.01);
    // elastic and frictionless: velocities exchanged
    EXPECT_NEAR(rec.v0_after.x, -10.0, 1e-3 * 10.0);
    EXPECT_NEAR(rec.v1_after.x, 10.0, 1e-3 * 10.0);
}

// The same test with limestone (E = 20 GPa, ν = 0.25, ρ = 2500 kg/m³), Chung & Ooi test 1, case 2.
TEST(HertzImpact, ChungOoiTest1Limestone) {
    Body limestone{0.010, {"limestone", 20e9, 0.25, 2500.0}};
    auto sim = test::make_pair_collision(limestone, limestone, elastic_hertz(), 20.0, 0.05);
    const double m = sim->particles.mass_kg[0];
    const HertzImpact ref = hertz_impact(contact::effective_modulus(20e9, 0.25, 20e9, 0.25), 0.005, 0.5 * m, 20.0);
    const auto rec = test::run_collision(*sim);
    EXPECT_NEAR(rec.peak_overlap_m / ref.alpha, 1.0, 0.01);
    EXPECT_NEAR(rec.peak_force_n / ref.force, 1.0, 0.01);
    EXPECT_NEAR((rec.contact_end_s - rec.contact_start_s) / ref.duration, 1.0, 0.01);
}

// EDEM's damping: the restitution produced by β = ln e/√(ln²e + π²) with F_d = −2√(5/6)β√(S_n m*) v_n
// for Hertz, within 1 % of the input e at 10 % of the Rayleigh step (the acceptance criterion). PA6 particles
// (data/pa6_sls_powder.toml: E = 3.4 GPa, ν = 0.35, ρ = 1140), d = 55 µm, 1 m/s.
class EdemRestitution : public ::testing::TestWithParam<double> {};
TEST_P(EdemRestitution, HertzWithinOnePercentAtTenPercentRayleigh) {
    const double e = GetParam();
    Body pa6{27.5e-6, {"pa6", 3.4e9, 0.35, 1140.0}};
    dem::Interaction in = elastic_hertz();
    in.restitution = e;
    auto sim = test::make_pair_collision(pa6, pa6, in, 1.0, 0.1);
    const auto rec = test::run_collision(*sim);
    ASSERT_TRUE(rec.separated);
    const double e_measured = (rec.v1_after.x - rec.v0_after.x) / 1.0;
    EXPECT_NEAR(e_measured / e, 1.0, 0.01) << "input e = " << e << ", measured " << e_measured;
}
INSTANTIATE_TEST_SUITE_P(Coefficients, EdemRestitution, ::testing::Values(0.2, 0.5, 0.8, 0.95));

// Energy conservation of an undamped, frictionless collision through the full engine: relative
// kinetic-energy error after separation ≤ 1e-4 at 5 % of the Rayleigh step, and shrinking at least as
// Δt² as Δt is refined. Two unequal PA6 spheres, 2 m/s.
// Why phases and a fitted order: after separation the force vanishes, so velocity Verlet's shadow
// energy equals the true one and the remaining error comes from the steps where the contact opens
// and closes (Hertz F ∝ δ^{3/2} has a singular second derivative at δ = 0; the expected local order
// is 2.5). That error depends on where the first touch falls between two steps, so each Δt is
// measured as the RMS over 32 touch phases (initial gap shifted by 1/32 of v·Δt), and the order is
// the least-squares slope of log(error) against log(Δt) over four halvings (0.05 → 0.003125).
// Single halvings are not monotone at coarse steps (measured ratios 2.5–9), which is why the
// slope, and the error ratio over two halvings (≥ 2⁴ = 16), are what the test asserts.
TEST(EnergyConservation, UndampedCollisionSecondOrder) {
    Body a{27.5e-6, {"pa6", 3.4e9, 0.35, 1140.0}}, b{40e-6, {"pa6", 3.4e9, 0.35, 1140.0}};
    const double v = 2.0;
    const std::vector<double> fracs = {0.05, 0.025, 0.0125, 0.00625, 0.003125};
    std::vector<double> err;
    for (double frac : fracs) {
        double sum2 = 0.0, worst = 0.0;
        const int phases = 32;
        for (int k = 0; k < phases; ++k) {
            auto probe = test::make_pair_collision(a, b, elastic_hertz(), v, frac);
            const double gap = 1e-7 + (k / double(phases)) * v * probe->dt;
            auto sim = test::make_pair_collision(a, b, elastic_hertz(), v, frac, gap);
            const double e0 = sim->kinetic_energy();
            const auto rec = test::run_collision(*sim);
            ASSERT_TRUE(rec.separated);
            const double e = std::abs(sim->kinetic_energy() - e0) / e0;
            sum2 += e * e;
            worst = std::max(worst, e);
        }
        err.push_back(std::sqrt(sum2 / phases));
        std::printf("energy error at fraction %.5g of Rayleigh: RMS %.3e, worst %.3e\n", frac, err.back(), worst);
        if (frac == 0.05) {
            EXPECT_LE(worst, 1e-4) << "relative energy error at 5 % Rayleigh";
        }
    }
    // least-squares slope of log(err) vs log(dt)
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(fracs.size());
    for (std::size_t k = 0; k < fracs.size(); ++k) {
        const double x = std::log(fracs[k]), y = std::log(err[k]);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    const double order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    std::printf("observed order of the energy error: %.2f\n", order);
    EXPECT_GE(order, 2.0);
    for (std::size_t k = 2; k < err.size(); ++k) EXPECT_GE(err[k - 2] / err[k], 16.0) << "two halvings from fraction " << fracs[k - 2];
}

// Sphere–wall: the same Hertz closed form with R* = R and m* = m, against a rigid plane
// (E_wall = ∞). Chung & Ooi test 2 inputs: Al alloy sphere R = 0.10 m, E = 70 GPa, ν = 0.3,
// ρ = 2699 kg/m³, 0.2 m/s onto a rigid plane.
TEST(HertzImpact, ChungOoiTest2SphereOnRigidPlane) {
    dem::Simulation sim;
    dem::Material al{"al", 70e9, 0.30, 2699.0};
    sim.species.push_back({"al", al, dem::SizeDistribution::mono(0.2)});
    sim.domain.lo = {-1, -1, -1};
    sim.domain.hi = {1, 1, 1};
    sim.geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "floor", 0));
    sim.table = dem::InteractionTable({al}, {dem::Material{"rigid", INFINITY, 0.0, 0.0}});
    sim.table.set_wall(0, 0, elastic_hertz());
    sim.table.set_pair(0, 0, elastic_hertz());
    sim.timestep_fraction = 0.05;
    sim.add_particle(0, 0.1, {0, 0, 0.1 + 1e-5}, {0, 0, -0.2});
    sim.initialize();
    const double m = sim.particles.mass_kg[0];
    const HertzImpact ref = hertz_impact(contact::effective_modulus(70e9, 0.3, INFINITY, 0.0), 0.1, m, 0.2);
    double peak_d = 0, peak_f = 0, t0 = NAN, t1 = NAN, prev_d = -1e-5, prev_t = 0;
    for (int s = 0; s < 200000 && std::isnan(t1); ++s) {
        sim.advance();
        const double d = 0.1 - sim.particles.x[0].z;
        peak_d = std::max(peak_d, d);
        peak_f = std::max(peak_f, sim.geometries[0]->force().z * -1.0);
        if (std::isnan(t0) && d > 0) t0 = prev_t + (sim.time - prev_t) * (-prev_d) / (d - prev_d);
        if (!std::isnan(t0) && d < 0) t1 = prev_t + (sim.time - prev_t) * (-prev_d) / (d - prev_d);
        prev_d = d;
        prev_t = sim.time;
    }
    ASSERT_FALSE(std::isnan(t1));
    EXPECT_NEAR(peak_d / ref.alpha, 1.0, 0.01);
    EXPECT_NEAR(peak_f / ref.force, 1.0, 0.01);
    EXPECT_NEAR((t1 - t0) / ref.duration, 1.0, 0.01);
    EXPECT_NEAR(sim.particles.v[0].z, 0.2, 1e-3 * 0.2);
}
