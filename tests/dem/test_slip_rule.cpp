// The Mindlin spring's slip rule (SlipRule, contact_force.hpp). On slip both rules return the
// Coulomb cap along the trial force F_t = −S_t ξ − c_t v_t; spring_carries_cap then sets the spring
// to carry the cap alone (ξ = −F_t/S_t), spring_capped only shortens it to the cap. Where the trial
// force was over the cap through its damping part alone, the first rule lengthens the spring: the
// damping force is stored as elastic energy. The unit tests check each rule's ξ against its
// definition; the bed test shows what that energy does to a static adhesive packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "tabor/core/binary_io.hpp"
#include "tabor/dem/contact_force.hpp"
#include "tabor/dem/geometry.hpp"
#include "tabor/dem/simulation.hpp"
#include "support/lattice_laws.hpp"
#include "support/pyramid_bed.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {

const dem::Material& kPa6 = test::kPa6Soft;

/// One Hertz contact between two 35 µm PA6 spheres (E/10), δ = 0.1 µm, no normal motion (the
/// Coulomb load is the Hertz force), e = 0.1 (strong damping), μ = 0.5, no rolling resistance.
struct OneContact {
    dem::PairCoefficients c;
    dem::ContactInput q;
    double s_t = 0.0, cap = 0.0;

    explicit OneContact(dem::SlipRule rule) {
        dem::Interaction in;
        in.normal = dem::NormalModel::hertz;
        in.restitution = 0.1;
        in.sliding_friction = 0.5;
        in.rolling_friction = 0.0;
        in.slip_rule = rule;
        dem::InteractionTable table({kPa6}, {test::kSteel});
        table.set_pair(0, 0, in);
        c = table.pair(0, 0);
        const double r = 35e-6, m = kPa6.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
        q.overlap_m = 1e-7;
        q.normal = {0, 0, 1};
        q.r_star_m = r / 2.0;
        q.mass_i = q.mass_j = m;
        q.m_star_kg = m / 2.0;
        q.radius_i_m = q.radius_j_m = r;
        q.lever_i_m = q.lever_j_m = r - 0.5 * q.overlap_m;
        q.inertia_i = q.inertia_j = 0.4 * m * r * r;
        const double a = std::sqrt(q.r_star_m * q.overlap_m);
        s_t = 8.0 * c.g_star_pa * a;                                     // Mindlin S_t = 8G*a
        cap = c.in.sliding_friction * (4.0 / 3.0) * c.e_star_pa * a * q.overlap_m;  // μ × Hertz force
    }
};

}  // namespace

// The spring at half the cap, a tangential speed whose damping force takes the trial force over the
// cap: both rules return the same force (the cap along the trial force); spring_carries_cap
// lengthens the spring to the cap, spring_capped keeps it.
TEST(SlipRule, DampingForceIsNotStoredInTheSpringWhenCapped) {
    Vec3 force[2];
    Vec3 xi_after[2];
    const Vec3 xi0{-1.0, 0.0, 0.0};  // scaled below to half the cap
    for (int k = 0; k < 2; ++k) {
        OneContact one(k == 0 ? dem::SlipRule::spring_carries_cap : dem::SlipRule::spring_capped);
        dem::ContactState h;
        h.tangential_displacement_m = (0.5 * one.cap / one.s_t) * xi0;
        one.q.v_rel_contact = {-0.1, 0.0, 0.0};  // damping force along +x, with the spring force
        one.q.v_rel_increment = {};              // the spring is not incremented in this step
        const dem::ContactResult r = dem::evaluate_contact(one.c, one.q, h, 1e-9);
        ASSERT_TRUE(r.active);
        ASSERT_EQ(h.sliding, 1u) << "the trial force must be over the cap for this test";
        force[k] = r.force_on_i;
        xi_after[k] = h.tangential_displacement_m;
        // the returned tangential force is the cap (the normal part is the Hertz force along z)
        EXPECT_NEAR(std::hypot(r.force_on_i.x, r.force_on_i.y), one.cap, 1e-12 * one.cap);
        if (k == 0) {
            // ξ = −F_t/S_t: the spring alone at the cap, i.e. lengthened from half the cap
            EXPECT_NEAR(one.s_t * tabor::norm(xi_after[k]), one.cap, 1e-12 * one.cap);
        } else {
            // unchanged: half the cap
            EXPECT_EQ(xi_after[k].x, h.tangential_displacement_m.x);
            EXPECT_NEAR(one.s_t * tabor::norm(xi_after[k]), 0.5 * one.cap, 1e-12 * one.cap);
        }
    }
    EXPECT_EQ(force[0].x, force[1].x);
    EXPECT_EQ(force[0].y, force[1].y);
    EXPECT_EQ(force[0].z, force[1].z);
}

// The spring alone beyond the cap and no tangential speed (no damping force): both rules set the
// spring to the cap along its own direction, the same ξ to rounding.
TEST(SlipRule, RulesAgreeWithoutDamping) {
    Vec3 xi_after[2];
    for (int k = 0; k < 2; ++k) {
        OneContact one(k == 0 ? dem::SlipRule::spring_carries_cap : dem::SlipRule::spring_capped);
        dem::ContactState h;
        const Vec3 dir = tabor::normalized(Vec3{-0.8, 0.3, 0.0});
        h.tangential_displacement_m = (2.0 * one.cap / one.s_t) * dir;
        one.q.v_rel_contact = {};
        one.q.v_rel_increment = {};
        const dem::ContactResult r = dem::evaluate_contact(one.c, one.q, h, 1e-9);
        ASSERT_TRUE(r.active);
        ASSERT_EQ(h.sliding, 1u);
        xi_after[k] = h.tangential_displacement_m;
        EXPECT_NEAR(one.s_t * tabor::norm(xi_after[k]), one.cap, 1e-12 * one.cap);
        EXPECT_NEAR(tabor::dot(tabor::normalized(xi_after[k]), dir), 1.0, 1e-14);
    }
    EXPECT_NEAR(xi_after[0].x, xi_after[1].x, 1e-12 * std::abs(xi_after[0].x));
    EXPECT_NEAR(xi_after[0].y, xi_after[1].y, 1e-12 * std::abs(xi_after[0].y));
}

namespace {

/// test_sleep's two-layer pyramid bed (8 × 8 spheres of 35 µm on 8 × 8 in the hollows above, on a
/// steel floor) with adhesion w = 0.002 J/m², strong damping e = 0.1, sliding friction μ = 0.5 and
/// type A rolling resistance μ_r = 0.1, at 20 % of the Rayleigh step.
std::unique_ptr<dem::Simulation> damped_bed(dem::SlipRule rule,
                                            dem::Simulation::TypeARolling rolling = dem::Simulation::TypeARolling::static_kinetic) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->type_a_rolling = rolling;
    test::add_pyramid_bed(*sim, 8);
    sim->timestep_fraction = 0.2;
    dem::Interaction pp = test::adhesive_pair(), pw = test::hertz_wall();
    pp.restitution = pw.restitution = 0.1;
    pp.work_of_adhesion_j_m2 = 0.002;
    pp.sliding_friction = pw.sliding_friction = 0.5;
    pp.slip_rule = pw.slip_rule = rule;
    sim->table.set_pair(0, 0, pp);
    sim->table.set_wall(0, 0, pw);
    sim->gravity = {0, 0, -9.81};
    sim->initialize();
    return sim;
}

struct BedEnd {
    double max_speed_m_s = 0.0, top_z_m = 0.0, floor_load_n = 0.0, weight_n = 0.0;
    std::size_t contacts_start = 0, contacts_end = 0;
};

BedEnd run_bed(dem::SlipRule rule, int steps, dem::Simulation::TypeARolling rolling = dem::Simulation::TypeARolling::static_kinetic) {
    auto sim = damped_bed(rule, rolling);
    BedEnd e;
    for (double m : sim->particles.mass_kg) e.weight_n += m * 9.81;
    EXPECT_FALSE(sim->advance());
    e.contacts_start = sim->pair_contacts();
    for (int s = 1; s < steps; ++s) {
        if (sim->advance()) {
            ADD_FAILURE() << "step " << s;
            break;
        }
    }
    e.contacts_end = sim->pair_contacts();
    for (std::size_t i = 0; i < sim->particles.size(); ++i) {
        e.max_speed_m_s = std::max(e.max_speed_m_s, tabor::norm(sim->particles.v[i]));
        e.top_z_m = std::max(e.top_z_m, sim->particles.x[i].z);
    }
    e.floor_load_n = -sim->geometries[0]->force().z;
    std::printf("%s: contacts %zu -> %zu, max speed %.3g m/s, top centre z %.6g m, floor load %.5g N (weight %.5g N)\n",
                std::string(dem::to_string(rule)).c_str(), e.contacts_start, e.contacts_end, e.max_speed_m_s, e.top_z_m, e.floor_load_n,
                e.weight_n);
    return e;
}

}  // namespace

// The bed starts at rest, every sphere touching its neighbours. Gravity alone can only settle it.
// With spring_capped it stays a bed: every contact kept, its floor carrying its weight (1 %), and
// speeds far below √(2 g Δz) ≈ 0.02 m/s of a fall by one layer (Δz = R√2). With the default
// spring_carries_cap and type A by the per-contact cap (run.type_a_rolling = "per_contact_cap",
// the default) the same bed heats up within 40 000 steps (2.8 ms) — speeds of cm/s (0.022),
// 512 → 223 contacts, spheres lifted off — which is energy the slip rule makes (without
// tangential damping, or with either rule's ξ never lengthened, the bed stays at rest). What it
// feeds on is the per-contact cap's spin below the rolling threshold (its creep and chatter,
// Simulation::TypeARolling): with the static_kinetic rule the bed stays at rest with either slip
// rule (measured: all 512 contacts kept, speeds 2.6e-14 m/s). Both rules are named here.
TEST(SlipRule, StaticDampedAdhesiveBedHeatsOnlyWithTheCarriedSpringAndThePerContactCap) {
    constexpr int kSteps = 40000;
    const BedEnd capped = run_bed(dem::SlipRule::spring_capped, kSteps);
    const double r = 35e-6, fall_speed = std::sqrt(2.0 * 9.81 * r * std::sqrt(2.0));
    EXPECT_EQ(capped.contacts_end, capped.contacts_start);
    EXPECT_LT(capped.max_speed_m_s, 1e-4 * fall_speed);
    EXPECT_NEAR(capped.floor_load_n, capped.weight_n, 0.01 * capped.weight_n);

    // With the static/kinetic type A rule the default slip rule keeps it at rest as well.
    const BedEnd carried_sk = run_bed(dem::SlipRule::spring_carries_cap, kSteps);
    EXPECT_EQ(carried_sk.contacts_end, carried_sk.contacts_start);
    EXPECT_LT(carried_sk.max_speed_m_s, 1e-4 * fall_speed);
    EXPECT_NEAR(carried_sk.floor_load_n, carried_sk.weight_n, 0.01 * carried_sk.weight_n);

    // The bed discriminates: with the default slip rule and the per-contact cap it does not stay at rest.
    const BedEnd carried = run_bed(dem::SlipRule::spring_carries_cap, kSteps, dem::Simulation::TypeARolling::per_contact_cap);
    EXPECT_GT(carried.max_speed_m_s, 0.1 * fall_speed);
    EXPECT_LT(carried.contacts_end, carried.contacts_start);
}

// The rule travels in the checkpoint's interaction table (format 9): a restart keeps it.
TEST(SlipRule, CheckpointKeepsTheRule) {
    auto a = damped_bed(dem::SlipRule::spring_capped);
    tabor::BinaryWriter w;
    a->save_state(w);
    const std::vector<std::byte> image = w.file_image("tabor-test", 1);
    auto b = damped_bed(dem::SlipRule::spring_carries_cap);
    tabor::BinaryReader r = tabor::BinaryReader::from_image(image, "test", "tabor-test", 1);
    b->load_state(r);
    EXPECT_EQ(b->table.pair_interaction(0, 0).slip_rule, dem::SlipRule::spring_capped);
    EXPECT_EQ(b->table.wall_interaction(0, 0).slip_rule, dem::SlipRule::spring_capped);
}
