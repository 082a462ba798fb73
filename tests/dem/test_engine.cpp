// Engine-level tests: contact history across neighbour-list rebuilds, failure diagnosis,
// determinism, restart bitwise identity, and a settled bed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/fixtures.hpp"
#include "support/run_file.hpp"
#include "support/two_body.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/dem/scenario.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {

std::filesystem::path temp_dir(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("tabor_test_engine_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

using tabor::test::read_file;

/// Two adhering PA6 spheres (JKR, w = 0.1 J/m²) at their zero-load overlap, sliding slowly against
/// each other along y, the pair drifting along z with `drift_m_s` through a periodic box.
std::unique_ptr<dem::Simulation> adhering_pair(double drift_m_s) {
    auto sim = std::make_unique<dem::Simulation>();
    dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0};
    const double r = 27.5e-6;
    sim->species.push_back({"p", pa6, dem::SizeDistribution::mono(2 * r)});
    sim->domain.lo = {-1e-3, -1e-3, 0.0};
    sim->domain.hi = {1e-3, 1e-3, 0.4e-3};
    sim->domain.periodic[2] = true;
    dem::Interaction in;
    in.normal = dem::NormalModel::jkr_hysteretic;
    in.work_of_adhesion_j_m2 = 0.1;
    in.restitution = 0.5;
    in.sliding_friction = 0.5;
    in.rolling_friction = 0.0;
    sim->table = dem::InteractionTable({pa6}, {});
    sim->table.set_pair(0, 0, in);
    sim->timestep_fraction = 0.2;
    const double es = contact::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35);
    const double a0 = contact::jkr_zero_load_contact_radius(0.1, es, 0.5 * r);
    const double d0 = a0 * a0 / (3.0 * 0.5 * r);  // zero-load overlap (PHYSICS_NOTES: δ = a0²/(3R*))
    sim->add_particle(0, r, {-r + 0.5 * d0, 0, 0.2e-3}, {0, 0.5e-3, drift_m_s});
    sim->add_particle(0, r, {r - 0.5 * d0, 0, 0.2e-3}, {0, -0.5e-3, drift_m_s});
    // form the contact: the hysteretic law needs a first touch (δ ≥ 0), which the start overlap is
    sim->initialize();
    return sim;
}

}  // namespace

// A sliding (here: sticking, spring loaded) contact keeps its tangential spring when the
// neighbour list is rebuilt: the same pair drifting through a periodic box (rebuilds every few
// steps) must produce the same spring as the pair at rest (no rebuild). Without the carry-over the
// spring would restart from zero at every rebuild.
TEST(ContactHistory, SpringSurvivesNeighbourRebuilds) {
    auto still = adhering_pair(0.0);
    auto moving = adhering_pair(20.0);
    const std::size_t builds0 = moving->neighbors.build_count();
    double max_spring = 0.0, max_diff = 0.0;
    for (int s = 0; s < 300; ++s) {
        ASSERT_FALSE(still->advance());
        ASSERT_FALSE(moving->advance());
        ASSERT_EQ(still->neighbors.pair_count(), 1u);
        ASSERT_EQ(moving->neighbors.pair_count(), 1u);
        const Vec3 xs = still->neighbor_list().history[0].tangential_displacement_m;
        const Vec3 xm = moving->neighbor_list().history[0].tangential_displacement_m;
        max_spring = std::max(max_spring, tabor::norm(xs));
        max_diff = std::max(max_diff, tabor::norm(xs - xm));
    }
    EXPECT_GT(moving->neighbors.build_count() - builds0, 20u) << "the drift must force rebuilds";
    EXPECT_EQ(still->neighbors.build_count(), 1u);
    // the spring is loaded (sliding at 1 mm/s for ~5 µs stretches it by up to ~1e-10 m)
    ASSERT_GT(max_spring, 1e-11) << "the spring must be loaded for the test to mean anything";
    EXPECT_LT(max_diff, 1e-6 * max_spring);
    EXPECT_EQ(moving->neighbor_list().history[0].touching, 1u);
    // relative motion identical too (Galilean invariance of the contact law)
    const Vec3 rs = still->particles.v[0] - still->particles.v[1];
    const Vec3 rm = moving->particles.v[0] - moving->particles.v[1];
    EXPECT_LT(tabor::norm(rs - rm), 1e-6 * tabor::norm(rs) + 1e-12);
}

// The neighbour list itself: a pair's history is found again by particle identity after
// particles are added in front of it and removed around it.
TEST(ContactHistory, KeyedByParticleIdentity) {
    dem::Particles p;
    dem::Domain d;
    d.lo = {-1, -1, -1};
    d.hi = {1, 1, 1};
    p.add(10, 0, 0.1, 1000, {0, 0, 0});
    p.add(11, 0, 0.1, 1000, {0.19, 0, 0});
    p.add(12, 0, 0.1, 1000, {0.5, 0.5, 0.5});
    dem::NeighborList nl;
    nl.build(p, d, 0.0, 0.02);
    ASSERT_EQ(nl.pair_count(), 1u);
    nl.history[0].tangential_displacement_m = {1, 2, 3};
    // remove particle 12, add 13 next to 10 and 11
    std::vector<char> keep = {1, 1, 0};
    p.compact(keep);
    p.add(13, 0, 0.1, 1000, {0.0, 0.19, 0});
    nl.build(p, d, 0.0, 0.02);
    ASSERT_EQ(nl.pair_count(), 2u);  // 10–11 and 10–13 are within 0.2 + 0.02 m; 11–13 (0.269 m) is not
    int found = 0;
    for (std::size_t k = 0; k < nl.pair_count(); ++k) {
        if (nl.id_i[k] == 10 && nl.id_j[k] == 11) {
            EXPECT_EQ(nl.history[k].tangential_displacement_m, (Vec3{1, 2, 3}));
            ++found;
        } else {
            EXPECT_EQ(nl.history[k].tangential_displacement_m, (Vec3{0, 0, 0}));
        }
    }
    EXPECT_EQ(found, 1);
}

// A non-finite state stops the run with a diagnosis naming the particle, where it is and what it touches.
TEST(Diagnosis, NonFiniteVelocityAndLeavingTheDomain) {
    auto sim = adhering_pair(0.0);
    sim->particles.v[1].y = std::nan("");
    auto d = sim->advance();
    ASSERT_TRUE(d.has_value());
    EXPECT_NE(d->message.find("non-finite"), std::string::npos) << d->message;
    EXPECT_NE(d->message.find("particle 1 "), std::string::npos) << d->message;
    EXPECT_NE(d->message.find("non-finite position"), std::string::npos) << d->message;
    EXPECT_NE(d->message.find("in contact with: particle 0"), std::string::npos) << d->message;

    auto sim2 = adhering_pair(0.0);
    sim2->particles.v[0].x = -1e4;  // leaves through the non-periodic x face within a few steps
    std::optional<dem::Diagnosis> d2;
    for (int s = 0; s < 100 && !d2; ++s) d2 = sim2->advance();
    ASSERT_TRUE(d2.has_value());
    EXPECT_NE(d2->message.find("left the domain"), std::string::npos) << d2->message;
    EXPECT_EQ(d2->particle_id, 0u);
}

namespace {

/// A small two-stage scenario exercising a dynamic factory (random numbers), a static factory, a
/// moving lid, an interaction switch, JKR with rolling resistance type C, walls and periodicity.
const std::string kScenario = tabor::test::fixture_text("restart_check.toml");

std::filesystem::path write_scenario(const std::filesystem::path& dir) {
    const auto f = dir / "scenario.toml";
    std::ofstream(f) << kScenario;
    return f;
}

dem::RunResult run(const std::filesystem::path& file, const std::filesystem::path& out, int threads, std::uint64_t max_steps = 0,
                   const std::string& restart = "") {
    return tabor::test::run_file(file, out, threads, max_steps, restart);
}

}  // namespace

// Restart round trip: a run stopped after 1234 steps (mid-stage, mid-factory) and continued from its
// checkpoint ends with a checkpoint and a time series identical byte for byte to an uninterrupted run.
TEST(Restart, BitwiseIdenticalToUninterruptedRun) {
    const auto dir = temp_dir("restart");
    const auto file = write_scenario(dir);
    const auto a = run(file, dir / "a", 2);
    ASSERT_EQ(a.status, dem::RunStatus::finished) << a.message;
    const auto b1 = run(file, dir / "b", 2, 1234);
    ASSERT_EQ(b1.status, dem::RunStatus::step_limit) << b1.message;
    EXPECT_FALSE(std::filesystem::exists(dir / "b" / "summary.json")) << "no summary for an unfinished run";
    // continue from a copy, as a user restarting from a saved checkpoint would
    std::filesystem::copy_file(dir / "b" / "checkpoint.tabor", dir / "b.ckp");
    const auto b2 = run(file, dir / "b", 2, 0, (dir / "b.ckp").string());
    ASSERT_EQ(b2.status, dem::RunStatus::finished) << b2.message;
    const std::string ca = read_file(dir / "a" / "checkpoint.tabor"), cb = read_file(dir / "b" / "checkpoint.tabor");
    ASSERT_GT(ca.size(), 1000u);
    EXPECT_TRUE(ca == cb) << "final checkpoints differ";
    EXPECT_TRUE(read_file(dir / "a" / "timeseries.csv") == read_file(dir / "b" / "timeseries.csv"));
    EXPECT_TRUE(read_file(dir / "a" / "particles.pvd") == read_file(dir / "b" / "particles.pvd"));
    // the run sorts its particles in space (the default), so this is also the sorted restart check
    const std::string summary = read_file(dir / "a" / "summary.json");
    EXPECT_NE(summary.find("\"spatial_sort\": true"), std::string::npos);
    EXPECT_EQ(summary.find("\"spatial_sorts\": 0,"), std::string::npos) << "the sort never reordered the particles";
    std::filesystem::remove_all(dir);
}

// Same seed and thread count: bitwise-identical results. (The force gather is in a fixed per-particle
// order, so even 1 and 2 threads agree; the promise is only for equal thread counts.)
TEST(Determinism, SameSeedSameThreadsBitwise) {
    const auto dir = temp_dir("determinism");
    const auto file = write_scenario(dir);
    ASSERT_EQ(run(file, dir / "a", 2).status, dem::RunStatus::finished);
    ASSERT_EQ(run(file, dir / "b", 2).status, dem::RunStatus::finished);
    ASSERT_EQ(run(file, dir / "c", 1).status, dem::RunStatus::finished);
    EXPECT_TRUE(read_file(dir / "a" / "checkpoint.tabor") == read_file(dir / "b" / "checkpoint.tabor"));
    EXPECT_TRUE(read_file(dir / "a" / "checkpoint.tabor") == read_file(dir / "c" / "checkpoint.tabor"))
        << "1 and 2 threads differ (allowed by the promise, but not expected by the design)";
    std::filesystem::remove_all(dir);
}

// A corrupt checkpoint, or one from different input, is refused with a clear message.
TEST(Restart, RefusesCorruptOrForeignCheckpoint) {
    const auto dir = temp_dir("badckp");
    const auto file = write_scenario(dir);
    ASSERT_EQ(run(file, dir / "a", 2, 300).status, dem::RunStatus::step_limit);
    std::string bytes = read_file(dir / "a" / "checkpoint.tabor");
    bytes[bytes.size() / 2] ^= 0x5a;
    std::ofstream(dir / "corrupt.ckp", std::ios::binary) << bytes;
    try {
        run(file, dir / "x", 2, 0, (dir / "corrupt.ckp").string());
        FAIL() << "corrupt checkpoint accepted";
    } catch (const tabor::CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    }
    auto sc = dem::load_scenario(file.string(), {"stages.1.max_duration_s=5e-4"});
    dem::RunOptions o;
    o.out_dir = dir / "y";
    o.restart_file = (dir / "a" / "checkpoint.tabor").string();
    o.quiet = true;
    try {
        dem::run_scenario(*sc, o);
        FAIL() << "checkpoint of a different input accepted";
    } catch (const tabor::CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find("different input"), std::string::npos) << e.what();
    }
    std::filesystem::remove_all(dir);
}

// A small bed settles under gravity: reaches rest (the kinetic-energy stop fires before the time
// guard), mass is conserved, no particle leaves the domain. 500 PA6 particles of 0.8–1.2 mm (mm
// size keeps the run to seconds: the Rayleigh step scales with the radius).
TEST(SettledBed, ReachesRestConservesMass) {
    const auto dir = temp_dir("bed");
    std::string text = kScenario;
    // one stage: static fill of 500 particles, settle until at rest
    const auto fill = text.find("[[factories]]");
    text = text.substr(0, fill) + R"(
[[factories]]
name = "fill"
kind = "static"
species = "powder"
region = { kind = "box", min_m = [0.0, 0.0, 0.0], max_m = [10e-3, 10e-3, 11e-3] }
count = 500
initial_velocity_m_s = [0.0, 0.0, -0.3]

[[stages]]
name = "settle"
gravity_m_s2 = [0.0, 0.0, -9.81]
factories = ["fill"]
max_duration_s = 0.4
stop = [{ kind = "kinetic_energy", part = "translational", below_j = 1e-11, after_s = 0.02 }]
)";
    auto replace = [&](const std::string& a, const std::string& b) { text.replace(text.find(a), a.size(), b); };
    replace("max_m = [6e-3, 6e-3, 12e-3]", "max_m = [10e-3, 10e-3, 16e-3]");
    replace("centre_m = [3e-3, 3e-3, 11e-3]", "centre_m = [5e-3, 5e-3, 15.5e-3]");
    replace("timestep_s = 2e-7", "timestep_fraction_of_rayleigh = 0.4");
    replace("vtk_interval_s = 2e-4", "vtk_interval_s = 0.0");
    replace("checkpoint_interval_s = 1e-4", "checkpoint_interval_s = 0.0");
    replace("timeseries_interval_s = 2e-5", "timeseries_interval_s = 1e-3");
    std::ofstream(dir / "bed.toml") << text;
    auto sc = dem::load_scenario((dir / "bed.toml").string());
    dem::RunOptions o;
    o.out_dir = dir / "out";
    o.quiet = true;
    const auto r = dem::run_scenario(*sc, o);
    ASSERT_EQ(r.status, dem::RunStatus::finished) << r.message;
    const std::string summary = read_file(dir / "out" / "summary.json");
    // at rest: translational kinetic energy below 1e-11 J (an rms speed of ~0.25 mm/s for 0.3 g of powder);
    // the rotational part is not asked for, since spin about a contact normal meets no resistance
    EXPECT_NE(summary.find("translational kinetic energy <= 1e-11 J"), std::string::npos) << "the bed did not come to rest within 0.4 s";
    EXPECT_EQ(sc->sim.particles.size(), 500u);
    EXPECT_NEAR(sc->sim.particles.total_mass() / sc->factories[0].created_mass_kg, 1.0, 1e-12);
    EXPECT_FALSE(sc->sim.check_state().has_value());
    double zmax = 0, zmin = 1;
    for (std::size_t i = 0; i < sc->sim.particles.size(); ++i) {
        zmax = std::max(zmax, sc->sim.particles.x[i].z);
        zmin = std::min(zmin, sc->sim.particles.x[i].z - sc->sim.particles.radius_m[i]);
    }
    EXPECT_GT(zmin, -0.05e-3) << "a particle sank through the floor";
    // 500 particles of ~1 mm on 1 cm²: a bed ~4–6 mm deep (solid fraction 0.5–0.65), nothing left floating
    EXPECT_LT(zmax, 8e-3);
    std::printf("settled at t = %.4g s, bed top %.3g mm, %zu pair contacts (%.2f per particle)\n", sc->sim.time, zmax * 1e3,
                sc->sim.pair_contacts(), 2.0 * sc->sim.pair_contacts() / 500.0);
    std::filesystem::remove_all(dir);
}

// The contact history caches the JKR δ_c of its pair (contact_force.hpp). A stage that changes the
// work of adhesion must drop that cache (Simulation::invalidate_contact_law_caches, called by the
// runner at a stage's interaction switches). Two PA6 spheres (R = 27.5 µm) with EDEM's JKR V1 at a
// gap d between the two laws' δ_c: δ_c(w = 4e-2) < d < δ_c(w = 4e-3) < 0 (δ_c from
// contact::jkr_critical_overlap), so they attract under the strong law and are apart under the weak.
// Without the invalidation the stale δ_c keeps them attracting: the test tells the two apart.
TEST(ContactHistory, StageChangeOfAdhesionDropsTheCachedCriticalOverlap) {
    const dem::Material pa6{"pa6", 3.4e9, 0.35, 1140.0};
    const double r = 27.5e-6;
    const double es = tabor::contact::effective_modulus(3.4e9, 0.35, 3.4e9, 0.35);
    const double dc_strong = tabor::contact::jkr_critical_overlap(4e-2, es, 0.5 * r);
    const double dc_weak = tabor::contact::jkr_critical_overlap(4e-3, es, 0.5 * r);
    ASSERT_LT(dc_strong, dc_weak);
    const double d = dc_weak + 0.1 * (dc_strong - dc_weak);  // the overlap (negative: a gap), 1.36 δ_c(weak)
    dem::Interaction strong;
    strong.normal = dem::NormalModel::jkr_edem_v1;
    strong.work_of_adhesion_j_m2 = 4e-2;
    strong.sliding_friction = 0.0;
    strong.rolling_friction = 0.0;
    dem::Interaction weak = strong;
    weak.work_of_adhesion_j_m2 = 4e-3;
    for (bool invalidate : {true, false}) {
        auto sim = tabor::test::make_pair_collision({r, pa6}, {r, pa6}, strong, 0.0, 0.1, -d);
        ASSERT_EQ(sim->pair_contacts(), 1u);  // attracted under the strong law
        // a far larger sphere widens the global interaction range (set by the largest R*), so the
        // pair stays in range and only its own δ_c decides, as in a polydisperse bed
        sim->add_particle(1, 8.0 * r, {0.0, 40.0 * r, 0.0});
        for (std::size_t i = 0; i < 2; ++i)
            for (std::size_t j = 0; j < 2; ++j) sim->table.set_pair(i, j, weak);
        sim->refresh_interaction_ranges();
        if (invalidate) sim->invalidate_contact_law_caches();
        sim->compute_forces();
        // with the cache dropped the weak law separates them; a stale δ_c would keep them attracting
        EXPECT_EQ(sim->pair_contacts(), invalidate ? 0u : 1u) << (invalidate ? "invalidated" : "stale cache");
    }
}
