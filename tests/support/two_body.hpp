// Test support: a two-sphere (or sphere–wall) simulation built in code, and the record of one
// collision (overlap and normal force per step), so that engine-level tests compare the real DEM
// force loop and integrator with closed-form references.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "tabor/dem/simulation.hpp"

namespace tabor::test {

using tabor::Vec3;

struct Body {
    double radius_m = 0.01;
    dem::Material material{"m", 48e9, 0.2, 2800.0};
};

/// Two spheres on the x axis approaching each other with speeds +v/2 and −v/2 (relative speed v).
inline std::unique_ptr<dem::Simulation> make_pair_collision(const Body& a, const Body& b, const dem::Interaction& in, double v_rel,
                                                            double timestep_fraction, double gap_m = -1.0) {
    auto sim = std::make_unique<dem::Simulation>();
    sim->species.push_back({"a", a.material, dem::SizeDistribution::mono(2 * a.radius_m)});
    sim->species.push_back({"b", b.material, dem::SizeDistribution::mono(2 * b.radius_m)});
    const double span = 20.0 * (a.radius_m + b.radius_m);
    sim->domain.lo = {-span, -span, -span};
    sim->domain.hi = {span, span, span};
    sim->table = dem::InteractionTable({a.material, b.material}, {});
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) sim->table.set_pair(static_cast<std::size_t>(i), static_cast<std::size_t>(j), in);
    sim->timestep_fraction = timestep_fraction;
    const double gap = gap_m >= 0 ? gap_m : 0.01 * (a.radius_m + b.radius_m);
    sim->add_particle(0, a.radius_m, {-a.radius_m - 0.5 * gap, 0, 0}, {0.5 * v_rel, 0, 0});
    sim->add_particle(1, b.radius_m, {b.radius_m + 0.5 * gap, 0, 0}, {-0.5 * v_rel, 0, 0});
    sim->initialize();
    return sim;
}

/// One collision sampled at every step.
struct CollisionRecord {
    std::vector<double> t, overlap, force;  ///< force: normal force on body 0 along −x (repulsive > 0)
    double contact_start_s = NAN, contact_end_s = NAN;  ///< zero crossings of the overlap, linearly interpolated
    double peak_overlap_m = 0, peak_force_n = 0;
    Vec3 v0_after{}, v1_after{};
    bool separated = false;
};

/// Advance until the bodies separate (overlap < 0 after contact) and `extra_steps` more.
inline CollisionRecord run_collision(dem::Simulation& sim, long max_steps = 1000000, int extra_steps = 3) {
    CollisionRecord r;
    auto overlap = [&] {
        const auto& p = sim.particles;
        return p.radius_m[0] + p.radius_m[1] - tabor::norm(p.x[1] - p.x[0]);
    };
    double prev_t = sim.time, prev_d = overlap();
    bool touched = prev_d > 0;
    int after = -1;
    for (long s = 0; s < max_steps; ++s) {
        sim.advance();
        const double d = overlap();
        const double f = -sim.particles.force[0].x;
        r.t.push_back(sim.time);
        r.overlap.push_back(d);
        r.force.push_back(f);
        r.peak_overlap_m = std::max(r.peak_overlap_m, d);
        r.peak_force_n = std::max(r.peak_force_n, f);
        if (!touched && d > 0) {
            touched = true;
            r.contact_start_s = prev_t + (sim.time - prev_t) * (0 - prev_d) / (d - prev_d);
        }
        if (touched && after < 0 && d < 0) {
            r.contact_end_s = prev_t + (sim.time - prev_t) * (0 - prev_d) / (d - prev_d);
            after = 0;
            r.separated = true;
        }
        if (after >= 0 && ++after > extra_steps) break;
        prev_t = sim.time;
        prev_d = d;
    }
    r.v0_after = sim.particles.v[0];
    r.v1_after = sim.particles.v[1];
    return r;
}

}  // namespace tabor::test
