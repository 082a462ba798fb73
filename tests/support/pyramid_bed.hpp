// Test support: the two-layer pyramid bed of test_sleep and test_slip_rule. cells × cells spheres
// of 35 µm radius on a square lattice of pitch 70 µm (touching), a second layer shifted by half a
// pitch in their hollows (Δz = R√2), 0.1 µm above a floor plane at z = 0, in a box periodic in x
// and y; softened PA6 (lattice_laws.hpp) against steel. The caller sets the laws, the time step
// fraction and gravity, then calls initialize().
#pragma once

#include <cmath>
#include <memory>

#include "tabor/dem/geometry.hpp"
#include "tabor/dem/simulation.hpp"
#include "support/lattice_laws.hpp"

namespace tabor::test {

inline void add_pyramid_bed(dem::Simulation& sim, int cells) {
    sim.species.push_back({"sphere", kPa6Soft, dem::SizeDistribution::mono(70e-6)});
    const double a = 70e-6, r = 35e-6, dz = r * std::sqrt(2.0);
    sim.domain.lo = {0.0, 0.0, -0.1e-3};
    sim.domain.hi = {cells * a, cells * a, 1.5e-3};
    sim.domain.periodic[0] = sim.domain.periodic[1] = true;
    sim.geometries.push_back(std::make_unique<dem::Plane>(tabor::Vec3{0, 0, 0}, tabor::Vec3{0, 0, 1}, "floor", 0));
    sim.table = dem::InteractionTable({kPa6Soft}, {kSteel});
    for (int k = 0; k < 2; ++k) {
        const double shift = (k % 2) ? 0.0 : 0.5;
        for (int j = 0; j < cells; ++j)
            for (int i = 0; i < cells; ++i) sim.add_particle(0, r, tabor::Vec3{(i + shift) * a, (j + shift) * a, r + 0.1e-6 + k * dz});
    }
}

}  // namespace tabor::test
