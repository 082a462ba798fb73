// Rigid multi-sphere clumps: mass properties of a union of spheres against closed forms,
// quaternion and eigen-decomposition helpers, the NO_SQUISH free rotation, and the engine
// (members never touch each other, forces and torques summed onto the body, Rayleigh step of the
// smallest member, checkpoints, factories, scenario keys). The free-rotation comparison with an
// independent solution of Euler's equations is the verification case clump_free_rotation.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "support/run_file.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/dem/clump.hpp"
#include "tabor/core/config.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/factory.hpp"
#include "tabor/dem/scenario.hpp"
#include "tabor/dem/simulation.hpp"

using namespace tabor;
using tabor::Vec3;

TEST(ClumpMassProperties, RefusesBadInput) {
    EXPECT_THROW(dem::union_mass_properties({}), std::invalid_argument);
    EXPECT_THROW(dem::union_mass_properties({{{0, 0, 0}, -1.0}}), std::invalid_argument);
    EXPECT_THROW(dem::make_clump_shape("apart", {{{0, 0, 0}, 1.0}, {{3, 0, 0}, 1.0}}), std::invalid_argument);
    EXPECT_THROW(dem::pair_template(2.0), std::invalid_argument);
    EXPECT_THROW(dem::triplet_template(0.9), std::invalid_argument);
}

TEST(ClumpShape, PrincipalFrameAndUnitVolumeEquivalentDiameter) {
    const dem::ClumpShape s = dem::make_clump_shape("pair", dem::pair_template(1.5));
    EXPECT_NEAR(s.volume_m3, M_PI / 6.0, 1e-12);  // d_ve = 1 by construction
    ASSERT_EQ(s.members.size(), 2u);
    // the long axis is the axis of the smallest moment (axis 1); centroid at the origin
    EXPECT_NEAR(std::abs(s.members[0].offset_m.x), std::abs(s.members[1].offset_m.x), 1e-9);
    EXPECT_NEAR(s.members[0].offset_m.y, 0.0, 1e-9);
    EXPECT_NEAR(s.members[0].offset_m.z, 0.0, 1e-9);
    EXPECT_LT(s.principal_m5[0], s.principal_m5[1]);
    EXPECT_NEAR(s.principal_m5[1], s.principal_m5[2], 1e-5 * s.principal_m5[2]);
    // aspect ratio of the union: length / width = (2r + s)/(2r)
    const double r = s.members[0].radius_m;
    EXPECT_NEAR((2 * r + std::abs(s.members[0].offset_m.x - s.members[1].offset_m.x)) / (2 * r), 1.5, 1e-12);
}

TEST(Quaternion, RotationAgreesWithMatrixAndEigenvectors) {
    std::mt19937_64 rng(7);
    const dem::Quat q = dem::random_orientation(rng);
    // matrix of q: columns are the images of the axes
    std::array<std::array<double, 3>, 3> m{};
    for (int k = 0; k < 3; ++k) {
        Vec3 e{};
        e[k] = 1.0;
        const Vec3 c = dem::rotate(q, e);
        for (int r = 0; r < 3; ++r) m[r][k] = c[r];
    }
    const dem::Quat q2 = dem::from_rotation_matrix(m);
    const double sign = q.w * q2.w + q.x * q2.x + q.y * q2.y + q.z * q2.z > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(q.w, sign * q2.w, 1e-14);
    EXPECT_NEAR(q.x, sign * q2.x, 1e-14);
    EXPECT_NEAR(q.z, sign * q2.z, 1e-14);
    const Vec3 v{0.3, -1.2, 0.5};
    EXPECT_LT(tabor::norm(dem::rotate_inverse(q, dem::rotate(q, v)) - v), 1e-14 * tabor::norm(v));  // round-off
    const dem::Rotation rot = dem::rotation_of(q);
    EXPECT_LT(tabor::norm(rot.apply(v) - dem::rotate(q, v)), 1e-14 * tabor::norm(v));
    EXPECT_LT(tabor::norm(rot.apply_transposed(v) - dem::rotate_inverse(q, v)), 1e-14 * tabor::norm(v));
    // A = R diag(1, 2, 3) Rᵀ: the eigen-decomposition returns 1, 2, 3 and R's columns (up to sign)
    std::array<std::array<double, 3>, 3> a{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) a[i][j] += m[i][k] * (k + 1.0) * m[j][k];
    const dem::SymmetricEigen e = dem::symmetric_eigen(a);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(e.values[k], k + 1.0, 1e-13);
        double c = 0.0;
        for (int r = 0; r < 3; ++r) c += e.vectors[r][k] * m[r][k];
        EXPECT_NEAR(std::abs(c), 1.0, 1e-13);
    }
}

// Shoemake's construction is uniform on SO(3): a rotated unit vector is uniform on the sphere, so
// each component has mean 0 and mean square 1/3 (standard errors √(1/(3N)) and √(4/(45N))).
TEST(Quaternion, RandomOrientationIsIsotropic) {
    std::mt19937_64 rng(11);
    const int n = 40000;
    Vec3 mean{}, msq{};
    for (int k = 0; k < n; ++k) {
        const Vec3 a = dem::rotate(dem::random_orientation(rng), {0, 0, 1});
        mean += a;
        msq += Vec3{a.x * a.x, a.y * a.y, a.z * a.z};
    }
    for (int c = 0; c < 3; ++c) {
        EXPECT_LT(std::abs(mean[c] / n), 5.0 * std::sqrt(1.0 / (3.0 * n)));
        EXPECT_LT(std::abs(msq[c] / n - 1.0 / 3.0), 5.0 * std::sqrt(4.0 / (45.0 * n)));
    }
}

// NO_SQUISH: each sub-step is an exact rotation, so the lab angular momentum is kept to round-off;
// the energy error of the symmetric splitting is bounded and O(h²): halving h divides it by ~4.
TEST(NoSquish, ConservesAngularMomentumAndBoundsEnergyError) {
    const std::array<double, 3> inertia{1.0, 2.0, 3.0};
    auto run = [&](double h, int steps, double& de, double& dl) {
        dem::Quat q{};
        Vec3 L{1.0, 0.3, 2.0};  // near neither axis: a tumbling asymmetric top
        const double e0 = 0.5 * (L.x * L.x / inertia[0] + L.y * L.y / inertia[1] + L.z * L.z / inertia[2]);
        const Vec3 l0 = dem::rotate(q, L);
        de = dl = 0.0;
        for (int k = 0; k < steps; ++k) {
            dem::no_squish_free_rotation(q, L, inertia, h);
            const double e = 0.5 * (L.x * L.x / inertia[0] + L.y * L.y / inertia[1] + L.z * L.z / inertia[2]);
            de = std::max(de, std::abs(e / e0 - 1.0));
            dl = std::max(dl, tabor::norm(dem::rotate(q, L) - l0) / tabor::norm(l0));
        }
    };
    double de1, dl1, de2, dl2;
    run(0.02, 20000, de1, dl1);   // t = 400: ~100 rotation periods (|ω| ~ 1)
    run(0.01, 40000, de2, dl2);
    EXPECT_LT(dl1, 1e-12);
    EXPECT_LT(dl2, 1e-12);
    EXPECT_LT(de2, 1e-4);
    EXPECT_NEAR(de1 / de2, 4.0, 0.4);  // second order
}

namespace {

dem::Material pa6() { return {"pa6", 3.4e9, 0.35, 1140.0}; }

/// A simulation with one species of the given shape, no walls, Hertz–Mindlin between particles.
std::unique_ptr<dem::Simulation> clump_sim(const dem::ClumpShape& shape, double d, double restitution = 0.5, double friction = 0.5) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"c", pa6(), dem::SizeDistribution::mono(d), shape});
    sim->domain.lo = {-1e-3, -1e-3, -1e-3};
    sim->domain.hi = {1e-3, 1e-3, 1e-3};
    sim->table = dem::InteractionTable({pa6()}, {});
    dem::Interaction in;
    in.normal = dem::NormalModel::hertz;
    in.restitution = restitution;
    in.sliding_friction = friction;
    in.rolling_friction = 0.0;
    sim->table.set_pair(0, 0, in);
    sim->timestep_fraction = 0.1;
    return sim;
}

/// Σ M x × V + R L_body about the origin (lab frame).
Vec3 total_angular_momentum(const dem::Simulation& s) {
    Vec3 l{};
    for (const dem::Clump& c : s.clumps) l += c.mass_kg * tabor::cross(c.x, c.v) + dem::rotate(c.q, c.angular_momentum_body);
    return l;
}

}  // namespace

// Members of one clump overlap but never form a contact; in free fall the body follows x0 + ½gt²
// (velocity Verlet is exact for a constant force) and keeps its spin.
TEST(ClumpEngine, MembersNeverTouchAndFreeFallIsExact) {
    auto sim = clump_sim(dem::make_clump_shape("triplet", dem::triplet_template(2.2)), 60e-6);
    sim->gravity = {0, 0, -9.81};
    const Vec3 w{100.0, -50.0, 30.0};
    sim->add_clump(0, 60e-6, {0, 0, 0}, dem::axis_angle({0, 1, 0}, 0.3), {0, 0, 0}, w);
    sim->initialize();
    EXPECT_EQ(sim->neighbors.pair_count(), 0u);
    const double e_rot0 = sim->rotational_kinetic_energy();
    const Vec3 l0 = dem::rotate(sim->clumps[0].q, sim->clumps[0].angular_momentum_body);
    for (int k = 0; k < 1000; ++k) ASSERT_FALSE(sim->advance().has_value());
    EXPECT_EQ(sim->pair_contacts(), 0u);
    const double t = sim->time;
    EXPECT_NEAR(sim->clumps[0].x.z, -0.5 * 9.81 * t * t, 1e-12 * 9.81 * t * t);
    EXPECT_NEAR(sim->clumps[0].v.z, -9.81 * t, 1e-12 * 9.81 * t);
    EXPECT_NEAR(sim->rotational_kinetic_energy() / e_rot0, 1.0, 1e-6);
    EXPECT_LT(tabor::norm(dem::rotate(sim->clumps[0].q, sim->clumps[0].angular_momentum_body) - l0), 1e-12 * tabor::norm(l0));
    // members follow the body: x_i = X + q r_i, v_i = V + ω × (q r_i)
    const dem::Clump& c = sim->clumps[0];
    for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
        const Vec3 r = dem::rotate(c.q, sim->particles.body_offset[i]);
        EXPECT_LT(tabor::norm(sim->particles.x[i] - (c.x + r)), 1e-18);
        EXPECT_LT(tabor::norm(sim->particles.v[i] - (c.v + tabor::cross(c.angular_velocity(), r))), 1e-12);
    }
}

// An oblique, spinning, frictional collision of two clumps: contact forces are equal and opposite
// and act along lines through the contact point, so the total linear momentum is kept to round-off
// and so is the total angular momentum (see below); their spins change (torque r × F
// reaches the body).
TEST(ClumpEngine, CollisionConservesMomentumAndTransfersSpin) {
    const double d = 60e-6;
    auto sim = clump_sim(dem::make_clump_shape("pair", dem::pair_template(1.6)), d);
    sim->add_clump(0, d, {-0.6 * d, 0.15 * d, 0}, dem::axis_angle({0, 0, 1}, 0.4), {0.2, 0, 0}, {0, 0, 2000});
    sim->add_clump(0, d, {0.6 * d, -0.15 * d, 0}, dem::axis_angle({1, 1, 0}, 1.0), {-0.2, 0, 0.05}, {500, 0, 0});
    sim->initialize();
    Vec3 p0{};
    for (const dem::Clump& c : sim->clumps) p0 += c.mass_kg * c.v;
    const Vec3 l0 = total_angular_momentum(*sim);
    const Vec3 w0 = sim->clumps[1].angular_velocity();
    std::size_t touched = 0;
    for (int k = 0; k < 4000; ++k) {
        ASSERT_FALSE(sim->advance().has_value());
        touched = std::max(touched, sim->pair_contacts());
    }
    EXPECT_GT(touched, 0u);
    EXPECT_EQ(sim->pair_contacts(), 0u) << "still in contact: lengthen the run";
    Vec3 p1{};
    for (const dem::Clump& c : sim->clumps) p1 += c.mass_kg * c.v;
    const double pscale = sim->clumps[0].mass_kg * 0.2;
    EXPECT_LT(tabor::norm(p1 - p0), 1e-12 * pscale);
    const Vec3 l1 = total_angular_momentum(*sim);
    // Exact up to round-off, not only to O(h²): each half kick adds h/2 Σ (x × F + τ) = 0 (pair
    // forces evaluated at one configuration, torques about the contact point), the drift keeps
    // x × MV, and the NO_SQUISH sub-steps keep q L_body.
    EXPECT_LT(tabor::norm(l1 - l0), 1e-11 * tabor::norm(l0));
    EXPECT_GT(tabor::norm(sim->clumps[1].angular_velocity() - w0), 0.05 * tabor::norm(w0));
}

// The Rayleigh step is that of the smallest member sphere (at the smallest volume-equivalent diameter).
TEST(ClumpEngine, RayleighStepUsesSmallestMember) {
    const dem::ClumpShape shape = dem::make_clump_shape("spheres", {{{0, 0, 0}, 1.0}, {{1.0, 0, 0}, 0.5}, {{0, 0.9, 0}, 0.3}});
    auto sim = clump_sim(shape, 80e-6);
    sim->species[0].size = dem::SizeDistribution::truncated_gaussian(80e-6, 10e-6, 60e-6, 100e-6);
    const double rmin = 60e-6 * shape.min_radius_ratio();
    // the smallest member's radius over d: 0.3 over the union's volume-equivalent diameter
    EXPECT_NEAR(shape.min_radius_ratio() / shape.max_radius_ratio(), 0.3, 1e-12);
    EXPECT_DOUBLE_EQ(sim->rayleigh_time_step(), contact::rayleigh_time_step(rmin, 1140.0, 3.4e9, 0.35));
    EXPECT_NEAR(sim->max_radius(), 100e-6 * shape.max_radius_ratio(), 1e-18);
}

// A checkpointed run continues bitwise identically (the clump state is part of the checkpoint),
// and removing one member removes its whole clump.
TEST(ClumpEngine, CheckpointRoundTripAndRemoval) {
    const double d = 60e-6;
    auto make = [&] {
        auto s = clump_sim(dem::make_clump_shape("triplet", dem::triplet_template(2.0)), d);
        s->gravity = {0, 0, -9.81};
        return s;
    };
    auto a = make();
    a->add_clump(0, d, {-0.7 * d, 0.1 * d, 0}, dem::axis_angle({0, 0, 1}, 0.4), {0.3, 0, 0}, {0, 0, 1000});
    a->add_particle(0, 0.5 * d, {0.0, 1.4 * d, 0}, {0, -0.2, 0});
    a->add_clump(0, d, {0.7 * d, -0.1 * d, 0}, dem::axis_angle({1, 1, 0}, 1.0), {-0.3, 0, 0}, {300, 0, 0});
    a->initialize();
    ASSERT_EQ(a->pair_contacts(), 0u);
    // run into the collision, then checkpoint mid-contact
    for (int k = 0; k < 200000 && a->pair_contacts() == 0; ++k) ASSERT_FALSE(a->advance().has_value());
    for (int k = 0; k < 50; ++k) ASSERT_FALSE(a->advance().has_value());
    ASSERT_GT(a->pair_contacts(), 0u);
    tabor::BinaryWriter w;
    a->save_state(w);
    auto b = make();
    b->add_clump(0, d, {0, 0, 0}, {}, {}, {});  // different content: load_state must replace it all
    tabor::BinaryReader r = tabor::BinaryReader::from_image(w.file_image("t", 1), "memory", "t", 1);
    b->load_state(r);
    for (int k = 0; k < 500; ++k) {
        ASSERT_FALSE(a->advance().has_value());
        ASSERT_FALSE(b->advance().has_value());
    }
    ASSERT_EQ(a->clumps.size(), b->clumps.size());
    for (std::size_t k = 0; k < a->clumps.size(); ++k) {
        EXPECT_EQ(a->clumps[k].x, b->clumps[k].x);
        EXPECT_EQ(a->clumps[k].angular_momentum_body, b->clumps[k].angular_momentum_body);
        EXPECT_EQ(a->clumps[k].q.w, b->clumps[k].q.w);
    }
    EXPECT_EQ(a->particles.x, b->particles.x);
    // removal: drop the middle member of the first clump → that clump (3 members) goes, the sphere
    // and the second clump stay, and the second clump's members are found again
    std::vector<char> keep(a->particles.size(), 1);
    keep[1] = 0;
    const std::uint64_t second_id = a->clumps[1].id;
    a->remove_particles(keep);
    ASSERT_EQ(a->clumps.size(), 1u);
    EXPECT_EQ(a->particles.size(), 4u);
    EXPECT_EQ(a->clumps[0].id, second_id);
    EXPECT_EQ(a->clumps[0].first, 1u);
    EXPECT_EQ(a->particles.id[a->clumps[0].first], second_id);
    for (std::uint32_t i = 1; i < 4; ++i) EXPECT_EQ(a->particles.clump[i], 0);
    EXPECT_EQ(a->particles.clump[0], -1);
    ASSERT_FALSE(a->advance().has_value());
}

// Kinetic energy and total mass count each clump once.
TEST(ClumpEngine, ObservablesCountTheBodyOnce) {
    const double d = 60e-6;
    auto sim = clump_sim(dem::make_clump_shape("pair", dem::pair_template(1.5)), d);
    sim->add_clump(0, d, {0, 0, 0}, {}, {0.1, 0, 0}, {});
    const double m = 1140.0 * M_PI / 6.0 * d * d * d;  // volume-equivalent diameter: V = π d³/6
    EXPECT_NEAR(sim->particles.total_mass() / m, 1.0, 1e-12);
    EXPECT_NEAR(sim->kinetic_energy() / (0.5 * m * 0.01), 1.0, 1e-12);
}

// A static factory fills a box with clumps: every clump's members are clear of the other clumps,
// the mass is that of the drawn volume-equivalent diameters, and orientations are random.
TEST(ClumpFactory, StaticFillWithRandomOrientations) {
    const double d = 60e-6;
    auto sim = clump_sim(dem::make_clump_shape("pair", dem::pair_template(1.8)), d);
    sim->species[0].size = dem::SizeDistribution::truncated_gaussian(60e-6, 8e-6, 45e-6, 75e-6);
    dem::Factory f;
    f.name = "fill";
    f.region.lo = {-0.8e-3, -0.8e-3, -0.8e-3};
    f.region.hi = {0.8e-3, 0.8e-3, 0.8e-3};
    f.target_count = 300;
    std::mt19937_64 rng(3);
    dem::run_static_factory(*sim, f, rng);
    ASSERT_EQ(sim->clumps.size(), 300u);
    EXPECT_EQ(sim->particles.size(), 600u);
    double mass = 0.0;
    Vec3 mean_axis_sq{};
    for (const dem::Clump& c : sim->clumps) {
        mass += c.mass_kg;
        EXPECT_NEAR(c.mass_kg, 1140.0 * M_PI / 6.0 * std::pow(c.diameter_m, 3), 1e-9 * c.mass_kg);
        const Vec3 a = dem::rotate(c.q, {1, 0, 0});
        mean_axis_sq += Vec3{a.x * a.x, a.y * a.y, a.z * a.z};
    }
    EXPECT_NEAR(mass / f.created_mass_kg, 1.0, 1e-12);
    // isotropic long axes: ⟨a_k²⟩ = 1/3 (standard error √(4/(45·300)) = 0.017; 5σ)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean_axis_sq[k] / 300.0, 1.0 / 3.0, 0.086);
    sim->initialize();
    for (std::size_t i = 0; i < sim->particles.size(); ++i)
        for (std::size_t j = i + 1; j < sim->particles.size(); ++j) {
            if (sim->particles.clump[i] == sim->particles.clump[j]) continue;
            ASSERT_GE(tabor::norm(sim->particles.x[i] - sim->particles.x[j]), sim->particles.radius_m[i] + sim->particles.radius_m[j]);
        }
    EXPECT_EQ(sim->pair_contacts(), 0u);
}

// A dynamic factory creates clumps at its rate; a clump that does not fit waits for the next step.
TEST(ClumpFactory, DynamicCreationAtRate) {
    const double d = 60e-6;
    auto sim = clump_sim(dem::make_clump_shape("triplet", dem::triplet_template(2.0)), d);
    sim->gravity = {0, 0, -9.81};
    dem::Factory f;
    f.name = "pour";
    f.dynamic = true;
    f.region.lo = {-0.5e-3, -0.5e-3, 0.5e-3};
    f.region.hi = {0.5e-3, 0.5e-3, 0.9e-3};
    f.target_count = 20;
    f.rate_per_s = 2e5;  // 20 clumps in 1e-4 s
    sim->initialize();
    std::mt19937_64 rng(5);
    std::size_t made = 0;
    while (sim->time < 2e-4 && !f.done) {
        made += dem::run_dynamic_factory(*sim, f, rng, sim->dt);
        ASSERT_FALSE(sim->advance().has_value());
    }
    EXPECT_TRUE(f.done);
    EXPECT_EQ(made, 20u);
    EXPECT_EQ(sim->clumps.size(), 20u);
    EXPECT_EQ(sim->particles.size(), 60u);
    EXPECT_GE(sim->time, 20.0 / f.rate_per_s * 0.99);  // not faster than the rate
}

namespace {
std::filesystem::path write_scenario(const std::string& name, const std::string& shape) {
    const auto dir = std::filesystem::temp_directory_path() / ("tabor_test_clumps_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto path = dir / (name + ".toml");
    std::ofstream(path) << R"([run]
seed = 1
[domain]
min_m = [0, 0, 0]
max_m = [1e-3, 1e-3, 2e-3]
[[materials]]
name = "pa6"
youngs_modulus_pa = 3.4e9
poisson_ratio = 0.35
density_kg_m3 = 1140
[[materials]]
name = "steel"
youngs_modulus_pa = 2e11
poisson_ratio = 0.3
[[species]]
name = "grain"
material = "pa6"
size_distribution = {kind = "mono", diameter_m = 6e-5}
)" << shape << R"(
[[geometries]]
name = "floor"
kind = "plane"
material = "steel"
point_m = [0, 0, 0]
normal = [0, 0, 1]
[[interactions]]
between = ["grain", "grain"]
normal_model = "hertz"
restitution = 0.5
sliding_friction = 0.5
rolling_friction = 0.0
[[interactions]]
between = ["grain", "floor"]
normal_model = "hertz"
restitution = 0.5
sliding_friction = 0.5
rolling_friction = 0.0
[[factories]]
name = "fill"
kind = "static"
species = "grain"
region = {kind = "box", min_m = [0, 0, 0.2e-3], max_m = [1e-3, 1e-3, 1.8e-3]}
count = 50
[output]
vtk = true
vtk_interval_s = 1e-5
[[stages]]
name = "fill"
max_duration_s = 2e-5
factories = ["fill"]
gravity_m_s2 = [0, 0, -9.81]
)";
    return path;
}
}  // namespace

TEST(ClumpScenario, ReadsShapesAndRefusesBadOnes) {
    {
        auto sc = dem::load_scenario(write_scenario("pair", "shape = {kind = \"pair\", aspect_ratio = 1.5}").string());
        ASSERT_TRUE(sc->sim.species[0].shape.is_clump());
        EXPECT_EQ(sc->sim.species[0].shape.members.size(), 2u);
    }
    {
        auto sc = dem::load_scenario(
            write_scenario("spheres", "shape = {kind = \"spheres\", spheres = [{offset = [0, 0, 0], radius = 1.0}, "
                                      "{offset = [1, 0, 0], radius = 0.5}], resolution = 200}")
                .string());
        EXPECT_EQ(sc->sim.species[0].shape.members.size(), 2u);
    }
    auto error_of = [](const std::string& name, const std::string& shape) {
        try {
            dem::load_scenario(write_scenario(name, shape).string());
        } catch (const tabor::ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string bad_ar = error_of("bad_ar", "shape = {kind = \"pair\", aspect_ratio = 2.5}");
    EXPECT_NE(bad_ar.find("bad_ar.toml:"), std::string::npos) << bad_ar;
    EXPECT_NE(bad_ar.find("aspect_ratio"), std::string::npos) << bad_ar;
    const std::string typo = error_of("typo", "shape = {kind = \"pair\", aspect = 1.5}");
    EXPECT_NE(typo.find("aspect"), std::string::npos) << typo;
    const std::string apart = error_of("apart", "shape = {kind = \"spheres\", spheres = [{offset = [0, 0, 0], radius = 1.0}, "
                                                "{offset = [3, 0, 0], radius = 1.0}]}");
    EXPECT_NE(apart.find("does not overlap"), std::string::npos) << apart;
}

namespace {
using tabor::test::run_file;
std::string slurp(const std::filesystem::path& p) { return tabor::test::read_file(p); }
}  // namespace

// A scenario of pair clumps through the runner: ParaView files carry the clump poses (clumps.pvd,
// one point per clump with its principal axes) and the member spheres (body_id); a run stopped
// and restarted from its checkpoint ends bitwise identical to an uninterrupted one, and one and
// two threads agree.
TEST(ClumpScenario, ParaViewOutputAndRestartBitwise) {
    const auto file = write_scenario("run", "shape = {kind = \"pair\", aspect_ratio = 1.5, resolution = 200}");
    const auto dir = file.parent_path() / "runs";
    std::filesystem::remove_all(dir);
    const auto a = run_file(file, dir / "a", 2);
    ASSERT_EQ(a.status, dem::RunStatus::finished) << a.message;
    ASSERT_TRUE(std::filesystem::exists(dir / "a" / "clumps.pvd"));
    const std::string pvd = slurp(dir / "a" / "clumps.pvd");
    EXPECT_NE(pvd.find("clumps_000000.vtu"), std::string::npos);
    const std::string vtu = slurp(dir / "a" / "vtk" / "clumps_000001.vtu");
    EXPECT_NE(vtu.find("NumberOfPoints=\"50\""), std::string::npos);
    for (const char* name : {"axis_1", "axis_3", "q_w", "angular_velocity_rad_s", "volume_equivalent_diameter_m"})
        EXPECT_NE(vtu.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
    const std::string pv = slurp(dir / "a" / "vtk" / "particles_000001.vtu");
    EXPECT_NE(pv.find("NumberOfPoints=\"100\""), std::string::npos);
    EXPECT_NE(pv.find("Name=\"body_id\""), std::string::npos);
    const auto b1 = run_file(file, dir / "b", 2, 1000);
    ASSERT_EQ(b1.status, dem::RunStatus::step_limit) << b1.message;
    std::filesystem::copy_file(dir / "b" / "checkpoint.tabor", dir / "b.ckp");
    const auto b2 = run_file(file, dir / "b", 2, 0, (dir / "b.ckp").string());
    ASSERT_EQ(b2.status, dem::RunStatus::finished) << b2.message;
    EXPECT_TRUE(slurp(dir / "a" / "checkpoint.tabor") == slurp(dir / "b" / "checkpoint.tabor")) << "restarted run differs";
    ASSERT_EQ(run_file(file, dir / "c", 1).status, dem::RunStatus::finished);
    EXPECT_TRUE(slurp(dir / "a" / "checkpoint.tabor") == slurp(dir / "c" / "checkpoint.tabor")) << "1 and 2 threads differ";
    std::filesystem::remove_all(dir);
}

// The particle_count stop counts bodies, as the factory's `count` does: 50 pair clumps (100 member
// spheres) meet at_least = 50 and not at_least = 60 (which a count of spheres would have met).
TEST(ClumpScenario, ParticleCountStopCountsBodies) {
    const auto file = write_scenario("count", "shape = {kind = \"pair\", aspect_ratio = 1.5, resolution = 200}");
    for (int at_least : {50, 60}) {
        auto sc = dem::load_scenario(file.string(), {"stages.0.stop=[{kind = \"particle_count\", at_least = " + std::to_string(at_least) + "}]"});
        dem::RunOptions o;
        o.out_dir = file.parent_path() / ("count_" + std::to_string(at_least));
        o.quiet = true;
        const dem::RunResult r = dem::run_scenario(*sc, o);
        ASSERT_EQ(r.status, dem::RunStatus::finished) << r.message;
        EXPECT_EQ(sc->sim.clumps.size(), 50u);
        const std::string summary = slurp(o.out_dir / "summary.json");
        const bool by_count = summary.find("particles >= " + std::to_string(at_least)) != std::string::npos;
        EXPECT_EQ(by_count, at_least == 50) << summary.substr(0, 2000);
        std::filesystem::remove_all(o.out_dir);
    }
}

// Solid volume of clumps: the members of a pair overlap, so Σ (4/3)π r³ over them exceeds the
// body's volume π d³/6 (d: the volume-equivalent diameter); the weights of
// dem::solid_volume_weights count the union once (uniaxial porosity, spreading packing). A free
// sphere beside it keeps weight 1.
TEST(ClumpEngine, SolidVolumeCountsTheUnionOnce) {
    const double d = 60e-6;
    auto sim = clump_sim(dem::make_clump_shape("pair", dem::pair_template(1.5)), d);
    sim->species.push_back({"s", pa6(), dem::SizeDistribution::mono(d)});
    sim->table = dem::InteractionTable({pa6(), pa6()}, {});
    sim->add_clump(0, d, {0, 0, 0}, dem::axis_angle({0, 1, 0}, 0.3));
    sim->add_particle(1, 0.5 * d, {3 * d, 0, 0});
    double members = 0.0;
    for (std::size_t i = 0; i < 2; ++i) members += 4.0 / 3.0 * std::numbers::pi * std::pow(sim->particles.radius_m[i], 3);
    const double body = std::numbers::pi / 6.0 * d * d * d;
    ASSERT_GT(members, 1.05 * body) << "the pair's members must overlap for this test to mean anything";
    const std::vector<double> w = dem::solid_volume_weights(*sim);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_NEAR(w[0], body / members, 1e-15);
    EXPECT_EQ(w[2], 1.0);
    EXPECT_NEAR(dem::solid_volume_m3(*sim), 2.0 * body, 1e-12 * body);
}
