// Spatial sort of the particle arrays (Simulation::spatial_sort): a change of memory layout only.
// What it must not change, and the references:
//  * the bodies: every particle keeps its id-keyed data; a clump's members stay contiguous with
//    `first` pointing at them (checked exactly);
//  * the contact histories, pair and wall: each pair's law sees the same inputs (positions,
//    velocities, history) whatever the index order, and pairs are oriented by id, so after one force
//    evaluation from the same state every history is bitwise the same (exact);
//  * the forces: a particle's force is the same sum of the same pair forces in another order. With
//    m terms of magnitude ≤ F the rounding of a sum is ≤ (m − 1) u Σ|f| ≤ (m − 1) m u F (Higham,
//    Accuracy and Stability of Numerical Algorithms, 2002, eq. 4.4; u = 2^-53); m ≤ 16 here, so the
//    difference is ≤ 240 u F ≈ 2.7e-14 F; the test allows 1e-13 F (F: the largest contact force);
//  * restarts: a sorted run continued from its checkpoint is bitwise the uninterrupted one
//    (Restart.BitwiseIdenticalToUninterruptedRun in test_engine.cpp: its scenario sorts, the default).
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "tabor/core/binary_io.hpp"
#include "tabor/dem/clump.hpp"
#include "tabor/dem/geometry.hpp"
#include "tabor/dem/simulation.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {

const dem::Material kPa6{"pa6", 3.4e8, 0.35, 1140.0};

/// Polydisperse JKR spheres (30–50 µm) and rigid pair clumps dropped in random creation order
/// onto a floor in a box periodic in x and y: creation order is random in space, so the sort has
/// work to do; adhesion, friction, rolling resistance and a wall give every kind of history.
std::unique_ptr<dem::Simulation> mixed_bed(bool sort) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"sphere", kPa6, dem::SizeDistribution::mono(80e-6)});
    sim->species.push_back({"pair", kPa6, dem::SizeDistribution::mono(90e-6), dem::make_clump_shape("pair", dem::pair_template(1.5))});
    sim->domain.lo = {0.0, 0.0, -0.1e-3};
    sim->domain.hi = {0.8e-3, 0.8e-3, 1.5e-3};
    sim->domain.periodic[0] = sim->domain.periodic[1] = true;
    sim->geometries.push_back(std::make_unique<dem::Plane>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, "floor", 0));
    sim->table = dem::InteractionTable({kPa6, kPa6}, {dem::Material{"steel", 2e11, 0.3, 7800.0}});
    dem::Interaction pp;
    pp.normal = dem::NormalModel::jkr_hysteretic;
    pp.work_of_adhesion_j_m2 = 0.02;
    pp.restitution = 0.5;
    pp.sliding_friction = 0.5;
    pp.rolling_friction = 0.1;
    dem::Interaction pw;
    pw.normal = dem::NormalModel::hertz;
    pw.restitution = 0.5;
    pw.sliding_friction = 0.4;
    pw.rolling_friction = 0.1;
    for (std::size_t a = 0; a < 2; ++a) {
        for (std::size_t b = a; b < 2; ++b) sim->table.set_pair(a, b, pp);
        sim->table.set_wall(a, 0, pw);
    }
    sim->gravity = {0, 0, -9.81 * 1000};  // settle in few steps
    sim->timestep_fraction = 0.2;
    sim->spatial_sort = sort;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // a jittered lattice visited in random order: no overlaps, creation order random in space
    std::vector<Vec3> sites;
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j)
            for (int k = 0; k < 9; ++k) sites.push_back({(i + 0.5) * 0.8e-3 / 7, (j + 0.5) * 0.8e-3 / 7, 0.06e-3 + k * 0.15e-3});
    std::shuffle(sites.begin(), sites.end(), rng);
    for (std::size_t s = 0; s < sites.size(); ++s) {
        const Vec3 x = sites[s] + Vec3{(u(rng) - 0.5) * 4e-6, (u(rng) - 0.5) * 4e-6, 0.0};
        const Vec3 v{(u(rng) - 0.5) * 0.02, (u(rng) - 0.5) * 0.02, -1.0};
        if (s % 4 == 3) sim->add_clump(1, 75e-6, x, dem::random_orientation(rng), v);
        else sim->add_particle(0, 30e-6 + 20e-6 * u(rng), x, v);
    }
    sim->initialize();
    return sim;
}

struct Snapshot {
    std::map<std::uint64_t, std::size_t> index;  ///< id → index
};

Snapshot snapshot(const dem::Simulation& s) {
    Snapshot r;
    for (std::size_t i = 0; i < s.particles.size(); ++i) r.index[s.particles.id[i]] = i;
    return r;
}

/// Every clump's members are contiguous from `first`, carry its index and sit at x + R(q) offset.
void expect_clumps_intact(const dem::Simulation& s) {
    for (std::size_t c = 0; c < s.clumps.size(); ++c) {
        const dem::Clump& k = s.clumps[c];
        ASSERT_LE(k.first + k.count, s.particles.size());
        EXPECT_EQ(s.particles.id[k.first], k.id) << "clump " << c << ": first member";
        for (std::uint32_t i = k.first; i < k.first + k.count; ++i) {
            EXPECT_EQ(s.particles.clump[i], static_cast<std::int32_t>(c));
            Vec3 x = k.x + dem::rotate(k.q, s.particles.body_offset[i]);
            s.domain.wrap(x);
            EXPECT_LT(tabor::norm(s.domain.min_image(x - s.particles.x[i])), 1e-15);
        }
    }
}

}  // namespace

// The sort reorders: ids leave creation order, nothing is lost, clumps stay whole.
TEST(SpatialSort, ReordersAndKeepsBodiesIntact) {
    auto sim = mixed_bed(true);
    const std::size_t n = sim->particles.size();
    ASSERT_GT(sim->spatial_sorts(), 0u) << "initialize() builds the list, which sorts";
    bool moved = false;
    for (std::size_t i = 0; i < n; ++i) moved |= sim->particles.id[i] != i;
    EXPECT_TRUE(moved) << "a random creation order must be changed by the sort";
    std::vector<char> seen(n, 0);
    for (std::uint64_t id : sim->particles.id) {
        ASSERT_LT(id, n);
        seen[id] = 1;
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(n));
    expect_clumps_intact(*sim);
    for (int k = 0; k < 3000; ++k) ASSERT_FALSE(sim->advance());
    EXPECT_GT(sim->spatial_sorts(), 1u);
    expect_clumps_intact(*sim);
    // consecutive indices are neighbours in space far more often than in creation order
    double sorted = 0.0;
    for (std::size_t i = 1; i < n; ++i) sorted += tabor::norm(sim->domain.min_image(sim->particles.x[i] - sim->particles.x[i - 1]));
    auto plain = mixed_bed(false);
    for (int k = 0; k < 3000; ++k) ASSERT_FALSE(plain->advance());
    double unsorted = 0.0;
    for (std::size_t i = 1; i < n; ++i) unsorted += tabor::norm(plain->domain.min_image(plain->particles.x[i] - plain->particles.x[i - 1]));
    EXPECT_LT(sorted, 0.5 * unsorted);
}

// From one state, a sorted and an unsorted simulation give every pair and wall contact the same
// history bit for bit, and every particle the same force within the summation bound (header).
TEST(SpatialSort, SameHistoriesAndForcesAsUnsorted) {
    auto ref = mixed_bed(false);
    for (int k = 0; k < 8000; ++k) ASSERT_FALSE(ref->advance());
    std::printf("bed: %zu particles, %zu pair contacts, %zu wall contacts\n", ref->particles.size(), ref->pair_contacts(), ref->wall_contact_count());
    ASSERT_GT(ref->pair_contacts(), ref->particles.size() / 2) << "the bed must be in contact";
    ASSERT_GT(ref->wall_contact_count(), 10u);
    tabor::BinaryWriter w;
    ref->save_state(w);
    const std::vector<std::byte> image = w.file_image("tabor-test", 1);
    auto sorted = mixed_bed(false);
    tabor::BinaryReader r = tabor::BinaryReader::from_image(image, "test", "tabor-test", 1);
    sorted->load_state(r);
    sorted->spatial_sort = true;
    sorted->invalidate_neighbors();
    ref->invalidate_neighbors();  // both rebuild their list; only one sorts
    const std::size_t sorts = sorted->spatial_sorts();
    ASSERT_FALSE(ref->advance());
    ASSERT_FALSE(sorted->advance());
    ASSERT_EQ(sorted->spatial_sorts(), sorts + 1) << "the state is not in Z-order, so the sort must have reordered it";
    const Snapshot a = snapshot(*ref), b = snapshot(*sorted);
    // pair histories by (id_i, id_j)
    std::map<std::pair<std::uint64_t, std::uint64_t>, dem::ContactState> ha;
    for (std::size_t k = 0; k < ref->neighbors.pair_count(); ++k) ha[{ref->neighbors.id_i[k], ref->neighbors.id_j[k]}] = ref->neighbor_list().history[k];
    std::size_t compared = 0, nonblank = 0;
    for (std::size_t k = 0; k < sorted->neighbors.pair_count(); ++k) {
        const auto key = std::make_pair(sorted->neighbors.id_i[k], sorted->neighbors.id_j[k]);
        ASSERT_LT(key.first, key.second) << "pairs are oriented by id";
        const auto it = ha.find(key);
        ASSERT_NE(it, ha.end()) << "pair " << key.first << "-" << key.second << " missing in the unsorted list";
        EXPECT_EQ(std::memcmp(&it->second, &sorted->neighbor_list().history[k], sizeof(dem::ContactState)), 0)
            << "history of pair " << key.first << "-" << key.second;
        nonblank += sorted->neighbor_list().history[k].touching;
        ++compared;
    }
    EXPECT_EQ(compared, ha.size());
    EXPECT_GT(nonblank, ref->particles.size() / 2);
    // wall histories by (id, geometry, element)
    ASSERT_EQ(ref->wall_contacts.size(), sorted->wall_contacts.size());
    std::map<std::tuple<std::uint64_t, int, int>, dem::ContactState> wa;
    for (const auto& c : ref->wall_contacts) wa[{c.particle_id, c.geometry, c.element}] = c.state;
    for (const auto& c : sorted->wall_contacts) {
        const auto it = wa.find({c.particle_id, c.geometry, c.element});
        ASSERT_NE(it, wa.end());
        EXPECT_EQ(std::memcmp(&it->second, &c.state, sizeof(dem::ContactState)), 0) << "wall history of particle " << c.particle_id;
    }
    // forces (free spheres and clumps) within the summation bound
    double fmax = 0.0;
    for (const Vec3& f : ref->particles.force) fmax = std::max(fmax, tabor::norm(f));
    double worst = 0.0;
    for (const auto& [id, i] : a.index) {
        const std::size_t j = b.index.at(id);
        worst = std::max(worst, tabor::norm(ref->particles.force[i] - sorted->particles.force[j]));
        // the drift used the restored forces: positions are the same bits
        EXPECT_TRUE(ref->particles.x[i].x == sorted->particles.x[j].x && ref->particles.x[i].y == sorted->particles.x[j].y &&
                    ref->particles.x[i].z == sorted->particles.x[j].z)
            << "position of particle " << id;
        EXPECT_EQ(ref->particles.radius_m[i], sorted->particles.radius_m[j]);
    }
    EXPECT_LE(worst, 1e-13 * fmax) << "largest force difference " << worst << " N of F = " << fmax << " N";
    for (std::size_t c = 0; c < ref->clumps.size(); ++c)
        EXPECT_LE(tabor::norm(ref->clumps[c].force - sorted->clumps[c].force), 1e-13 * fmax) << "clump " << c;
    expect_clumps_intact(*sorted);
}
