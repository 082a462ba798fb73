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
        /// the speed that a fraction `quantile` of the particles do not exceed (m/s): a stage can
        /// judge a heap at rest while a few particles still roll away on the floor (session 10)
        speed_quantile,
        particle_count,      ///< number of bodies (free spheres, and each clump once, as factories count) compared with value
        /// The compressive force on `geometry` rose again after a plateau, judged on the stage's
        /// history (timeseries rows): see rise_after_plateau().
        force_rise_after_plateau,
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
    double quantile = 1.0;    ///< speed_quantile: the fraction q in (0, 1] (Simulation::speed_quantile)
    std::string label;        ///< e.g. "lid stress >= 988 Pa", for logs and summary.json
    /// force_rise_after_plateau parameters (see rise_after_plateau()).
    double rise_rel = 0.2;        ///< the smoothed force must exceed (1 + rise_rel) × plateau mean
    double min_plateau_m = 0.0;   ///< shortest plateau (lid travel, m) that counts
    double band_rel = 0.10;       ///< plateau band (UniaxialOptions::band_rel)
    double max_relative_slope = 0.30;  ///< UniaxialOptions::max_relative_slope
    int median_window = 0;        ///< UniaxialOptions::median_window (0: automatic)

    /// The measured quantity (compared with `value`). Not used for force_rise_after_plateau.
    double measure(const Simulation& sim) const;
    /// force_rise_after_plateau on the stage's history so far: travel_m = lid travel along
    /// `direction` since the stage start, force_n = −F·direction at the same rows. Holds when
    /// scenarios::measure_uniaxial (options from the fields above, min_length_fraction =
    /// min_plateau_m / travel range) finds a plateau whose end cause is "rise" and the last
    /// smoothed force is ≥ (1 + rise_rel) × the plateau mean. Fewer than 10 rows: false.
    /// Pure function of the rows, so a restarted run (rows are checkpointed) decides identically.
    bool rise_after_plateau(const std::vector<double>& travel_m, const std::vector<double>& force_n) const;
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
    std::optional<double> yield_pressure_pa;  ///< thornton_ning
    std::optional<double> eepa_k1, eepa_plasticity_ratio, eepa_exponent, eepa_constant_pull_off_n, eepa_adhesion_stiffness,
        eepa_adhesion_exponent;  ///< eepa (contact::EepaParameters)
    std::optional<NormalModel> normal;
    std::optional<RollingModel> rolling;
    std::optional<SlipRule> slip_rule;
    /// tabulated: the table read at set-up (file kept for messages), z0, tolerance on μ
    std::shared_ptr<const coupling::TabulatedLaw> tabulated;
    std::optional<std::string> tabulated_law_file;
    std::optional<double> equilibrium_distance_m, tabulated_tabor_tolerance;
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
