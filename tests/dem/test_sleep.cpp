// Sleeping settled particles (Simulation::Sleep), an accelerator that is off by default.
// What can be checked exactly is checked exactly:
//  * a particle that sleeps exactly at rest (v = ω = F = τ = 0) and is woken by a mover goes on
//    bitwise as without sleeping (the skipped steps were identities, the missed half kick is
//    given back on waking): the reference is the same run with sleeping off;
//  * sleeping keeps the run deterministic: a checkpoint restart and 1 vs 2 threads are bitwise
//    equal to the uninterrupted one-thread run;
//  * a free particle under gravity cannot fall asleep (g after_s > 2 speed_m_s);
// and what sleeping approximates is checked against a balance that holds at rest whatever the
// state: the floor of a settled bed carries its weight (Σ m g, to 1 %) when the whole bed sleeps
// (wall contacts are evaluated for sleepers too, their overlaps frozen), at a sleep speed low
// enough (1e-7 m/s) that freezing cannot cost more than that (the bound is in the test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "support/fixtures.hpp"
#include "tabor/core/binary_io.hpp"
#include "tabor/dem/geometry.hpp"
#include "tabor/dem/simulation.hpp"
#include "support/bitwise.hpp"
#include "support/lattice_laws.hpp"
#include "support/pyramid_bed.hpp"
#include "support/run_file.hpp"

using namespace tabor;
using tabor::Vec3;
using test::expect_same_state;
using test::same_bytes;

namespace {

const dem::Material& kPa6 = test::kPa6Soft;

/// Two layers of spheres (R = 35 µm) on a floor, periodic in x and y: a square layer (lattice
/// 70 µm, neighbours just touching) 0.1 µm above the floor and a second layer in its hollows
/// (each sphere on four, touching: R√2 higher), a stable packing; `cells` × `cells` spheres a
/// layer. It drops 0.1 µm, adheres and rings down under gravity. (Two more layers of each kind
/// did not come to rest within 20 000 steps: speeds stayed near 3e-4 m/s.)
std::unique_ptr<dem::Simulation> pyramid_bed(bool sleep, int cells = 8) {
    auto sim = std::make_unique<dem::Simulation>();
    test::add_pyramid_bed(*sim, cells);
    sim->timestep_fraction = 0.2;
    dem::Interaction pp = test::adhesive_pair(), pw = test::hertz_wall();
    // Rings down to ~1e-13 m/s within 10 000 steps. Not with type A rolling resistance (μr = 0.1)
    // and sliding friction together under the default slip rule: speeds then grow to 2 cm/s in
    // 35 000 steps, energy that rule makes (test_slip_rule.cpp); sleeping is about rest.
    pp.restitution = pw.restitution = 0.1;
    pp.work_of_adhesion_j_m2 = 0.002;
    pp.rolling_friction = pw.rolling_friction = 0.0;
    sim->table.set_pair(0, 0, pp);
    sim->table.set_wall(0, 0, pw);
    sim->gravity = {0, 0, -9.81};
    sim->sleep.enabled = sleep;
    sim->initialize();
    return sim;
}

}  // namespace

// Gravity off: 5 × 5 spheres at rest with 2 µm gaps (no contact, no force: exactly at rest), and a
// projectile at 0.3 m/s that runs into the first row, whose spheres then hit the next ones. The
// sleep speed is far below anything a touched sphere reaches (1e-12 m/s), so only spheres exactly
// at rest sleep; each wakes when the cascade reaches it. The run must equal the one without
// sleeping bit for bit, and must have had sleepers and wakings.
TEST(Sleep, ExactRestSleepersGoOnBitwiseAsWithoutSleeping) {
    auto make = [](bool sleep) {
        auto sim = std::make_unique<dem::Simulation>();
        sim->species.push_back({"sphere", kPa6, dem::SizeDistribution::mono(60e-6)});
        sim->domain.lo = {-1e-3, -1e-3, -1e-3};
        sim->domain.hi = {1e-3, 1e-3, 1e-3};
        sim->table = dem::InteractionTable({kPa6}, {});
        sim->table.set_pair(0, 0, test::adhesive_pair());
        sim->timestep_fraction = 0.2;
        sim->sleep.enabled = sleep;
        sim->sleep.speed_m_s = 1e-12;
        sim->sleep.after_s = 1e-12;  // one step
        const double a = 62e-6;
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 5; ++i) sim->add_particle(0, 30e-6, Vec3{i * a, (j - 2) * a, 0.0});
        sim->add_particle(0, 30e-6, Vec3{-80e-6, 1e-6, 0.0}, Vec3{0.3, 0.0, 0.0});
        sim->initialize();
        return sim;
    };
    auto ref = make(false);
    auto sim = make(true);
    std::size_t max_asleep = 0, wakings = 0;
    for (int s = 0; s < 6000; ++s) {
        ASSERT_FALSE(ref->advance());
        const std::size_t before = sim->asleep_count();
        ASSERT_FALSE(sim->advance());
        max_asleep = std::max(max_asleep, sim->asleep_count());
        if (sim->asleep_count() < before) wakings += before - sim->asleep_count();
    }
    std::printf("asleep at most %zu, wakings %zu, pair contacts at the end %zu\n", max_asleep, wakings, ref->pair_contacts());
    EXPECT_EQ(max_asleep, 25u) << "every target sphere sat exactly at rest";
    EXPECT_GE(wakings, 5u) << "the cascade must have woken sleepers";
    EXPECT_GT(ref->pair_contacts(), 0u);
    expect_same_state(*sim, *ref, "sleep on vs off");
}

// A free particle under gravity passes through zero speed (here it starts at rest) but cannot
// stay below speed_m_s for after_s: g after_s = 4.9e-4 m/s > 2 × 1e-4 m/s with the defaults.
TEST(Sleep, FreeFallNeverSleeps) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"sphere", kPa6, dem::SizeDistribution::mono(60e-6)});
    sim->domain.lo = {-1e-3, -1e-3, -1e-3};
    sim->domain.hi = {1e-3, 1e-3, 1e-3};
    sim->gravity = {0, 0, -9.81};
    sim->sleep.enabled = true;
    sim->add_particle(0, 30e-6, Vec3{0, 0, 0}, Vec3{0, 0, 1e-4});  // rises, stops, falls
    sim->initialize();
    ASSERT_GT(9.81 * sim->sleep.after_s, 2.0 * sim->sleep.speed_m_s);
    const int steps = static_cast<int>(3.0 * sim->sleep.after_s / sim->dt);
    for (int s = 0; s < steps; ++s) {
        ASSERT_FALSE(sim->advance());
        ASSERT_EQ(sim->asleep_count(), 0u) << "step " << s;
    }
    EXPECT_LT(sim->particles.v[0].z, -1e-4);  // it did pass through rest and fall
}

// A settled bed: it falls asleep, and the floor still carries the bed's weight within 1 % (at rest
// the floor load is Σ m g whatever the packing; sleepers' wall contacts are evaluated with their
// frozen overlaps). The same balance holds without sleeping (the reference of the balance, not of
// the state). What freezing costs: a particle that stayed slower than v_s for a window of several
// contact periods oscillates with an amplitude below v_s/ω, so its frozen contact force is off by
// less than m ω v_s; for the floor contacts here (ω ≈ 4e5 rad/s for one sphere on the floor under
// its weight, higher under the second layer) that bounds the load error by ω v_s / g ≈ 0.4–1 % of
// the weight at v_s = 1e-7 m/s, which this test uses. The default v_s = 1e-4 m/s does not bound it
// usefully (measured on this bed: 2 % low; docs/performance.md).
TEST(Sleep, SettledBedSleepsAndTheFloorCarriesItsWeight) {
    for (bool sleep : {false, true}) {
        auto sim = pyramid_bed(sleep);
        sim->sleep.speed_m_s = 1e-7;
        double weight = 0.0;
        for (double m : sim->particles.mass_kg) weight += m * 9.81;
        const int steps = 20000;  // 1.4 ms: the bed has stopped ringing (speeds ~1e-13 m/s from step 10 000)
        for (int s = 0; s < steps; ++s) {
            ASSERT_FALSE(sim->advance()) << "step " << s;
        }
        const double load = sim->geometries[0]->force().z;
        std::printf("sleep %s: floor load %.6g N, weight %.6g N, asleep %zu of %zu\n", sleep ? "on" : "off", -load, weight,
                    sim->asleep_count(), sim->particles.size());
        EXPECT_NEAR(-load, weight, 0.01 * weight) << (sleep ? "sleep on" : "sleep off");
        if (sleep) {
            EXPECT_GT(sim->asleep_count(), sim->particles.size() / 2) << "a settled bed must mostly sleep";
            // sleepers do not move
            std::vector<Vec3> x = sim->particles.x;
            std::vector<std::uint8_t> asleep = sim->particles.asleep;
            for (int s = 0; s < 100; ++s) ASSERT_FALSE(sim->advance());
            for (std::size_t i = 0; i < x.size(); ++i)
                if (asleep[i] && sim->particles.asleep[i]) {
                    EXPECT_EQ(std::memcmp(&x[i], &sim->particles.x[i], sizeof(Vec3)), 0) << i;
                }
        }
    }
}

// With sleepers: a checkpoint restart and 2 threads give bitwise the uninterrupted one-thread run
// (the asleep flags and calm counters are in the checkpoint, the pairs' contact status in the
// histories; the wake and sleep decisions are taken serially).
TEST(Sleep, RestartAndThreadsAreBitwiseWithSleepers) {
    constexpr int kFirst = 20000, kSecond = 3000;
#ifdef _OPENMP
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
#endif
    auto ref = pyramid_bed(true, 16);
    for (int s = 0; s < kFirst; ++s) ASSERT_FALSE(ref->advance());
    std::printf("asleep at the checkpoint: %zu of %zu\n", ref->asleep_count(), ref->particles.size());
    ASSERT_GT(ref->asleep_count(), 0u) << "the test needs sleepers at the checkpoint";
    tabor::BinaryWriter w;
    ref->save_state(w);
    const std::vector<std::byte> image = w.file_image("tabor-test", 1);
    // a mover dropped on the bed wakes part of it in the second leg
    auto drop = [](dem::Simulation& s) {
        s.add_particle(0, 35e-6, Vec3{560e-6, 560e-6, 0.17e-3}, Vec3{0, 0, -0.3});
    };
    auto restarted = pyramid_bed(true, 16);
    tabor::BinaryReader r = tabor::BinaryReader::from_image(image, "test", "tabor-test", 1);
    restarted->load_state(r);
    drop(*ref);
    drop(*restarted);
    const std::size_t at_checkpoint = ref->asleep_count();
    std::size_t fewest = at_checkpoint;
    for (int s = 0; s < kSecond; ++s) {
        ASSERT_FALSE(ref->advance());
        ASSERT_FALSE(restarted->advance());
        fewest = std::min(fewest, ref->asleep_count());
    }
    std::printf("asleep: %zu at the checkpoint, fewest %zu after the drop\n", at_checkpoint, fewest);
    EXPECT_LT(fewest, at_checkpoint) << "the dropped sphere must wake sleepers";
    expect_same_state(*restarted, *ref, "restart");
    EXPECT_TRUE(same_bytes(restarted->particles.asleep, ref->particles.asleep));
#ifdef _OPENMP
    omp_set_num_threads(2);
    auto two = pyramid_bed(true, 16);
    for (int s = 0; s < kFirst; ++s) ASSERT_FALSE(two->advance());
    drop(*two);
    for (int s = 0; s < kSecond; ++s) ASSERT_FALSE(two->advance());
    ASSERT_GT(two->inner_pair_count(), static_cast<std::size_t>(dem::Simulation::kParallelMin)) << "the bed must take the parallel path";
    expect_same_state(*two, *ref, "2 threads");
    EXPECT_TRUE(same_bytes(two->particles.asleep, ref->particles.asleep));
    omp_set_num_threads(saved);
#endif
}

// Through the runner: with [run.sleep] on, the time series gains a last column `asleep` and the
// summary a `sleep` block; spheres of a static fill in zero gravity sit exactly at rest, so all of
// them sleep (the count is known); and a run stopped and restarted from its checkpoint writes the
// same time series byte for byte as the uninterrupted one.
TEST(Sleep, RunnerReportsSleepersAndRestartsBitwise) {
    const auto dir = std::filesystem::temp_directory_path() / "tabor_test_sleep_runner";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto file = dir / "fill.toml";
    std::ofstream(file) << tabor::test::fixture_text("sleep_fill.toml");
    const auto a = tabor::test::run_file(file, dir / "a", 1);
    ASSERT_EQ(a.status, dem::RunStatus::finished) << a.message;
    const std::string series = tabor::test::read_file(dir / "a" / "timeseries.csv");
    const std::string header = series.substr(0, series.find('\n'));
    EXPECT_EQ(header.substr(header.rfind(',') + 1), "asleep");
    const std::string last = series.substr(series.rfind('\n', series.size() - 2) + 1);
    EXPECT_EQ(std::stod(last.substr(last.rfind(',') + 1)), 30.0) << "all 30 spheres sit exactly at rest: " << last;
    EXPECT_NE(tabor::test::read_file(dir / "a" / "summary.json").find("\"asleep_at_end\""), std::string::npos);
    const auto b1 = tabor::test::run_file(file, dir / "b", 1, 200);
    ASSERT_EQ(b1.status, dem::RunStatus::step_limit) << b1.message;
    const auto b2 = tabor::test::run_file(file, dir / "b", 1, 0, (dir / "b" / "checkpoint.tabor").string());
    ASSERT_EQ(b2.status, dem::RunStatus::finished) << b2.message;
    EXPECT_EQ(tabor::test::read_file(dir / "b" / "timeseries.csv"), series);
    std::filesystem::remove_all(dir);
}
