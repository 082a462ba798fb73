// Tabor DEM — helpers shared by the simulation's sources (internal to dem/src/).
#pragma once

#include <limits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/dem/simulation.hpp"

namespace tabor::dem::simulation_internal {
inline int thread_count() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
inline int thread_id() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}
inline int thread_count_in_team() {
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline double clump_translational_energy(const Clump& c) { return 0.5 * c.mass_kg * norm2(c.v); }
/// T = Σ_k L_k² / (2 I_k) in the principal frame
inline double clump_rotational_energy(const Clump& c) {
    const Vec3& L = c.angular_momentum_body;
    return 0.5 * (L.x * L.x / c.inertia_kg_m2[0] + L.y * L.y / c.inertia_kg_m2[1] + L.z * L.z / c.inertia_kg_m2[2]);
}
/// Below this many particles (or pairs) the loops run on one thread: a parallel region costs
/// microseconds, and on a loaded machine its barriers cost far more than a small loop.
inline constexpr long kParallelMin = Simulation::kParallelMin;

/// Whether a loop over n items runs on a team of threads: more than kParallelMin items and more
/// than one thread. Otherwise it runs on the calling thread outside any parallel region: libgomp
/// gives even a team of one a futex system call at its closing barrier (a few microseconds on a
/// virtual machine, more than a small system's whole loop).
inline bool use_team(long n) { return n > kParallelMin && thread_count() > 1; }

/// body(i) for every i in [0, n), each item by the same code on a team or not (use_team), so the
/// results do not depend on the choice; true if any call returned true.
template <class Body>
bool parallel_any(long n, Body&& body) {
    int flag = 0;
    if (use_team(n)) {
#pragma omp parallel for schedule(static) reduction(| : flag)
        for (long i = 0; i < n; ++i) flag |= body(i) ? 1 : 0;
    } else {
        for (long i = 0; i < n; ++i) flag |= body(i) ? 1 : 0;
    }
    return flag != 0;
}

/// body(i) for every i in [0, n), on a team or not (use_team).
template <class Body>
void parallel_each(long n, Body&& body) {
    if (use_team(n)) {
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) body(i);
    } else {
        for (long i = 0; i < n; ++i) body(i);
    }
}
}  // namespace tabor::dem::simulation_internal
