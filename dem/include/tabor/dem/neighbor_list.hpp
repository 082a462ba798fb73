// Tabor DEM — cell-list neighbour search with a Verlet skin, and the particle-pair contact
// history that survives list rebuilds (keyed by particle identity).
#pragma once

#include <cstdint>
#include <vector>

#include "tabor/dem/contact_force.hpp"
#include "tabor/dem/domain.hpp"
#include "tabor/dem/particles.hpp"

namespace tabor::dem {

/// Verlet list of particle pairs (i < j by index, hence by id) whose surfaces are closer than
/// `range + skin`, sorted by (i, j); two members of the same rigid clump are never a pair. Each pair carries its contact history. A per-particle index
/// (CSR) lets the force gather visit a particle's pairs in a fixed order, so forces do not depend
/// on the number of threads.
class NeighborList {
public:
    /// Rebuild from current positions; histories of pairs present before are carried over by
    /// (id_i, id_j). `range_m` is the largest distance beyond touching at which any law acts.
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
};

}  // namespace tabor::dem
