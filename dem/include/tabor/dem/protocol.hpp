// Tabor DEM — staged protocols as data: each stage sets motions, gravity and interaction
// coefficients, runs factories, and ends on the first stop condition that holds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tabor/dem/interaction.hpp"
#include "tabor/dem/vec3.hpp"

namespace tabor::dem {

class Simulation;

struct StopCondition {
    enum class Kind {
        elapsed,             ///< stage time ≥ value (s)
        geometry_stress,     ///< −F·direction / area compared with value (Pa): compressive stress on a lid
        geometry_force,      ///< −F·direction compared with value (N)
        geometry_position,   ///< position·direction compared with value (m)
        kinetic_energy,      ///< total kinetic energy compared with value (J)
        max_speed,           ///< largest particle speed compared with value (m/s)
        particle_count,      ///< number of particles compared with value
    };
    Kind kind = Kind::elapsed;
    bool above = true;        ///< fire when the quantity is ≥ value (true) or ≤ value (false)
    double value = 0.0;
    int geometry = -1;
    Vec3 direction{0, 0, 1};
    double area_m2 = 0.0;
    double after_s = 0.0;     ///< not before this stage time
    /// kinetic_energy: which part (spheres spinning about a contact normal keep their spin when no
    /// twisting resistance acts, so "at rest" is usually judged on the translational part)
    enum class EnergyPart { total, translational, rotational } energy_part = EnergyPart::total;
    std::string label;        ///< e.g. "lid stress >= 988 Pa", for logs and summary.json

    /// The measured quantity (compared with `value`).
    double measure(const Simulation& sim) const;
};

/// Prescribed motion of one geometry during a stage.
struct Motion {
    int geometry = -1;
    Vec3 velocity_m_s{};
    Vec3 angular_velocity_rad_s{};
    std::optional<Vec3> rotation_centre_m;  ///< default: the geometry's reference point
};

/// Partial change of one interaction-table entry at the start of a stage.
struct InteractionChange {
    bool wall = false;
    int a = 0, b = 0;  ///< species, species — or species, geometry when `wall`
    std::optional<double> restitution, sliding_friction, rolling_friction, work_of_adhesion_j_m2, rolling_damping_ratio;
    std::optional<NormalModel> normal;
    std::optional<RollingModel> rolling;
    Interaction apply(Interaction in) const;
};

struct Stage {
    std::string name;
    std::optional<Vec3> gravity_m_s2;  ///< unchanged if absent
    double max_duration_s = 0.0;       ///< required guard: the stage ends here at the latest
    std::vector<Motion> motions;       ///< geometries not listed stand still during the stage
    std::vector<InteractionChange> interactions;
    std::vector<int> factories;        ///< static ones fill at stage start; dynamic ones run during it
    std::vector<StopCondition> stop;   ///< the stage ends when any holds
};

}  // namespace tabor::dem
