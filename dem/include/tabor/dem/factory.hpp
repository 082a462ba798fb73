// Tabor DEM — particle factories: static (random non-overlapping fill of a region) and dynamic
// (creation at a rate inside a region until a count or mass).
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "tabor/dem/simulation.hpp"

namespace tabor::dem {

/// Where particles are created: an axis-aligned box, or a cylinder with axis along z.
struct Region {
    enum class Kind { box, cylinder };
    Kind kind = Kind::box;
    Vec3 lo{}, hi{};              ///< box corners
    Vec3 base_centre{};           ///< cylinder: centre of the bottom face
    double radius_m = 0.0, height_m = 0.0;
    /// Box axes that span a periodic direction of the domain entirely: no wall margin there.
    bool wraps[3] = {false, false, false};

    double volume() const;
    /// True if a sphere of radius r at x lies entirely inside.
    bool contains_sphere(const Vec3& x, double r) const;
    /// Uniform random centre for a sphere of radius r that lies inside; false if none can.
    bool sample_centre(std::mt19937_64& rng, double r, Vec3& out) const;
    /// Bounding box.
    void bounds(Vec3& lo_out, Vec3& hi_out) const;
};

struct Factory {
    std::string name;
    bool dynamic = false;
    int species = 0;
    Region region;
    // target: exactly one of count, mass, solid fraction (of the region volume)
    std::uint64_t target_count = 0;
    double target_mass_kg = 0.0;
    double target_solid_fraction = 0.0;
    // dynamic only: creation rate (one of the two)
    double rate_per_s = 0.0;
    double mass_rate_kg_s = 0.0;
    Vec3 initial_velocity_m_s{};
    int max_attempts = 2000;  ///< per particle (static: before giving up with an error)

    // state (checkpointed)
    std::uint64_t created = 0;
    double created_mass_kg = 0.0;
    double owed = 0.0;          ///< dynamic: particles (or kg) due but not yet placed
    double pending_diameter_m = 0.0;  ///< dynamic: size drawn for the next particle (kept across failed steps)
    bool done = false;
};

/// Fill `f.region` at once (static factory). Throws std::runtime_error naming the factory when
/// the target cannot be reached without overlaps (how many were placed, what was asked).
void run_static_factory(Simulation& sim, Factory& f, std::mt19937_64& rng);

/// Create the particles due in this step (dynamic factory). Returns the number created.
std::size_t run_dynamic_factory(Simulation& sim, Factory& f, std::mt19937_64& rng, double dt);

}  // namespace tabor::dem
