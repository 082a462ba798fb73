// Rolling resistance through the engine (type A): the spin decay of a sphere resting on a plane;
// the static/kinetic rule against the per-contact cap (Simulation::TypeARolling): a sphere pulled
// below and above its rolling threshold, and the spin chatter of several contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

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
// static/kinetic rule stops the spin within the step where S can, so the constant torque never
// reverses it.
TEST(RollingTypeA, SpinDecaysLinearlyAndStops) {
    const double mu_r = 0.1, omega0 = 50.0, r = 0.5e-3, g = 9.81;
    auto sim = spinning_sphere(mu_r, omega0);
    const double rate = 5.0 * mu_r * g / (2.0 * r);  // rad/s²
    const double t_stop = omega0 / rate;
    // halfway: linear decay within 0.5 % of ω0 (N fluctuates slightly around m g as the contact settles)
    while (sim->time < 0.5 * t_stop) ASSERT_FALSE(sim->advance());
    EXPECT_NEAR(sim->particles.omega[0].x, omega0 - rate * sim->time, 5e-3 * omega0);
    // after t_stop: stopped (to rounding), never reversed
    double lowest = 0.0;
    while (sim->time < 1.5 * t_stop) {
        ASSERT_FALSE(sim->advance());
        if (sim->time > 1.01 * t_stop) lowest = std::min(lowest, sim->particles.omega[0].x);
    }
    EXPECT_LT(std::abs(sim->particles.omega[0].x), 1e-12 * omega0) << "spin must stop";
    EXPECT_GT(lowest, -1e-12 * omega0) << "spin must not reverse (chatter of the sign function)";
    EXPECT_NEAR(sim->particles.x[0].x, 0.0, 1e-12);
}

// ---- type A as static/kinetic friction of the spin (Simulation::TypeARolling) -----------------
namespace {
using Rule = dem::Simulation::TypeARolling;

/// The adhesive contact of the quick uniaxial preset (examples/uniaxial/quick.toml: soft PA6,
/// jkr_edem_v1, w = 8e-3 J/m², μ = 0.57, μ_r = 0.3 type A, e = 0.5), here between a sphere of
/// R = 45 µm and a plane of the same material.
constexpr double kR = 45e-6, kW = 8e-3, kMu = 0.57, kMuR = 0.3;
const dem::Material kSoftPa6{"pa6_soft", 3.4e8, 0.35, 1140.0};

dem::Interaction adhesive_type_a(double mu) {
    dem::Interaction in;
    in.normal = dem::NormalModel::jkr_edem_v1;
    in.restitution = 0.5;
    in.sliding_friction = mu;
    in.rolling_friction = kMuR;
    in.rolling = dem::RollingModel::type_a;
    in.work_of_adhesion_j_m2 = kW;
    return in;
}

/// The sphere stuck by adhesion to the plane z = 0 at the JKR zero-load equilibrium
/// (a0³ = 9πwR²/(2E*), δ0 = a0²/(3R): F_el = 0), pulled along x by a body force g_t.
std::unique_ptr<dem::Simulation> pulled_sphere(Rule rule, double fraction, double g_t) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"a", kSoftPa6, dem::SizeDistribution::mono(2 * kR)});
    sim->domain.lo = {-2e-3, -2e-3, -2e-3};
    sim->domain.hi = {2e-3, 2e-3, 2e-3};
    sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "wall", 0));
    sim->table = dem::InteractionTable({kSoftPa6}, {kSoftPa6});
    sim->table.set_pair(0, 0, adhesive_type_a(kMu));
    sim->table.set_wall(0, 0, adhesive_type_a(kMu));
    sim->timestep_fraction = fraction;
    sim->type_a_rolling = rule;
    const double es = contact::effective_modulus(3.4e8, 0.35, 3.4e8, 0.35);
    const double a0 = contact::jkr_zero_load_contact_radius(kW, es, kR);
    sim->add_particle(0, kR, {0, 0, kR - a0 * a0 / (3 * kR)});
    sim->gravity = {g_t, 0, 0};
    sim->initialize();
    return sim;
}

/// The pull at which the rolling resistance of the sphere on the plane is just held. At zero
/// normal load the rolling (and Coulomb) load of the JKR contact is the offset N = 2F_c = 3πwR;
/// the tangential contact force −m g_t acts at the lever l = R − δ0 below the centre, a torque
/// m g_t l, against which type A offers at most S = μ_r N R:  g_t* = μ_r 2F_c R/(m l)
/// (≈ 2340 m/s² here; sliding would need g_t > μ 2F_c/m ≈ 4450 m/s²).
double rolling_threshold_g() {
    const double es = contact::effective_modulus(3.4e8, 0.35, 3.4e8, 0.35);
    const double a0 = contact::jkr_zero_load_contact_radius(kW, es, kR);
    const double m = 1140.0 * 4.0 / 3.0 * M_PI * kR * kR * kR;
    return kMuR * 2.0 * contact::jkr_pull_off_force(kW, kR) * kR / (m * (kR - a0 * a0 / (3 * kR)));
}
}  // namespace

// Below the threshold (g_t = 1000 m/s² ≈ 0.43 g_t*; the sudden pull overshoots the tangential
// spring by < 2×, still below g_t*) the continuous law holds the sphere: no spin, and the centre
// moves only by the elastic deflection of the tangential (Mindlin) spring, F/k_t = m g_t/(8 G* a0)
// (1.348 nm; the spring's oscillation, period ~7 µs, is damped out long before 1 ms). The spin is
// exactly 0: starting at rest, every step sticks with τ = −T_other, which cancels the other
// torques bit for bit. The per-contact cap instead creeps: its torque below |ω| = S Δt/I is the
// viscous I ω/Δt, which balances the pull's torque m g_t l at ω ≈ m g_t R Δt/I, i.e. ∝ Δt
// (measured 13.1 / 5.68 / 2.67 rad/s, 1.30 / 1.12 / 1.06 × that estimate, at 0.4 / 0.2 / 0.1;
// the centre has then rolled 592 / 257 / 122 nm).
TEST(RollingTypeA, BelowThresholdDoesNotRollAtAnyTimeStep) {
    const double g_t = 1000.0;
    ASSERT_LT(2.0 * g_t, rolling_threshold_g());
    const double es = contact::effective_modulus(3.4e8, 0.35, 3.4e8, 0.35);
    const double gs = contact::effective_shear_modulus(3.4e8, 0.35, 3.4e8, 0.35);
    const double a0 = contact::jkr_zero_load_contact_radius(kW, es, kR);
    const double m = 1140.0 * 4.0 / 3.0 * M_PI * kR * kR * kR;
    const double elastic = m * g_t / (8.0 * gs * a0);
    for (double f : {0.4, 0.2, 0.1}) {
        auto sim = pulled_sphere(Rule::static_kinetic, f, g_t);
        while (sim->time < 1e-3) ASSERT_FALSE(sim->advance());
        const auto& p = sim->particles;
        EXPECT_EQ(sim->wall_contact_count(), 1u);
        EXPECT_EQ(p.omega[0], Vec3{}) << "fraction " << f << ": the sphere must not roll";
        EXPECT_NEAR(p.x[0].x, elastic, 1e-5 * elastic) << "fraction " << f;  // (measured: equal to 7 digits)
        auto old = pulled_sphere(Rule::per_contact_cap, f, g_t);
        while (old->time < 1e-3) ASSERT_FALSE(old->advance());
        const double creep = m * g_t * kR * old->dt / (0.4 * m * kR * kR);  // T Δt/I with l ≈ R
        EXPECT_GT(old->particles.omega[0].y, 0.9 * creep) << "fraction " << f << ": the per-contact cap creeps";
        EXPECT_LT(old->particles.omega[0].y, 1.5 * creep) << "fraction " << f;
    }
}

// Above the threshold (g_t = 3000 m/s² ≈ 1.28 g_t*, below sliding) both rules apply the kinetic
// torque S along −ω̂ once |ω| > S Δt/I, so they roll alike: they differ only while the spin is
// within that band at the start (the old rule's viscous band, the new rule's sticking), which
// shifts ω by at most ~S Δt/I (23.7 rad/s at 0.4 of the Rayleigh step; measured 11.3, and 5.6 of
// 11.8 at 0.2). Reference: rigid rolling without slip on the lever l, (I + m l²) dω/dt = m g_t l − S,
// after 0.3 ms 3145 rad/s; both rules give 3172–3184 rad/s (+0.9 to +1.2 %), hence 3 %.
TEST(RollingTypeA, AboveThresholdBothRulesRollAlike) {
    const double g_t = 3000.0, t_end = 3e-4;
    const double es = contact::effective_modulus(3.4e8, 0.35, 3.4e8, 0.35);
    const double a0 = contact::jkr_zero_load_contact_radius(kW, es, kR);
    const double m = 1140.0 * 4.0 / 3.0 * M_PI * kR * kR * kR, inertia = 0.4 * m * kR * kR;
    const double l = kR - a0 * a0 / (3 * kR);
    const double S = kMuR * 2.0 * contact::jkr_pull_off_force(kW, kR) * kR;
    const double rigid = (m * g_t * l - S) / (inertia + m * l * l) * t_end;
    for (double f : {0.4, 0.2}) {
        auto a = pulled_sphere(Rule::static_kinetic, f, g_t);
        auto b = pulled_sphere(Rule::per_contact_cap, f, g_t);
        while (a->time < t_end) ASSERT_FALSE(a->advance());
        while (b->time < t_end) ASSERT_FALSE(b->advance());
        const double band = S * a->dt / inertia;
        EXPECT_NEAR(a->particles.omega[0].y, b->particles.omega[0].y, band) << "fraction " << f;
        EXPECT_NEAR(a->particles.omega[0].y, rigid, 0.03 * rigid) << "fraction " << f;
    }
}

// Spin chatter: a sphere held by K = 6 adhesive contacts (μ = 0, so the only torques are type A)
// to immovable neighbours, given a small spin. The per-contact cap lets each contact stop the
// spin within the step, so together they change it by −K ω: a period-2 chatter that the caps
// μ_r N R bound at |ω| ~ K μ_r N R Δt/(2I) (17.8 rad/s here) and that never decays (measured:
// up to 7.3 rad/s over the second 10 µs). The per-body rule stops it: I|ω|/Δt < S, so the first
// step sticks and the spin stays 0 (measured: exactly 0).
TEST(RollingTypeA, SpinChatterOfSeveralContactsDecays) {
    const int K = 6;
    auto run = [&](Rule rule) {
        auto sim = std::make_unique<dem::Simulation>();
        sim->species.push_back({"a", kSoftPa6, dem::SizeDistribution::mono(2 * kR)});
        sim->domain.lo = {-1e-3, -1e-3, -1e-3};
        sim->domain.hi = {1e-3, 1e-3, 1e-3};
        sim->table = dem::InteractionTable({kSoftPa6}, {});
        sim->table.set_pair(0, 0, adhesive_type_a(0.0));
        sim->timestep_fraction = 0.2;
        sim->type_a_rolling = rule;
        const double es = contact::effective_modulus(3.4e8, 0.35, 3.4e8, 0.35), rs = 0.5 * kR;
        const double a0 = contact::jkr_zero_load_contact_radius(kW, es, rs);
        const double d0 = a0 * a0 / (3 * rs);
        sim->add_particle(0, kR, {0, 0, 0});
        const Vec3 dirs[K] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const Vec3& n : dirs) sim->add_particle(0, kR, n * (2 * kR - d0));
        auto& p = sim->particles;
        for (int k = 1; k <= K; ++k) {  // neighbours 1e12 times heavier: immovable
            p.mass_kg[k] *= 1e12;
            p.inertia_kg_m2[k] *= 1e12;
            p.inv_mass[k] = 1.0 / p.mass_kg[k];
            p.inv_inertia[k] = 1.0 / p.inertia_kg_m2[k];
        }
        p.omega[0] = {0.3, 0.2, 0.1};
        sim->initialize();
        double largest_late = 0.0;
        while (sim->time < 2e-5) {
            EXPECT_FALSE(sim->advance());
            if (sim->time > 1e-5) largest_late = std::max(largest_late, norm(p.omega[0]));
        }
        const double chatter = K * kMuR * 2.0 * contact::jkr_pull_off_force(kW, rs) * kR * sim->dt / (2.0 * p.inertia_kg_m2[0]);
        return std::pair{largest_late, chatter};
    };
    const auto [now, bound] = run(Rule::static_kinetic);
    EXPECT_LT(now, 1e-12) << "the spin must stop";
    const auto [old, bound_old] = run(Rule::per_contact_cap);
    EXPECT_GT(old, 0.1 * bound_old) << "the per-contact cap chatters (documented artefact)";
    EXPECT_LT(old, 2.0 * bound_old);
}

// A clump is one body for the rule (sum_clump_forces): S sums both members' contacts and the stop
// torque acts on the clump's angular momentum. A dimer (pair_template(1.5), d = 90 µm) lying on
// the plane with its axis along y, both members at the JKR zero-load overlap of their radius r,
// pulled along x by g_t = 300 m/s² (the pull's torque about the centre, M g_t l, against the
// two contacts' S = 2 μ_r 2F_c(r) r: ≈ 0.1 of the threshold). Below the threshold the clump does
// not roll: L = 0 exactly (from rest every step sticks with τ = −T_other, as for a sphere); the
// per-contact cap lets it creep (ω_y > 0).
TEST(RollingTypeA, ClumpBelowThresholdDoesNotRoll) {
    auto run = [](Rule rule) {
        auto sim = std::make_unique<dem::Simulation>();
        sim->species.push_back({"dimer", kSoftPa6, dem::SizeDistribution::mono(90e-6), dem::make_clump_shape("dimer", dem::pair_template(1.5))});
        sim->domain.lo = {-2e-3, -2e-3, -2e-3};
        sim->domain.hi = {2e-3, 2e-3, 2e-3};
        sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "wall", 0));
        sim->table = dem::InteractionTable({kSoftPa6}, {kSoftPa6});
        sim->table.set_pair(0, 0, adhesive_type_a(kMu));
        sim->table.set_wall(0, 0, adhesive_type_a(kMu));
        sim->timestep_fraction = 0.2;
        sim->type_a_rolling = rule;
        // the dimer's axis (body frame: the offset between its members) turned onto y
        const dem::ClumpShape& shape = sim->species[0].shape;
        const Vec3 u = tabor::normalized(shape.members[1].offset_m - shape.members[0].offset_m);
        const Vec3 axis = tabor::cross(u, Vec3{0, 1, 0});
        const double angle = std::atan2(tabor::norm(axis), tabor::dot(u, Vec3{0, 1, 0}));
        const dem::Quat q = tabor::norm(axis) > 0.0 ? dem::axis_angle(tabor::normalized(axis), angle) : dem::Quat{};
        const double r = 90e-6 * shape.members[0].radius_m;
        const double es = contact::effective_modulus(3.4e8, 0.35, 3.4e8, 0.35);
        const double a0 = contact::jkr_zero_load_contact_radius(kW, es, r);
        const Vec3 offset = dem::rotate(q, 90e-6 * shape.members[0].offset_m);  // member 0 from the centre of mass
        sim->add_clump(0, 90e-6, {0, 0, r - a0 * a0 / (3 * r) - offset.z}, q);
        sim->gravity = {300.0, 0, 0};
        sim->initialize();
        // both members on the plane
        EXPECT_NEAR(sim->particles.x[0].z, sim->particles.x[1].z, 1e-12);
        while (sim->time < 3e-4) EXPECT_FALSE(sim->advance());
        EXPECT_EQ(sim->wall_contact_count(), 2u);
        return sim->clumps[0].angular_velocity();
    };
    EXPECT_EQ(run(Rule::static_kinetic), Vec3{});
    EXPECT_GT(run(Rule::per_contact_cap).y, 0.0);
}
