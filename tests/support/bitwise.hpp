// Bitwise comparison of two simulations' states, for the tests whose reference is another run of
// the same code that must agree exactly (thread counts, restarts, sleeping exactly at rest).
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "tabor/dem/simulation.hpp"

namespace tabor::test {

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// The contact histories without the field only sleeping writes (ContactState::sleep_active).
inline std::vector<dem::ContactState> physical_histories(dem::Simulation& s) {
    std::vector<dem::ContactState> h = s.neighbor_list().history;
    for (dem::ContactState& c : h) c.sleep_active = 0;
    return h;
}

/// Particle order, positions, velocities, spins, forces, torques, contact histories and the pair
/// contact count, byte for byte.
inline void expect_same_state(dem::Simulation& a, dem::Simulation& b, const std::string& what) {
    const dem::Particles &p = a.particles, &q = b.particles;
    EXPECT_TRUE(same_bytes(p.id, q.id)) << what << ": particle order";
    EXPECT_TRUE(same_bytes(p.x, q.x)) << what << ": positions";
    EXPECT_TRUE(same_bytes(p.v, q.v)) << what << ": velocities";
    EXPECT_TRUE(same_bytes(p.omega, q.omega)) << what << ": spins";
    EXPECT_TRUE(same_bytes(p.force, q.force)) << what << ": forces";
    EXPECT_TRUE(same_bytes(p.torque, q.torque)) << what << ": torques";
    EXPECT_TRUE(same_bytes(physical_histories(a), physical_histories(b))) << what << ": histories";
    EXPECT_EQ(a.pair_contacts(), b.pair_contacts()) << what;
}

}  // namespace tabor::test
