// Tabor DEM — rigid clumps in the simulation: creation, force and torque sums, their integration.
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

std::size_t Simulation::add_clump(int s, double d, const Vec3& x, const Quat& q_in, const Vec3& v, const Vec3& w) {
    const Species& sp = species.at(static_cast<std::size_t>(s));
    if (!sp.shape.is_clump())
        throw std::invalid_argument(fmt::format("add_clump: species '{}' is a sphere, not a clump shape", sp.name));
    if (!(d > 0.0)) throw std::invalid_argument(fmt::format("add_clump: volume-equivalent diameter {} (expected > 0)", d));
    const double rho = sp.material.density_kg_m3;
    Clump c;
    c.species = s;
    c.diameter_m = d;
    c.mass_kg = rho * sp.shape.volume_m3 * d * d * d;
    const double d5 = d * d * d * d * d;
    for (int k = 0; k < 3; ++k) c.inertia_kg_m2[k] = rho * sp.shape.principal_m5[k] * d5;
    c.x = x;
    c.v = v;
    c.q = normalized(q_in);
    const Vec3 wb = rotate_inverse(c.q, w);
    c.angular_momentum_body = {c.inertia_kg_m2[0] * wb.x, c.inertia_kg_m2[1] * wb.y, c.inertia_kg_m2[2] * wb.z};
    c.first = static_cast<std::uint32_t>(particles.size());
    c.count = static_cast<std::uint32_t>(sp.shape.members.size());
    const std::int32_t index = static_cast<std::int32_t>(clumps.size());
    for (const ClumpSphere& m : sp.shape.members) {
        const Vec3 body = d * m.offset_m;
        const Vec3 r = rotate(c.q, body);
        Vec3 xm = x + r;
        domain.wrap(xm);
        const std::uint64_t id = next_id++;
        if (particles.size() == c.first) c.id = id;
        particles.add(id, s, d * m.radius_m, rho, xm, v + cross(w, r), w);
        const std::size_t i = particles.size() - 1;
        // a member carries the body's mass (contact m* and damping see the clump, as in EDEM) and
        // its smallest principal moment (rolling-resistance limits); it is never integrated itself
        particles.mass_kg[i] = c.mass_kg;
        particles.inv_mass[i] = 1.0 / c.mass_kg;
        particles.inertia_kg_m2[i] = c.inertia_kg_m2[0];
        particles.inv_inertia[i] = 1.0 / c.inertia_kg_m2[0];
        particles.clump[i] = index;
        particles.body_offset[i] = body;
    }
    clumps.push_back(c);
    dirty_ = true;
    return clumps.size() - 1;
}

void Simulation::sum_clump_forces() {
    if (clumps.empty()) return;  // no parallel region (use_team)
    const Particles& p = particles;
#pragma omp parallel for schedule(static) if (static_cast<long>(clumps.size()) > kParallelMin)
    for (long kk = 0; kk < static_cast<long>(clumps.size()); ++kk) {
        Clump& c = clumps[static_cast<std::size_t>(kk)];
        Vec3 f = c.mass_kg * gravity, t{};
        const Rotation rot = rotation_of(c.q);
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
            // member torques are about the member centre: add r × F for the lever about the centre of mass
            f += p.force[i];
            t += p.torque[i] + cross(rot.apply(p.body_offset[i]), p.force[i]);
        }
        c.force = f;
        c.torque = t;
        if (type_a_rolling == TypeARolling::static_kinetic && rolling_a_sum_.size() == p.size()) {
            // type A rolling of the clump as one body (Simulation::TypeARolling): every member's
            // contacts resist the body's spin, so S is the sum over all of them (in member order),
            // T_other the body's total torque, and the clump's lab angular momentum L_{n+1/2}
            // (which NO_SQUISH advances by Δt T over a step) plays the sphere's I ω_{n+1/2}
            double s = 0.0;
            for (std::uint32_t i = c.first; i < c.first + c.count; ++i) s += rolling_a_sum_[i];
            if (s > 0.0) c.torque += contact::type_a_rolling_torque_from_momentum(s, rot.apply(c.angular_momentum_body), dt, c.torque);
        }
    }
}

void Simulation::kick_drift_clumps() {
    if (clumps.empty()) return;  // no parallel region (use_team)
    const double h = dt, hh = 0.5 * dt;
    Particles& p = particles;
#pragma omp parallel for schedule(static) if (static_cast<long>(clumps.size()) > kParallelMin)
    for (long kk = 0; kk < static_cast<long>(clumps.size()); ++kk) {
        Clump& c = clumps[static_cast<std::size_t>(kk)];
        const Vec3 dv = (hh / c.mass_kg) * c.force;
        c.v += dv;
        c.x += h * c.v;
        domain.wrap(c.x);
        // NO_SQUISH [MI02]: half kick of the body-frame angular momentum with the body-frame torque,
        // then the exact free-rotation splitting over the whole step
        c.angular_momentum_body += hh * rotate_inverse(c.q, c.torque);
        no_squish_free_rotation(c.q, c.angular_momentum_body, c.inertia_kg_m2, h);
        const Rotation rot = rotation_of(c.q);
        const std::array<double, 3>& in = c.inertia_kg_m2;
        const Vec3& L = c.angular_momentum_body;
        const Vec3 w = rot.apply({L.x / in[0], L.y / in[1], L.z / in[2]});
        // velocities at the new time predicted with the old force and torque (damping only)
        const Vec3 v_pred = c.v + dv;
        const Vec3 lp = L + hh * rot.apply_transposed(c.torque);
        const Vec3 w_pred = rot.apply({lp.x / in[0], lp.y / in[1], lp.z / in[2]});
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
            const Vec3 r = rot.apply(p.body_offset[i]);
            p.x[i] = c.x + r;
            domain.wrap(p.x[i]);
            p.v[i] = c.v + cross(w, r);
            p.omega[i] = w;
            v_pred_[i] = v_pred + cross(w_pred, r);
            omega_pred_[i] = w_pred;
        }
    }
}

void Simulation::kick_clumps() {
    if (clumps.empty()) return;  // no parallel region (use_team)
    const double hh = 0.5 * dt;
    Particles& p = particles;
#pragma omp parallel for schedule(static) if (static_cast<long>(clumps.size()) > kParallelMin)
    for (long kk = 0; kk < static_cast<long>(clumps.size()); ++kk) {
        Clump& c = clumps[static_cast<std::size_t>(kk)];
        c.v += (hh / c.mass_kg) * c.force;
        const Rotation rot = rotation_of(c.q);
        c.angular_momentum_body += hh * rot.apply_transposed(c.torque);
        const std::array<double, 3>& in = c.inertia_kg_m2;
        const Vec3& L = c.angular_momentum_body;
        const Vec3 w = rot.apply({L.x / in[0], L.y / in[1], L.z / in[2]});
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
            p.v[i] = c.v + cross(w, rot.apply(p.body_offset[i]));
            p.omega[i] = w;
        }
    }
}

}  // namespace tabor::dem
