// Tabor verification — single contacts run through the REAL DEM engine (Simulation: neighbour
// list, force loop, velocity Verlet), so that the harness can compare them with the independent
// ODE references. Nothing here computes a contact force itself.
#pragma once

#include <limits>
#include <vector>

#include "tabor/dem/interaction.hpp"
#include "tabor/core/vec3.hpp"

namespace tabor::verification {

/// Two bodies: sphere a, and sphere b (radius_b_m finite) or a rigid flat wall (radius_b_m = +inf;
/// then material b is the wall's, and E = +inf makes it rigid).
struct ProbeBodies {
    dem::Material a{"a", 0, 0, 0};
    dem::Material b{"b", 0, 0, 0};
    double radius_a_m = 0.0;
    double radius_b_m = 0.0;
};

/// An impact: relative normal approach speed, tangential speed of a's centre relative to b, and a's
/// initial spin (b starts without spin), at a time step that is `timestep_fraction` of the
/// Rayleigh step of the smaller sphere.
struct ImpactCase {
    ProbeBodies bodies;
    dem::Interaction law;
    double normal_speed_m_s = 1.0;
    double tangential_speed_m_s = 0.0;
    /// Spins about y, the axis perpendicular to the normal and the tangential motion. Sign
    /// convention of verification/single_contact_ode: the contact-point slip is
    /// v_t = (u_a − u_b) − (l_a ω_a + l_b ω_b), u the tangential centre velocities.
    tabor::Vec3 spin_a_rad_s{};
    tabor::Vec3 spin_b_rad_s{};
    double timestep_fraction = 0.1;
    double max_time_s = 0.0;   ///< 0: 200 Hertz contact durations
    double start_overlap_m = 0.0;  ///< where the law starts to act on approach (for the duration)
    double end_overlap_m = 0.0;    ///< where it stops acting on separation
};

struct ImpactOutcome {
    bool separated = false;           ///< false: captured (stuck) within max_time_s
    double peak_overlap_m = 0.0;
    double peak_force_n = 0.0;        ///< largest repulsive normal force
    double peak_tension_n = 0.0;      ///< largest attractive normal force (positive number; adhesive laws)
    /// From the overlap where the law starts to act (0, or δ_c for EDEM's V1) to the overlap where
    /// it stops (0 for Hertz/DMT, δ_c for JKR), both crossings linearly interpolated between steps.
    double contact_duration_s = 0.0;
    double normal_restitution = 0.0;  ///< −v_n'/v_n of the relative velocity
    double tangential_velocity_after_m_s = 0.0;  ///< of the contact point, relative
    double spin_a_after_rad_s = 0.0;  ///< y component
    double spin_b_after_rad_s = 0.0;
    double centre_tangential_velocity_after_m_s = 0.0;  ///< of a's centre relative to b
    double dissipated_energy_j = 0.0;
    double time_step_s = 0.0;
    std::vector<double> overlap_m, force_n;  ///< one sample per step while interacting
};

/// Run an impact through the engine. For a wall the sphere falls onto a plane z = 0 along −z; for a
/// pair the spheres approach along x.
ImpactOutcome dem_impact(const ImpactCase& c);

/// Quasi-static pull-off under displacement control through the engine: sphere a is made very
/// heavy (its mass and inertia × 1e12, so it does not move) and a flat wall (or, for a pair, a
/// second equally heavy sphere moved by... — here: a wall) approaches at `speed_m_s` to
/// `max_overlap_m`, then withdraws until the contact breaks. The wall's force is recorded.
struct PullOffOutcome {
    std::vector<double> overlap_m, force_n;  ///< force on the sphere along the outward normal (repulsive > 0)
    double pull_off_force_n = 0.0;            ///< largest tension (positive number)
    double separation_overlap_m = 0.0;        ///< overlap at which the force vanished on withdrawal
    double dissipated_energy_j = 0.0;         ///< ∮ F dδ over the cycle
    double time_step_s = 0.0;
};
PullOffOutcome dem_pull_off(const ProbeBodies& bodies, const dem::Interaction& law, double max_overlap_m, double speed_m_s,
                            double timestep_fraction);

/// A sphere on a rigid plane z = 0 under gravity g tilted by `incline_rad` about y (down-slope is
/// +x), started at its static Hertz overlap with down-slope speed u0 and spin ω0 about y (positive
/// rolls down-slope), run for t_end through the engine.
struct RollingCase {
    ProbeBodies bodies;              ///< radius_b_m is ignored: the partner is the plane
    dem::Interaction law;            ///< normal law, friction, rolling model and μ_r
    double incline_rad = 0.0, g_m_s2 = 9.81;
    double u0_m_s = 0.0, omega0_rad_s = 0.0;
    double t_end_s = 0.0;
    double timestep_fraction = 0.2;
    /// the sphere's initial overlap with the plane; NaN: the static Hertz overlap under the normal
    /// component of g (an adhesive law needs its own equilibrium, e.g. JKR's a0²/(3R) at zero load)
    double initial_overlap_m = std::numeric_limits<double>::quiet_NaN();
    bool per_contact_cap = false;  ///< type A by the per-contact cap instead of the default static_kinetic (Simulation::TypeARolling)
};
struct RollingOutcome {
    double u_end_m_s = 0.0, omega_end_rad_s = 0.0;
    double displacement_m = 0.0;     ///< down-slope travel of the centre
    double time_step_s = 0.0;
    std::vector<double> t_s, u_m_s, omega_rad_s;  ///< sampled every ~1 % of t_end
};
RollingOutcome dem_rolling(const RollingCase& c);

}  // namespace tabor::verification
