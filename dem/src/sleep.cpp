// Tabor DEM — sleeping settled particles (Simulation::Sleep): waking and falling asleep.
#include "tabor/dem/simulation.hpp"
#include "simulation_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/core/binary_io.hpp"
#include "tabor/laws/contact_laws.hpp"


namespace tabor::dem {

using namespace simulation_internal;

void Simulation::wake_all() {
    Particles& p = particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.asleep[i]) {
            p.asleep[i] = 0;
            p.calm_steps[i] = 0;
            p.force[i] = Vec3{};
            p.torque[i] = Vec3{};
        }
    asleep_count_ = 0;
}

void Simulation::update_sleep() {
    // After the step's last kick (Simulation::Sleep): who was touched by a mover wakes, who has
    // been calm for after_s falls asleep. Serial: the same decisions for any thread count.
    Particles& p = particles;
    const std::size_t n = p.size();
    const double vs = sleep.speed_m_s, window = sleep.after_s;
    const std::uint32_t calm_needed = static_cast<std::uint32_t>(std::max(1.0, std::ceil(window / dt)));
    auto speed = [&](std::size_t i) { return norm(p.v[i]) + norm(p.omega[i]) * p.radius_m[i]; };
    wake_.assign(n, 0);
    touching_.assign(n, 0);
    std::size_t frozen_active = 0;  // pairs of two sleepers, not evaluated: counted as they were
    const std::size_t ninner = inner_pairs_.size();
    if (!inner_history_live_) throw std::logic_error("update_sleep: the inner pairs' histories are not current");
    for (std::size_t sl = 0; sl < ninner; ++sl) {
        if (!inner_history_[sl].sleep_active) continue;  // written by the force loop; frozen for two sleepers
        const std::uint32_t i = inner_i_[sl], j = inner_j_[sl];
        touching_[i] |= 1;
        touching_[j] |= 1;
        const std::uint8_t ai = p.asleep[i], aj = p.asleep[j];
        if (ai & aj) {
            ++frozen_active;
            touching_[i] |= 2;  // its force this step lacks this pair
            touching_[j] |= 2;
        } else if (ai != aj) {
            const std::uint32_t s = ai ? i : j, k = ai ? j : i;
            if (speed(k) > vs) wake_[s] = 1;
        }
    }
    pair_contacts_ += frozen_active;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (p.clump[i] >= 0) continue;
        const std::uint8_t wall = wall_touch_.size() == n ? wall_touch_[i] : 0;
        if (p.asleep[i]) {
            if (wake_[i] || (wall & 2)) {
                p.asleep[i] = 0;
                p.calm_steps[i] = 0;
                if (touching_[i] & 2) {  // the sum lacked its sleeper pairs: a body at rest is in equilibrium
                    p.force[i] = Vec3{};
                    p.torque[i] = Vec3{};
                } else {  // the sum is complete: the last half kick it missed asleep (exact for one at rest)
                    p.v[i] += (0.5 * dt * p.inv_mass[i]) * p.force[i];
                    p.omega[i] += (0.5 * dt * p.inv_inertia[i]) * p.torque[i];
                }
            } else {
                ++count;
            }
            continue;
        }
        const bool exact_rest = norm2(p.v[i]) == 0.0 && norm2(p.omega[i]) == 0.0 && norm2(p.force[i]) == 0.0 &&
                                norm2(p.torque[i]) == 0.0;
        // No force or torque criterion: a particle at rest in a bed still vibrates in its contacts
        // (velocity amplitude v at the contact frequency ω_c: acceleration ω_c v, far above
        // speed/after_s), and type A rolling resistance with the per-contact cap chatters (±μr R Fn with the sign of ω).
        // Staying below the speed for the whole window bounds the mean acceleration by 2 speed/after_s.
        const bool calm = exact_rest || ((touching_[i] || wall) && speed(i) < vs);
        if (!calm) {
            p.calm_steps[i] = 0;
            continue;
        }
        if (++p.calm_steps[i] >= calm_needed) {
            p.asleep[i] = 1;
            p.v[i] = Vec3{};
            p.omega[i] = Vec3{};
            ++count;
        }
    }
    asleep_count_ = count;
    asleep_particle_steps_ += static_cast<double>(count);
}

}  // namespace tabor::dem
