// Tabor verification — SUNDIALS CVODE references for one contact (SI units).
//
// Written independently of the DEM force loop (dem/contact_force.hpp): the same MODEL (equations
// documented there and in docs/contact_physics.md), different CODE. Only the pure, separately
// tested functions of dem/contact_laws.hpp are shared (F(δ), a(δ), β(e), E*, G*, R*).
// Integration: CVODE Adams–Moulton (Newton, dense DQ Jacobian), rtol = 1e-12 by default, absolute
// tolerances scaled by the Hertz overlap/velocity of the problem; contact, separation, peak,
// stick↔slip and rest events are CVODE root functions (CVodeRootInit), and the right-hand side is
// switched at each event (CVodeReInit).
//
// Sign conventions: δ > 0 in compression; the normal force F_n is repulsive positive and includes
// damping; v_n = dδ/dt > 0 on approach. Planar motion: tangential axis x, spin ω about the axis for
// which the contact-point velocity of body i is u_i − l_i ω_i (positive ω rolls in +x).
#pragma once

#include <memory>
#include <string>
#include <limits>
#include <vector>

#include "tabor/laws/tabulated_law.hpp"

#include "tabor/dem/interaction.hpp"

namespace tabor::verification {

using NormalLaw = dem::NormalModel;  ///< hertz, jkr_edem_v1, jkr_hysteretic, dmt

/// One body of a two-body contact. A wall: radius, mass and inertia = +inf.
struct Body {
    double radius = 0.0;
    double mass = 0.0;
    double inertia = 0.0;
    bool wall() const;
};
/// Solid sphere: m = 4/3 π R³ ρ, I = 2/5 m R².
Body sphere(double radius, double density);
/// Immovable flat wall (R = m = I = +inf).
Body wall();

/// Effective contact data (E*, G*, R*, m*) and the two bodies.
struct ContactPair {
    Body i, j;
    double e_star = 0.0, g_star = 0.0, r_star = 0.0, m_star = 0.0;
};
/// Sphere–sphere (or sphere–wall when j is wall()) with E*, G* from contact_laws
/// (1/E* = Σ(1−ν²)/E, 1/G* = Σ(2−ν)/G); E2 = +inf gives a rigid wall.
ContactPair make_pair(const Body& i, double E_i, double nu_i, const Body& j, double E_j, double nu_j);

/// The normal law and its parameters.
struct NormalModelSpec {
    NormalLaw law = NormalLaw::hertz;
    double work_of_adhesion = 0.0;  ///< w (J/m²), Johnson's convention
    bool damping = false;           ///< EDEM damping −2√(5/6) β √(S_n m*) v_n, S_n = 2E*a
    double restitution = 1.0;       ///< e that sets β = ln e/√(ln²e + π²)
};

/// Overlap at which the interaction starts on approach (0; δ_c for jkr_edem_v1) and ends on
/// separation (0 for hertz/dmt; δ_c for both JKR variants).
double interaction_start_overlap(const NormalModelSpec& s, const ContactPair& p);
double interaction_end_overlap(const NormalModelSpec& s, const ContactPair& p);

/// Integrator settings.
struct OdeSettings {
    double rtol = 1e-12;
    double atol_scale = 1e-3;     ///< atol_i = rtol·atol_scale·(scale of component i)
    double t_max = 0.0;           ///< 0: 1000 × (Hertz α/v) of the problem
    bool stop_on_energy_capture = true;  ///< stop as captured once E_mech < U(δ_end) (cannot separate)
    double sample_dt = 0.0;       ///< > 0: force–overlap samples every sample_dt (dense output)
    bool record_steps = false;    ///< also record every internal CVODE step
};

struct Sample {
    double t, overlap, overlap_rate, force, elastic_force;
};

// ---------------------------------------------------------------------------------------------
// (a) Normal impact
// ---------------------------------------------------------------------------------------------

/// Normal impact at relative approach speed v_in (at the start overlap). ODE in the relative
/// coordinate:  m* δ̈ = −F_n,  F_n = F_el(δ) + c(a) δ̇,  c = −2√(5/6)β√(2E*a m*)  [EDEM; Tsuji 1992],
/// F_el: hertz 4/3E*√R*δ^{3/2}; dmt Hertz − 2πwR*; JKR 4E*a³/(3R*) − √(8πwE*a³) with a(δ) the
/// stable-branch radius [JKR; contact_laws]. jkr_edem_v1 acts from δ = δ_c on approach and on
/// separation; jkr_hysteretic starts at δ = 0 on the JKR branch (jump to −8/9 F_c) and breaks at δ_c.
/// Events: separation δ = δ_end (δ̇ < 0), peak overlap δ̇ = 0, peak force dF_n/dt = 0 (regularised),
/// energy capture. State (δ, δ̇, W_damp).
struct NormalImpactResult {
    bool separated = false;
    bool captured = false;        ///< no separation: energy below the separation barrier, or t_max
    double impact_speed = 0.0;
    double rebound_speed = 0.0;
    double restitution = 0.0;     ///< rebound/impact speed
    double peak_overlap = 0.0;
    double peak_force = 0.0;      ///< max F_n (elastic + damping)
    double peak_elastic_force = 0.0;  ///< F_el at the peak overlap
    double contact_duration = 0.0;    ///< from the start overlap to separation (NaN if captured)
    double dissipated_energy = 0.0;   ///< ½m*(v_in² − v_out²); captured: ½m*v_in² + U(δ_start) − U(δ_end)
    double damping_work = 0.0;        ///< ∫ c δ̇² dt
    double max_energy_error = 0.0;    ///< max |½m*δ̇² + U(δ) + W_damp − E0| / (½m*v_in² + |U(δ_start)|)
    long steps = 0;
    std::vector<Sample> samples;

    /// The end of an impact integration at time t with δ̇ = v_end: if `separated`, the rebound
    /// speed −v_end, e, the duration t and ½m*(v_in² − v_end²); otherwise captured, with a NaN
    /// duration (the captured dissipated energy is the caller's: it depends on the law).
    void finish(double t, double v_end, double m_star) {
        if (separated) {
            rebound_speed = -v_end;
            restitution = rebound_speed / impact_speed;
            contact_duration = t;
            dissipated_energy = 0.5 * m_star * (impact_speed * impact_speed - v_end * v_end);
        } else {
            captured = true;
            contact_duration = std::numeric_limits<double>::quiet_NaN();
        }
    }
};
NormalImpactResult normal_impact(const ContactPair& p, const NormalModelSpec& s, double v_in,
                                 const OdeSettings& o = {});

/// Normal impact with the `tabulated` law (laws/tabulated_law.hpp): the same ODE,
/// m* δ̈ = −F_el(δ, branch) − c(a) δ̇, with F_el = P̄(δ/δ_s, branch)·πwR* and the contact radius
/// a = Ā·(πwR*²/K)^{1/3} from the table (δ_s = (π²w²R*/K²)^{1/3}, K = 4E*/3; parameter_map.hpp),
/// c = −2√(5/6)β√(2E*a m*) (EDEM, as for the other laws; a = 0 on the approach branch). The branch is
/// the ODE's discrete state, switched at CVODE roots: approach → contact at δ = Δ̄_in δ_s (δ̇ > 0),
/// contact → approach at δ = Δ̄_out δ_s (δ̇ < 0); it starts at δ_min = Δ̄_min δ_s with v_in and
/// separates when δ falls back to δ_min. The force is the table's monotone cubic (C¹ within a
/// branch), evaluated by the same TabulatedLaw as the DEM: what is verified is the DEM's
/// integration, scaling and branch switching, not the table. contact_duration is δ_min → δ_min;
/// max_energy_error is not computed (0). Throws if the contact goes deeper than the table.
struct TabulatedImpactSpec {
    std::shared_ptr<const contact::TabulatedLaw> table;
    double work_of_adhesion = 0.0;      ///< w (J/m²)
    double equilibrium_distance = 0.0;  ///< z0 (m): only to check μ against the table's
    bool damping = false;
    double restitution = 1.0;
};
NormalImpactResult tabulated_normal_impact(const ContactPair& p, const TabulatedImpactSpec& s, double v_in, const OdeSettings& o = {});

/// Elastic potential U(δ) = ∫_{δ_end}^{δ} F_el dδ' of the law (closed form in a), so that
/// ½m*δ̇² + U + W_damp is conserved. Hertz (8/15)E*√R*δ^{5/2}; DMT minus 2πwR*δ; JKR
/// [8E*a⁵/(15R*²) − (2/7)(AD+BC)a^{7/2} + πwa²] − (same at a_c) with A = 4E*/(3R*), B = √(8πwE*),
/// C = 2/R*, D = ½√(2πw/E*).
double elastic_potential(const ContactPair& p, const NormalModelSpec& s, double overlap);

// ---------------------------------------------------------------------------------------------
// (b) Oblique impact with the Mindlin spring and Coulomb cap
// ---------------------------------------------------------------------------------------------

/// Tangential model: S_t = 8G*a, F_t = −S_t ξ − c_t v_t in stick (ξ̇ = v_t), c_t = −2√(5/6)β√(S_t m*)
/// [EDEM; Mindlin 1949]; Coulomb cap |F_t| ≤ μN, N = max(F_n + F_offset, 0), F_offset = 3πwR* (JKR,
/// Thornton 1991), 2πwR* (DMT), 0 (Hertz) — as documented in dem/contact_force.hpp. In slip
/// F_t = σμN; what the spring stores while slipping is the slip rule (`SlipRule`).
///
/// `SlipRule::spring_carries_cap` is the Δt → 0 limit of the DEM's rule (contact_force.hpp: on
/// slip ξ = −F_t/S_t, no damping). With c_t > 0 it has three modes, with P = −S_tξ the spring force:
///  * stick: ξ̇ = v_t, F_t = P − c_t v_t, while |P − c_t v_t| ≤ μN;
///  * gross slip (σv_t < 0, sliding against the force): P = σμN, F_t = σμN. A step's trial force
///    is then μN + c_t|v_t| + O(Δt) > μN, so it lasts until v_t = 0 — no root of a slip rate, and
///    no singular start at a damped first touch (ξ = −σμN/S_t stays finite as a → 0);
///  * cap-limited stick (σv_t > 0: after v_t has reversed, the spring unloads while the cap μN
///    shrinks faster than the stuck spring force). A DEM step whose trial force reaches the cap
///    sets the spring back to carry the cap alone (P = σμN); the next step's force is then
///    σ(μN − c_t|v_t|), a finite margin c_t|v_t| below the cap, so stick goes on until the margin
///    is used up again: a sawtooth of finite period c_t|v_t|/|d(margin)/dt| that does not
///    shrink with Δt (seen step by step in the DEM, Chung & Ooi test 6 at ω = −1 rad/s: the force
///    ratio climbs 0.82 → 1.00, resets, drops to 0.61). The reference therefore stays in stick and
///    applies the reset, ξ = −σμN/S_t, at each root of the stick function with σv_t > 0
///    (`spring_resets`). If c_t|v_t| ≥ 2μN at such a root, the reset force would pass the cap the
///    other way: the DEM then slides against v_t (gross slip with −σ; this is how N → 0 is met at
///    separation). A Filippov sliding mode (F_t held at σμN) is NOT the limit: it left the DEM
///    converging to 2.5 % off the reference at that point, against 0.05 % with the resets.
/// Events: stick → gross slip (σv_t < 0) or a reset (σv_t > 0) when |P − c_t v_t| reaches μN;
/// gross slip → stick at v_t = 0, the spring at the cap (F_t continuous); separation. Without
/// damping the resets have zero margin: gross slip and cap-limited stick are then the one slaved
/// slip mode, leaving it when σ(ξ̇_slaved − v_t) reaches 0, and both rules coincide.
///
/// `SlipRule::spring_and_damper_carry_cap` (the LAMMPS-type rule: on slip the spring is reset so
/// that spring + damper equal the cap): one slaved slip mode ξ = −(F_t + c_t v_t)/S_t, leaving slip
/// when the plastic slip rate reaches 0 (regularised by a·dδ/da > 0). At a damped first touch with
/// c_t|v_t| > μN its continuous limit is singular (ξ_slaved ∝ a^{-1/2}); the reference then slides
/// (F_t = σμN) until either c_t|v_t| falls to μN (where ξ_slaved = 0: stick starts from ξ = 0) or
/// ordinary slip is consistent (the slip-rate function becomes positive). Kept to show what the
/// choice of rule does (a DEM step with that rule lost 10–13 % of the sliding impulse of Chung & Ooi
/// tests 6 and 8: contact_force.hpp).
enum class SlipRule { spring_carries_cap, spring_and_damper_carry_cap };

struct ObliqueSpec {
    NormalModelSpec normal;
    double friction = 0.0;          ///< μ
    bool tangential_damping = true; ///< with the same β as the normal damping (if normal.damping)
    bool lever_from_overlap = true; ///< lever l = R − δ/2 (pair) or R − δ (wall) as the DEM; false: l = R
    SlipRule slip_rule = SlipRule::spring_carries_cap;  ///< the DEM's (see above)
};
struct ObliqueInitial {
    double normal_speed = 0.0;       ///< approach speed v_n > 0
    double tangential_velocity = 0.0;///< relative tangential velocity of the centres u_i − u_j
    double omega_i = 0.0, omega_j = 0.0;
};
struct ObliqueEvent { double t; std::string what; };
struct ObliqueImpactResult {
    bool separated = false;
    double normal_restitution = 0.0;
    double vt_out = 0.0;                 ///< relative tangential velocity of the centres after
    double omega_i_out = 0.0, omega_j_out = 0.0;
    double contact_vt_in = 0.0, contact_vt_out = 0.0;  ///< contact-point tangential velocity
    double tangential_restitution = 0.0;  ///< contact_vt_out / contact_vt_in
    double rebound_angle_deg = 0.0;       ///< atan(contact_vt_out / v_n,out) (Chung–Ooi: recoil angle of the contact point)
    double rebound_angle_centre_deg = 0.0;///< atan(vt_out / v_n,out)
    double contact_duration = 0.0;
    double tangential_dissipated_energy = 0.0; ///< kinetic-energy loss minus the normal loss ½m*(v_n² − v_n'²)
    double tangential_damping_work = 0.0;      ///< ∫ c_t v_t² dt over the stick phases
    bool singular_start = false;   ///< damped first touch with c_t|v_t| > μN (singular only for the LAMMPS-type rule)
    int stick_slip_transitions = 0;
    long spring_resets = 0;        ///< cap-limited stick events (SlipRule::spring_carries_cap with damping)
    std::vector<ObliqueEvent> events;
    long steps = 0;
};
ObliqueImpactResult oblique_impact(const ContactPair& p, const ObliqueSpec& s, const ObliqueInitial& init,
                                   const OdeSettings& o = {});

// ---------------------------------------------------------------------------------------------
// (c) Rolling
// ---------------------------------------------------------------------------------------------

/// Type A (EDEM standard): a sphere on a rigid plane inclined at θ (N = m g cos θ, rigid normal
/// contact), Coulomb friction μ (rigid: sliding F_t = −μN sign(v_c), or the rolling constraint
/// v_c = u − Rω = 0 while |F_t| ≤ μN) and the rolling torque τ = −μ_r N R ω̂ while spinning, a
/// static torque |τ| ≤ μ_r N R at ω = 0 [Ai11 model A]. Events: v_c = 0, ω = 0, u = 0.
/// Closed forms: μ = 0: ω(t) = ω0 − 5μ_r g t/(2R); rolling: ω̇ = −5μ_r g/(7R); on the incline the
/// sphere stays at rest iff μ_r ≥ tan θ (and μ large enough); rolls with u̇ = (5/7)g(sin θ − μ_r cos θ).
struct RollingAInput {
    double radius = 0.0, density = 0.0;
    double friction = 0.0, rolling_friction = 0.0;
    double incline_rad = 0.0;
    double g = 9.81;
    double u0 = 0.0, omega0 = 0.0;  ///< down-slope velocity, spin (positive rolls down-slope)
    double t_end = 1.0;
};
struct RollingTrace { double t, u, omega; std::string mode; };
struct RollingAResult {
    double u_end = 0.0, omega_end = 0.0;
    double t_rolling_start = -1.0;  ///< time pure rolling began (−1: never)
    double t_spin_stop = -1.0;      ///< time ω reached 0 (−1: never)
    double t_rest = -1.0;           ///< time the sphere came to rest (−1: never)
    bool at_rest = false;
    std::vector<RollingTrace> events;
};
RollingAResult rolling_type_a(const RollingAInput& in, const OdeSettings& o = {});

/// Type C (Ai et al. 2011, EPSD): a sphere on a rigid plane in static Hertz contact under the load N
/// (contact radius a = (3NR/(4E*))^{1/3}; R* = R), rolling without slip about the contact point:
///   I_r θ̈ = M_k + M_d,  Ṁ_k = −k_r θ̇ (|M_k| ≤ μ_r R* N, slaved at the cap), M_d = −η_r 2√(I_r k_r) θ̇
///   (off at the cap), k_r = 2.25 S_n μ_r² R*², S_n = 2E*a, I_r = I + mR² (rolling about the contact
///   point, Ai11 eq. 18; sphere–plane). Events: cap reached, θ̇ = 0 (unloading), rest.
/// Closed form (elastic): θ(t) = (ω0/ω_d) e^{−η ω_n t} sin ω_d t, ω_n = √(k_r/I_r), ω_d = ω_n√(1−η²).
struct RollingCInput {
    double radius = 0.0, density = 0.0;
    double E_star = 0.0;            ///< sphere–plane contact modulus
    double normal_load = 0.0;       ///< N (> 0) used for the cap; the contact radius is Hertz's for this load
    double rolling_friction = 0.0;  ///< μ_r
    double damping_ratio = 0.3;     ///< η_r
    double omega0 = 0.0;
    double t_end = 0.0;             ///< 0: 20 periods 2π/ω_n
};
struct RollingCResult {
    double k_r = 0.0, I_r = 0.0, omega_n = 0.0, moment_cap = 0.0, contact_radius = 0.0;
    double theta_end = 0.0, omega_end = 0.0;
    double theta_at_first_stop = 0.0;  ///< rotation at the first θ̇ = 0
    double t_first_stop = -1.0;
    int cap_events = 0;
    std::vector<Sample> samples;   ///< (t, θ, θ̇, M_k + M_d, M_k) when sample_dt > 0
};
RollingCResult rolling_type_c(const RollingCInput& in, const OdeSettings& o = {});

// ---------------------------------------------------------------------------------------------
// (d) Quasi-static pull-off under displacement control
// ---------------------------------------------------------------------------------------------

/// Displacement-controlled (quasi-static, no inertia) load–unload cycle of an adhesive law: the
/// approach from far away to δ_max and back until the contact breaks. Paths: jkr_hysteretic 0 for
/// δ < 0 on approach, then the JKR branch, breaking at δ_c; jkr_edem_v1 the JKR branch from δ_c both
/// ways; dmt Hertz − 2πwR* for δ > 0 both ways, breaking at δ = 0; hertz no adhesion.
/// Energy per cycle W = ∮ F dδ (loading work − unloading work), by Gauss–Legendre quadrature in the
/// variable s = √a (the integrand F(a)δ'(a)·2s is a polynomial in s: exact up to rounding).
struct PullOffResult {
    double pull_off_force = 0.0;     ///< max tension (magnitude) on the unloading path
    double overlap_at_pull_off = 0.0;
    double separation_overlap = 0.0; ///< δ at which the contact breaks on unloading
    double force_before_break = 0.0; ///< F just before it breaks (jumps to 0)
    double loading_work = 0.0, unloading_work = 0.0;
    double dissipated_energy = 0.0;  ///< loading − unloading work
    std::vector<Sample> loading, unloading;  ///< (t = path parameter, δ, 0, F, F)
};
PullOffResult pull_off_displacement_control(const ContactPair& p, const NormalModelSpec& s, double max_overlap,
                                            int samples_per_branch = 200);

}  // namespace tabor::verification
