// Tabor DEM — staged protocols as data: each stage sets motions, gravity and interaction
// coefficients, runs factories, and ends on the first stop condition that holds.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tabor/dem/interaction.hpp"
#include "tabor/core/vec3.hpp"

namespace tabor::dem {

class Simulation;

/// A stop rule judged on a stage's history of one geometry: (travel_m, force_n) → stop?
using HistoryJudge = std::function<bool(const std::vector<double>& travel_m, const std::vector<double>& force_n)>;

struct StopCondition {
    enum class Kind {
        elapsed,             ///< stage time ≥ value (s)
        geometry_stress,     ///< −F·direction / area compared with value (Pa): compressive stress on a lid
        geometry_force,      ///< −F·direction compared with value (N)
        geometry_position,   ///< position·direction compared with value (m)
        kinetic_energy,      ///< total kinetic energy compared with value (J)
        max_speed,           ///< largest particle speed compared with value (m/s)
        /// the speed that a fraction `quantile` of the particles do not exceed (m/s): a stage can
        /// judge a heap at rest while a few particles still roll away on the floor
        speed_quantile,
        particle_count,      ///< number of bodies (free spheres, and each clump once, as factories count) compared with value
        /// judged on the stage's history of one geometry (its travel along `direction` and the
        /// compressive force −F·direction at each timeseries row) by `judge`, a rule supplied by a
        /// layer above the engine (ScenarioPlugins::history_stops; e.g. the uniaxial plateau)
        history,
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
    /// history: the rule, given travel_m (travel along `direction` since the stage start) and
    /// force_n (−F·direction) at the stage's rows so far. It must be a pure function of the rows,
    /// so that a restarted run (rows are checkpointed) decides identically.
    HistoryJudge judge;

    /// The measured quantity (compared with `value`). Not used for `history`.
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
    std::optional<double> yield_pressure_pa;  ///< thornton_ning
    std::optional<double> eepa_k1, eepa_plasticity_ratio, eepa_exponent, eepa_constant_pull_off_n, eepa_adhesion_stiffness,
        eepa_adhesion_exponent;  ///< eepa (contact::EepaParameters)
    std::optional<NormalModel> normal;
    std::optional<RollingModel> rolling;
    std::optional<SlipRule> slip_rule;
    /// tabulated: the table read at set-up (file kept for messages), z0, tolerance on μ
    std::shared_ptr<const contact::TabulatedLaw> tabulated;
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
