// Tabor DEM — cell-list neighbour search with a Verlet skin, and the particle-pair contact
// history that survives list rebuilds (keyed by particle identity).
#pragma once

#include <cstdint>
#include <vector>

#include "tabor/dem/contact_force.hpp"
#include "tabor/dem/domain.hpp"
#include "tabor/dem/particles.hpp"

namespace tabor::dem {

/// Verlet list of particle pairs whose surfaces are closer than `range + skin`; two members of the
/// same rigid clump are never a pair. A pair is oriented by identity (id_i < id_j: the pair's i is
/// the particle with the lower id) and the list is ordered by the lower index of the two, then the
/// higher; while index order equals id order (no spatial sort) that is (i, j) with i < j. Each pair
/// carries its contact history. A per-particle index (CSR) lets the force gather visit a
/// particle's pairs in a fixed order, so forces do not depend on the number of threads.
class NeighborList {
public:
    /// Rebuild from current positions; histories of pairs present before are carried over by
    /// (id_i, id_j), whatever the index order was or is. `range_m` is the largest distance beyond
    /// touching at which any law acts.
    void build(const Particles& p, const Domain& d, double range_m, double skin_m);

    /// True if some particle moved more than skin/2 since the last build (or the particle set changed).
    bool needs_rebuild(const Particles& p, const Domain& d) const;

    std::size_t pair_count() const { return pi.size(); }
    std::size_t build_count() const { return builds_; }
    double skin_m() const { return skin_; }

    // pair arrays
    std::vector<std::uint32_t> pi, pj;
    std::vector<std::uint64_t> id_i, id_j;
    std::vector<ContactState> history;
    // CSR: pairs of particle k are entries[offsets[k] .. offsets[k+1]); sign > 0 when k is the pair's i
    std::vector<std::uint32_t> offsets;
    std::vector<std::int32_t> entries;  ///< pair index + 1, negated when k is the pair's j
    // reference positions at build, and the ids they belong to
    std::vector<Vec3> x_ref;
    std::vector<std::uint64_t> ids_ref;

    /// For checkpoints: the skin and build counter are part of the state.
    void set_state(double skin, std::size_t builds) { skin_ = skin; builds_ = builds; }

private:
    double skin_ = 0.0;
    std::size_t builds_ = 0;
    // scratch, kept to avoid allocation per build
    std::vector<std::uint32_t> cell_of_, cell_start_, cell_items_;
    std::vector<std::uint32_t> index_of_;  ///< id → index at the last build (stale for ids gone since)
};

/// Z-order (Morton) key of the cell (a, b, c), each coordinate below 2^21: the bits of a, b and c
/// interleaved (a in bit 0, b in bit 1, c in bit 2 of every triple), so that cells close in the key
/// are mostly close in space. Used to sort particles for memory locality (Simulation::spatial_sort).
inline std::uint64_t morton_key(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    auto spread = [](std::uint64_t v) {  // the 21 low bits of v to every third bit
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    };
    return spread(a) | spread(b) << 1 | spread(c) << 2;
}

}  // namespace tabor::dem
