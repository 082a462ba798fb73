// The force loop on several threads (Simulation::plan_force_chunks): each thread owns a chunk of
// particles and the inner pairs whose lower index lies in it; a pair reaching into a later chunk
// (a cross pair) is evaluated first and added there before that chunk's own pairs. Every particle
// thus sums its pair forces in ascending list order whatever the thread count, so the reference is
// the one-thread run itself: positions, velocities, spins, forces, torques and contact histories
// must be bitwise equal for 1, 2, 3 and 4 threads (exact; any other order of the sums would differ
// in the last bits somewhere in a bed of ~900 contacts). The test bed is large enough that the
// parallel path runs (more inner pairs than Simulation::kParallelMin), which the small scenarios of
// test_engine's Determinism test are not.
#include <gtest/gtest.h>

#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/dem/geometry.hpp"
#include "tabor/dem/simulation.hpp"
#include "support/bitwise.hpp"
#include "support/lattice_laws.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {

const dem::Material& kPa6 = test::kPa6Soft;

/// 8 × 8 × 10 spheres (R = 34–37 µm) on a 70 µm lattice above a floor, periodic in x and y:
/// neighbours overlap by up to 4 µm, so contacts (adhesive, frictional, rolling) exist from the
/// first step; random velocities make the bed move. Same seed, same bed.
std::unique_ptr<dem::Simulation> lattice_bed() {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"sphere", kPa6, dem::SizeDistribution::mono(70e-6)});
    const double a = 70e-6;
    sim->domain.lo = {0.0, 0.0, -0.1e-3};
    sim->domain.hi = {8 * a, 8 * a, 1.5e-3};
    sim->domain.periodic[0] = sim->domain.periodic[1] = true;
    sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "floor", 0));
    sim->table = dem::InteractionTable({kPa6}, {test::kSteel});
    sim->table.set_pair(0, 0, test::adhesive_pair());
    sim->table.set_wall(0, 0, test::hertz_wall());
    sim->gravity = {0, 0, -9.81};
    sim->timestep_fraction = 0.2;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 10; ++k)
        for (int j = 0; j < 8; ++j)
            for (int i = 0; i < 8; ++i) {
                const Vec3 x{(i + 0.5) * a, (j + 0.5) * a, 36e-6 + k * a};
                const Vec3 v{(u(rng) - 0.5) * 0.1, (u(rng) - 0.5) * 0.1, (u(rng) - 0.5) * 0.1};
                sim->add_particle(0, 34e-6 + 3e-6 * u(rng), x, v);
            }
    sim->initialize();
    return sim;
}

}  // namespace

TEST(ForceChunks, AnyThreadCountGivesBitwiseTheOneThreadRun) {
#ifndef _OPENMP
    GTEST_SKIP() << "TABOR_WITH_OPENMP=OFF: every loop runs on one thread, there is no thread count to compare";
#else
    constexpr int kSteps = 300;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    auto ref = lattice_bed();
    for (int s = 0; s < kSteps; ++s) ASSERT_FALSE(ref->advance()) << "step " << s;
    ASSERT_GT(ref->inner_pair_count(), static_cast<std::size_t>(dem::Simulation::kParallelMin)) << "the bed must take the parallel path";
    ASSERT_GT(ref->pair_contacts(), 500u);  // (881 with this seed)
    for (int threads : {2, 3, 4}) {
        omp_set_num_threads(threads);
        auto sim = lattice_bed();
        for (int s = 0; s < kSteps; ++s) ASSERT_FALSE(sim->advance()) << threads << " threads, step " << s;
        test::expect_same_state(*sim, *ref, std::to_string(threads) + " threads");
    }
    omp_set_num_threads(saved);
#endif
}
