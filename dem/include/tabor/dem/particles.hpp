// Tabor DEM — particles in structure-of-arrays form.
#pragma once

#include <cstdint>
#include <vector>

#include "tabor/core/vec3.hpp"

namespace tabor::dem {

/// a[k] ← a[order[k]] for a per-particle array (`order`: new index → old index, a permutation).
template <class T>
void permute_array(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
    std::vector<T> tmp(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) tmp[k] = a[order[k]];
    a.swap(tmp);
}

/// All particles of a simulation, one array per field. New particles are appended and removal
/// keeps the relative order, so index order equals creation (id) order unless the simulation sorts
/// the particles in space (Simulation::spatial_sort); nothing relies on that order (the contact
/// histories are keyed by id).
struct Particles {
    std::vector<std::uint64_t> id;   ///< identity, never reused; keys the contact history
    std::vector<std::int32_t> species;
    std::vector<double> radius_m, mass_kg, inertia_kg_m2, inv_mass, inv_inertia;
    std::vector<Vec3> x, v, omega, force, torque;
    /// Rigid clumps (clump.hpp): index into Simulation::clumps, −1 for a free sphere. Members of
    /// one clump are contiguous, carry the clump's mass (so contact damping sees the body) and its
    /// smallest principal moment, and are moved with it; body_offset is the member centre in the
    /// clump's principal frame (zero for a free sphere).
    std::vector<std::int32_t> clump;
    std::vector<Vec3> body_offset;
    /// Sleeping settled particles (Simulation::Sleep, off by default): 1 while asleep (at rest,
    /// not integrated); calm_steps counts the consecutive steps it met the sleep criterion.
    std::vector<std::uint8_t> asleep;
    std::vector<std::uint32_t> calm_steps;

    std::size_t size() const { return id.size(); }

    /// Append a solid sphere of the given density at rest.
    void add(std::uint64_t new_id, std::int32_t sp, double radius, double density, const Vec3& pos,
             const Vec3& vel = {}, const Vec3& w = {}) {
        const double m = density * (4.0 / 3.0) * M_PI * radius * radius * radius;
        const double inertia = 0.4 * m * radius * radius;
        id.push_back(new_id);
        species.push_back(sp);
        radius_m.push_back(radius);
        mass_kg.push_back(m);
        inertia_kg_m2.push_back(inertia);
        inv_mass.push_back(1.0 / m);
        inv_inertia.push_back(1.0 / inertia);
        x.push_back(pos);
        v.push_back(vel);
        omega.push_back(w);
        force.push_back({});
        torque.push_back({});
        clump.push_back(-1);
        body_offset.push_back({});
        asleep.push_back(0);
        calm_steps.push_back(0);
    }

    /// Keep the particles for which keep[i] is true, preserving order.
    void compact(const std::vector<char>& keep) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < size(); ++i) {
            if (!keep[i]) continue;
            id[k] = id[i]; species[k] = species[i]; radius_m[k] = radius_m[i]; mass_kg[k] = mass_kg[i];
            inertia_kg_m2[k] = inertia_kg_m2[i]; inv_mass[k] = inv_mass[i]; inv_inertia[k] = inv_inertia[i];
            x[k] = x[i]; v[k] = v[i]; omega[k] = omega[i]; force[k] = force[i]; torque[k] = torque[i];
            clump[k] = clump[i]; body_offset[k] = body_offset[i];
            asleep[k] = asleep[i]; calm_steps[k] = calm_steps[i];
            ++k;
        }
        id.resize(k); species.resize(k); radius_m.resize(k); mass_kg.resize(k); inertia_kg_m2.resize(k);
        inv_mass.resize(k); inv_inertia.resize(k); x.resize(k); v.resize(k); omega.resize(k);
        force.resize(k); torque.resize(k); clump.resize(k); body_offset.resize(k);
        asleep.resize(k); calm_steps.resize(k);
    }

    /// Reorder: the particle at index k afterwards is the one at index order[k] before (`order` a
    /// permutation of 0..size()-1).
    void permute(const std::vector<std::uint32_t>& order) {
        permute_array(id, order); permute_array(species, order); permute_array(radius_m, order);
        permute_array(mass_kg, order); permute_array(inertia_kg_m2, order); permute_array(inv_mass, order);
        permute_array(inv_inertia, order); permute_array(x, order); permute_array(v, order);
        permute_array(omega, order); permute_array(force, order); permute_array(torque, order);
        permute_array(clump, order); permute_array(body_offset, order);
        permute_array(asleep, order); permute_array(calm_steps, order);
    }

    bool is_member(std::size_t i) const { return clump[i] >= 0; }

    /// Free spheres plus each clump once (at its first member: members are contiguous).
    double total_mass() const {
        double m = 0.0;
        for (std::size_t i = 0; i < size(); ++i)
            if (clump[i] < 0 || i == 0 || clump[i - 1] != clump[i]) m += mass_kg[i];
        return m;
    }
};

}  // namespace tabor::dem
