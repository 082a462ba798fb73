// Tabor DEM — one contact's force and torques: the pure laws of contact_laws.hpp composed into
// the normal, tangential and rolling slots, with the per-contact history they need.
//
// Conventions (one place for all of them):
//  * `normal` is the unit vector from body j to body i; overlap δ > 0 in compression, δ < 0 a gap.
//  * the force returned acts on i; j (or the wall) receives its opposite.
//  * relative velocity at the contact point: v_rel = v_i(c) − v_j(c).
//  * lever arms: the contact point lies at x_i − l_i n and x_j + l_j n, with l = R − δ/2 for a
//    particle pair and l_i = R_i − δ for a wall (the wall surface is the contact plane).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "tabor/laws/parameter_map.hpp"
#include "tabor/laws/contact_laws.hpp"
#include "tabor/dem/interaction.hpp"
#include "tabor/core/vec3.hpp"

namespace tabor::dem {

/// History of one contact. Plain data, written to checkpoints byte for byte.
struct ContactState {
    Vec3 tangential_displacement_m{};  ///< Mindlin spring elongation ξ (in the current tangent plane)
    Vec3 rolling_spring_torque_nm{};   ///< type C spring torque M_k
    double max_overlap_m = 0.0;        ///< largest δ seen (for plastic laws)
    double jkr_sqrt_radius = 0.0;      ///< √a of the last JKR evaluation (m^{1/2}): Newton's start
    double jkr_critical_overlap_m = 0.0;  ///< δ_c of the pair (0: not yet computed)
    std::uint32_t touching = 0;        ///< 1 once the contact has formed (hysteretic JKR)
    std::uint32_t sliding = 0;         ///< 1 if the Coulomb cap was active in the last evaluation
    /// 1: broken but remembered (Thornton–Ning after a break at δ_sep > 0: the surfaces carry the
    /// permanent flat δ_p, no force until they touch again at δ ≥ δ_p; dropped once δ ≤ 0).
    /// The caller keeps such a record (checkpoint format 2) but does not count it as a contact.
    std::uint32_t remembered = 0;
    /// 1 if the pair carried a force at its latest evaluation. Written only while sleeping is on
    /// (Simulation::Sleep): a pair of two sleepers is not evaluated and keeps it (0 otherwise, so
    /// that the checkpoint bytes are defined and a run without sleeping writes the bytes it did).
    std::uint32_t sleep_active = 0;
};

/// True if every byte of `h` is zero (a default-constructed history). The force loop resets a
/// history only where this is false: most pairs it drops are blank already, and not rewriting
/// them saves the stores (88 bytes a pair and step).
inline bool is_blank(const ContactState& h) {
    static_assert(sizeof(ContactState) % sizeof(std::uint64_t) == 0);
    std::uint64_t w[sizeof(ContactState) / sizeof(std::uint64_t)];
    std::memcpy(w, &h, sizeof w);
    std::uint64_t any = 0;
    for (std::uint64_t x : w) any |= x;
    return any == 0;
}

/// What the force loop knows about one contact.
struct ContactInput {
    double overlap_m = 0.0;
    Vec3 normal{};           ///< unit, j → i
    double r_star_m = 0.0;
    double m_star_kg = 0.0;
    double radius_i_m = 0.0, radius_j_m = 0.0;  ///< radius_j = +inf for a wall
    double lever_i_m = 0.0, lever_j_m = 0.0;
    double inertia_i = 0.0, inertia_j = 0.0;    ///< moments of inertia (kg m²); +inf for a wall
    double mass_i = 0.0, mass_j = 0.0;          ///< +inf for a wall
    Vec3 v_rel_contact{};    ///< v_i(c) − v_j(c) at the force time (damping, rolling direction)
    Vec3 omega_i{}, omega_j{};
    /// Relative velocities over the step just taken (displacement / Δt): they increment the
    /// tangential spring and the type C rolling spring. In velocity Verlet these are the half-step
    /// velocities, while the damping uses velocities predicted at the force time (second order).
    Vec3 v_rel_increment{};
    Vec3 omega_rel_increment{};
    /// Type A rolling (Simulation::TypeARolling). false: the torque −μ_r N R ω̂ of this contact,
    /// capped at I|ω|/Δt, is applied here (per_contact_cap). true (static_kinetic): no torque is
    /// applied; the sizes μ_r N R_i, μ_r N R_j are returned in ContactResult::rolling_a_i/j for the
    /// caller, which sums them per body and applies contact::type_a_rolling_torque to the sum.
    bool defer_type_a = false;
};

struct ContactResult {
    bool active = false;      ///< false: no interaction; the history must be dropped
    Vec3 force_on_i{};
    Vec3 torque_i{};
    Vec3 torque_j{};
    double normal_force_n = 0.0;  ///< signed scalar along n (repulsive > 0), damping included
    double contact_radius_m = 0.0;
    /// Tangent stiffness of the normal spring, an upper bound of dF_el/dδ on the branch the contact
    /// is on (N/m), for the stiffness time-step check (Simulation::stiffness_check). Hertz, DMT,
    /// JKR and Thornton–Ning: 2E*a, the Hertz tangent at the contact radius a (JKR's stable branch
    /// has dF/dδ = 2E*a (2a/R − 3s/2)/(2a/R − s/2) ≤ 2E*a with s = √(2πw/(E*a)); Thornton–Ning's
    /// plastic loading is softer, its unloading is JKR on R_p). EEPA: n k δ^{n−1} with k = k2 once
    /// unloaded below δ_max (k1 on the virgin loading branch): k1 and k2 are inputs that the
    /// Rayleigh step, which knows only E, does not bound. Tabulated: 2E*a with the FEM contact
    /// radius a (0 on the approach branch).
    double normal_stiffness_n_m = 0.0;
    /// tabulated law only: the contact left the table's validity (the caller throws, naming it).
    enum class LawError : std::uint8_t { none, above_table, tabor_parameter } law_error = LawError::none;
    double law_error_value = 0.0;  ///< Δ̄ (above_table) or the contact's μ (tabor_parameter)
    /// ContactInput::defer_type_a only: this contact's type A rolling torque sizes on i and j,
    /// μ_r N R_i and μ_r N R_j (N m; 0 on a wall's side). 0 otherwise.
    double rolling_a_i = 0.0, rolling_a_j = 0.0;
};

/// Overlap beyond which (in tension) the law can still act: 0 for Hertz/DMT/hysteretic-on-approach,
/// |δ_c| for EDEM's JKR V1 (attraction before contact) and for the hysteretic JKR once formed.
/// Thornton–Ning: |δ_c| of the largest plastic radius R_p a contact of this R* can reach
/// (contact::thornton_ning_plastic_radius_bound), since δ_sep = δ_p + δ_c(R_p) ≥ δ_c(R_p). EEPA: 0.
inline double interaction_range_m(const PairCoefficients& c, double r_star_m) {
    const double w = c.in.work_of_adhesion_j_m2;
    if (w <= 0.0) return 0.0;
    if (c.in.normal == NormalModel::jkr_edem_v1 || c.in.normal == NormalModel::jkr_hysteretic)
        return -contact::jkr_critical_overlap(w, c.e_star_pa, r_star_m);
    if (c.in.normal == NormalModel::tabulated && c.in.tabulated && c.in.equilibrium_distance_m > 0.0)
        return -c.in.tabulated->delta_min() *
               contact::maugis_scales({r_star_m, c.e_star_pa, w, c.in.equilibrium_distance_m}).approach_m;
    if (c.in.normal == NormalModel::thornton_ning && c.in.yield_pressure_pa > 0.0)
        return -contact::jkr_critical_overlap(
            w, c.e_star_pa, contact::thornton_ning_plastic_radius_bound(w, c.e_star_pa, r_star_m, c.in.yield_pressure_pa));
    return 0.0;
}

/// EDEM's damping coefficient c = −2√(5/6) β √(S m*) ≥ 0 from a pre-computed β
/// (same as `contact::edem_damping_coefficient`, without the logarithm in the hot loop).
inline double damping_coefficient(double beta, double stiffness, double mstar) {
    return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(stiffness * mstar);
}

// ---- normal slot: one function per law (elastic force, contact radius, Coulomb offset) ------

/// What the normal slot hands to the others: the contact radius a, the elastic force F_el and the
/// offset added to it for the Coulomb and rolling load N = max(F_el + F_offset − c_n v_n, 0).
struct NormalSlot {
    double a = 0.0, f_el = 0.0, f_offset = 0.0;
};

/// Each normal law below returns false where it does not act (the history is dropped by the
/// caller, except what the law itself keeps); `r` carries a law error (tabulated only).
inline bool hertz_normal(double d, double rs, double es, NormalSlot& s) {
    if (d <= 0.0) return false;
    s.a = std::sqrt(rs * d);
    s.f_el = (4.0 / 3.0) * es * s.a * d;
    return true;
}

inline bool dmt_normal(double d, double rs, double es, double w, NormalSlot& s) {
    if (d <= 0.0) return false;
    s.a = std::sqrt(rs * d);
    s.f_el = (4.0 / 3.0) * es * s.a * d - 2.0 * M_PI * w * rs;
    s.f_offset = 2.0 * M_PI * w * rs;
    return true;
}

/// jkr_edem_v1 and jkr_hysteretic (they differ only in when the contact forms).
inline bool jkr_normal(const PairCoefficients& c, double d, double rs, ContactState& h, NormalSlot& s) {
    const Interaction& in = c.in;
    const double w = in.work_of_adhesion_j_m2, es = c.e_star_pa;
    if (w <= 0.0) return hertz_normal(d, rs, es, s);  // JKR with w = 0 is Hertz
    if (in.normal == NormalModel::jkr_hysteretic && !h.touching && d < 0.0) return false;  // approaching: no force until first touch
    // δ_c is a constant of the pair: computed once (the scales cost a cbrt) and kept
    const double dc = h.jkr_critical_overlap_m != 0.0 ? h.jkr_critical_overlap_m : contact::jkr_critical_overlap(w, es, rs);
    if (d < dc) return false;  // separated (history dropped by the caller)
    if (in.normal == NormalModel::jkr_hysteretic) h.touching = 1;
    // a(δ): Newton from the previous step's √a; the closed form at first contact and near δ_c
    double sq = h.jkr_sqrt_radius > 0.0 ? contact::jkr_sqrt_radius_newton(d, c.jkr_c, rs, h.jkr_sqrt_radius)
                                        : std::numeric_limits<double>::quiet_NaN();
    if (sq > 0.0) {
        s.a = sq * sq;
    } else {
        s.a = contact::jkr_contact_radius(d, w, es, rs);
        sq = std::sqrt(s.a);
    }
    h.jkr_critical_overlap_m = dc;
    h.jkr_sqrt_radius = sq;
    s.f_el = contact::jkr_force_from_sqrt_radius(sq, c.jkr_c, es, rs);
    s.f_offset = 2.0 * contact::jkr_pull_off_force(w, rs);
    return true;
}

inline bool thornton_ning_normal(const PairCoefficients& c, double d, double rs, ContactState& h, NormalSlot& s) {
    const double w = c.in.work_of_adhesion_j_m2, es = c.e_star_pa, py = c.in.yield_pressure_pa;
    if (!h.touching) {
        if (h.remembered) {  // broken earlier: touches again at δ_p, the first touch of the R_p curve
            if (d < contact::thornton_ning_unloading(h.max_overlap_m, w, es, rs, py).plastic_overlap_m) {
                if (d <= 0.0) h.remembered = 0;  // parted: the caller drops the record
                return false;
            }
        } else if (d < 0.0) {
            return false;  // virgin: forms at δ = 0 (first touch), as jkr_hysteretic
        }
    }
    const contact::ThorntonNingPoint tp = contact::thornton_ning_force(d, std::max(h.max_overlap_m, d), w, es, rs, py);
    if (!tp.in_contact) {  // breaks (δ < δ_sep); still overlapping: remember the flat δ_p
        h.touching = 0;
        h.remembered = d > 0.0 ? 1 : 0;
        h.tangential_displacement_m = {};
        h.rolling_spring_torque_nm = {};
        return false;
    }
    h.touching = 1;
    h.remembered = 0;
    s.a = tp.contact_radius_m;
    s.f_el = tp.force_n;
    s.f_offset = 2.0 * contact::jkr_pull_off_force(w, tp.plastic_radius_m);
    return true;
}

inline bool tabulated_normal(const PairCoefficients& c, double d, double rs, ContactState& h, NormalSlot& s, ContactResult& r) {
    const Interaction& in = c.in;
    const double w = in.work_of_adhesion_j_m2, es = c.e_star_pa;
    const contact::TabulatedLaw& law = *in.tabulated;
    double ds = h.jkr_critical_overlap_m;
    if (ds == 0.0) {
        const contact::MaugisScales sc = contact::maugis_scales({rs, es, w, in.equilibrium_distance_m});
        ds = sc.approach_m;
        if (std::abs(sc.tabor_parameter / law.tabor_parameter() - 1.0) > in.tabulated_tabor_tolerance) {
            r.law_error = ContactResult::LawError::tabor_parameter;
            r.law_error_value = sc.tabor_parameter;
            return false;
        }
    }
    const double x = d / ds;
    const contact::TabulatedEvaluation ev = law.evaluate(x, h.touching ? contact::Branch::contact : contact::Branch::approach);
    if (ev.status == contact::TabulatedEvaluation::Status::above_table) {
        r.law_error = ContactResult::LawError::above_table;
        r.law_error_value = x;
        return false;
    }
    if (ev.status == contact::TabulatedEvaluation::Status::no_interaction) return false;
    h.jkr_critical_overlap_m = ds;
    h.touching = ev.branch == contact::Branch::contact ? 1u : 0u;
    const double fs = M_PI * w * rs;
    // radius scale a_s = (πwR*²/K)^{1/3}; in Maugis units a_s² = δ_s R* exactly
    s.a = ev.point.contact_radius_bar * std::sqrt(ds * rs);
    s.f_el = ev.point.force_bar * fs;
    s.f_offset = -2.0 * std::min(law.pull_off_force_bar(), 0.0) * fs;
    return true;
}

inline bool eepa_normal(const PairCoefficients& c, double d, double rs, const ContactState& h, NormalSlot& s) {
    if (d <= 0.0) return false;
    const contact::EepaParameters& ep = c.in.eepa;
    s.a = std::sqrt(rs * d);
    s.f_el = contact::eepa_force(d, std::max(h.max_overlap_m, d), ep);
    s.f_offset = contact::eepa_coulomb_load(d, s.f_el, ep) - s.f_el;  // −f0 + k_adh δ^χ
    return true;
}

/// The normal law of the interaction. A new law is one function above and one case here (plus
/// its name in interaction.cpp and its range in interaction_range_m).
inline bool normal_slot(const PairCoefficients& c, const ContactInput& q, ContactState& h, NormalSlot& s, ContactResult& r) {
    const double d = q.overlap_m, rs = q.r_star_m;
    switch (c.in.normal) {
        case NormalModel::hertz: return hertz_normal(d, rs, c.e_star_pa, s);
        case NormalModel::dmt: return dmt_normal(d, rs, c.e_star_pa, c.in.work_of_adhesion_j_m2, s);
        case NormalModel::jkr_edem_v1:
        case NormalModel::jkr_hysteretic: return jkr_normal(c, d, rs, h, s);
        case NormalModel::thornton_ning: return thornton_ning_normal(c, d, rs, h, s);
        case NormalModel::tabulated: return tabulated_normal(c, d, rs, h, s, r);
        case NormalModel::eepa: return eepa_normal(c, d, rs, h, s);
    }
    return false;
}

// ---- tangential slot: the Mindlin spring with its Coulomb cap ----------------------------------

/// The tangential force on i; updates the spring ξ and the sliding flag. `cn` is the normal
/// damping coefficient, `load` the Coulomb load N.
inline Vec3 tangential_slot(const PairCoefficients& c, const ContactInput& q, ContactState& h, double a, double vn, double cn, double load,
                            double dt) {
    const Interaction& in = c.in;
    if (!(in.sliding_friction > 0.0 && a > 0.0)) {
        h.tangential_displacement_m = {};
        return {};
    }
    const Vec3& n = q.normal;
    const bool eepa = in.normal == NormalModel::eepa;
    const Vec3 vt = q.v_rel_contact - vn * n;
    // rotate the stored spring into the current tangent plane, keeping its length
    Vec3 xi = h.tangential_displacement_m;
    const double len0_sq = norm2(xi);
    xi -= dot(xi, n) * n;
    const double len1_sq = norm2(xi);
    if (len1_sq > 0.0) xi *= std::sqrt(len0_sq / len1_sq);
    const Vec3 vi = q.v_rel_increment;
    xi += (vi - dot(vi, n) * n) * dt;
    const double s_t = 8.0 * c.g_star_pa * a;
    // c_t ∝ √(S_t m*) = c_n √(S_t/S_n) = c_n √(4G*/E*) wherever S_n = 2E*a (all but EEPA)
    const double ct = eepa ? damping_coefficient(c.damping_beta, s_t, q.m_star_kg) : cn * c.tangential_damping_ratio;
    Vec3 ft = -s_t * xi - ct * vt;
    const double cap = in.sliding_friction * load;
    const double ftn = norm(ft);
    h.sliding = 0;
    if (ftn > cap) {
        // Slip: the force is the Coulomb cap along the trial force (no damping while sliding).
        // spring_carries_cap: the spring alone carries it (ξ = −F_t/S_t). Resetting the spring
        // so that spring + damping equal the cap (the LAMMPS rule) makes ξ ∝ a^{-1/2} at first
        // touch, where c_t|v_t| ≫ μN, and the trial force then flips from step to step:
        // verified against CVODE, that rule lost 10–13 % of the sliding impulse of Chung & Ooi
        // tests 6 and 8. spring_capped: the spring is only shortened, along its own direction,
        // to the cap (SlipRule: spring_carries_cap stores the damping force as spring energy).
        ft = (ftn > 0.0 ? cap / ftn : 0.0) * ft;
        if (in.slip_rule == SlipRule::spring_carries_cap) {
            xi = -ft / s_t;
        } else {
            const double spring = s_t * norm(xi);
            if (spring > cap) xi *= cap / spring;
        }
        h.sliding = 1;
    }
    h.tangential_displacement_m = xi;
    return ft;
}

// ---- rolling slot: type A (constant torque) or type C (elastic–plastic spring–dashpot) ---------

/// Type A: τ = −μ_r N R ω̂ on each body with its own spin. Deferred (ContactInput::defer_type_a,
/// the rule static_kinetic): only the sizes μ_r N R are returned, for the per-body rule
/// contact::type_a_rolling_torque. Otherwise (per_contact_cap) each contact's torque is capped
/// here at I|ω|/Δt so that it cannot reverse the spin within one step; below |ω| = μ_r N R Δt/I
/// that is a viscous torque I ω/Δt, under which a body creeps at ω ≈ T Δt/I (contact_laws.hpp).
inline void rolling_type_a(const ContactInput& q, double mur, double load, double dt, ContactResult& r) {
    if (q.defer_type_a) {
        r.rolling_a_i = mur * load * q.radius_i_m;
        if (std::isfinite(q.inertia_j)) r.rolling_a_j = mur * load * q.radius_j_m;
        return;
    }
    const double wi = norm(q.omega_i);
    if (wi > 0.0) {
        double tau = mur * load * q.radius_i_m;
        tau = std::min(tau, q.inertia_i * wi / dt);
        r.torque_i -= (tau / wi) * q.omega_i;
    }
    const double wj = norm(q.omega_j);
    if (wj > 0.0 && std::isfinite(q.inertia_j)) {
        double tau = mur * load * q.radius_j_m;
        tau = std::min(tau, q.inertia_j * wj / dt);
        r.torque_j -= (tau / wj) * q.omega_j;
    }
}

/// Type C (Ai et al. 2011): spring M_k with k_r = 2.25 S_n μ_r² R*², cap μ_r R* N, damping
/// switched off while the spring is at its cap.
inline void rolling_type_c(const PairCoefficients& c, const ContactInput& q, ContactState& h, double s_n, double load, double dt,
                           ContactResult& r) {
    const double mur = c.in.rolling_friction, rs = q.r_star_m;
    const Vec3& n = q.normal;
    Vec3 wr = q.omega_i - q.omega_j;
    wr -= dot(wr, n) * n;  // rolling part only (twisting is not resisted here)
    Vec3 wr_inc = q.omega_rel_increment;
    wr_inc -= dot(wr_inc, n) * n;
    Vec3 mk = h.rolling_spring_torque_nm;
    const double len0 = norm(mk);
    mk -= dot(mk, n) * n;
    const double len1 = norm(mk);
    if (len1 > 0.0) mk *= len0 / len1;
    const double kr = contact::rolling_stiffness_type_c(s_n, mur, rs);
    mk -= kr * dt * wr_inc;
    const double mmax = mur * rs * load;
    const double mkn = norm(mk);
    bool at_cap = false;
    if (mkn > mmax) {
        mk = (mkn > 0.0 ? mmax / mkn : 0.0) * mk;
        at_cap = true;
    }
    h.rolling_spring_torque_nm = mk;
    Vec3 md{};
    if (!at_cap) {
        // reduced rolling inertia about the contact point (Ai et al. 2011, eq. 18)
        const double ii = q.inertia_i + q.mass_i * q.radius_i_m * q.radius_i_m;
        const double ij = std::isfinite(q.inertia_j) ? q.inertia_j + q.mass_j * q.radius_j_m * q.radius_j_m : INFINITY;
        const double ir = std::isfinite(ij) ? 1.0 / (1.0 / ii + 1.0 / ij) : ii;
        md = -(c.in.rolling_damping_ratio * 2.0 * std::sqrt(ir * kr)) * wr;
    }
    r.torque_i += mk + md;
    r.torque_j -= mk + md;
}

inline void rolling_slot(const PairCoefficients& c, const ContactInput& q, ContactState& h, double s_n, double load, double dt,
                         ContactResult& r) {
    if (!(c.in.rolling_friction > 0.0)) return;
    if (c.in.rolling == RollingModel::type_a) rolling_type_a(q, c.in.rolling_friction, load, dt, r);
    else if (c.in.rolling == RollingModel::type_c) rolling_type_c(c, q, h, s_n, load, dt, r);
}

// ---- the contact: normal slot, its damping and load, then the tangential and rolling slots ----

/// Evaluate one contact and update its history. `dt` is the time step (history increments).
///
/// Normal slot: Hertz F = 4/3 E*√R* δ^{3/2}; JKR F(a) = 4E*a³/(3R*) − √(8πwE*a³) with a(δ) from
/// `contact::jkr_contact_radius`; DMT F = Hertz − 2πwR*. Damping (EDEM): F_d = −2√(5/6) β √(S_n m*) v_n
/// with S_n = 2E*a, a the contact radius (√(R*δ) for Hertz/DMT, the JKR radius for JKR).
/// Tangential slot (Mindlin no-slip, EDEM): F_t = −S_t ξ − 2√(5/6) β √(S_t m*) v_t, S_t = 8G*a,
/// Coulomb cap μ N with N = max(F_n + F_offset, 0), F_offset = 2F_c = 3πwR* for JKR (Thornton 1991:
/// μ|F_JKR + 2F_c|), 2πwR* for DMT, 0 for Hertz. On slip the force is the cap along the trial
/// force (no tangential damping while sliding); ξ is then reset so that the spring alone carries
/// the cap (SlipRule::spring_carries_cap, the default) or only shortened to it (spring_capped).
/// Thornton–Ning (contact::thornton_ning_force, history δ_max = max_overlap_m): forms at δ = 0 like
/// jkr_hysteretic, breaks at δ_sep = δ_p + δ_c(R_p); damping stiffness S_n = 2E*a with its current
/// contact radius; Coulomb offset 2 × (3/2)πwR_p = 3πwR_p (Thornton 1991's rule with the current R_p).
/// EEPA (contact::eepa_force): acts for δ > 0; the Mindlin slot uses the geometric radius a = √(R*δ)
/// (EDEM's tangential stiffness multiplier is 1); damping stiffness S_n = n k1 δ^{n−1} (Thakur et al.
/// 2014 use k1 for n = 1; EDEM's formula −2√(5/6)β√(S_n m*) as for the other laws); Coulomb load
/// measured from the adhesive branch, N = f − f0 + k_adh δ^χ (contact::eepa_coulomb_load).
/// A Thornton–Ning contact that breaks while the bodies still overlap (δ_sep > 0, i.e. δ_p > |δ_c(R_p)|)
/// keeps its record (`remembered`): no force until δ ≥ δ_p again, where it re-forms on the R_p
/// curve (jump to −(8/9)(3/2)πwR_p, as the JKR first touch); at δ ≤ 0 it is dropped. Without this
/// a virgin contact would form at once at δ > 0 and kick the bodies apart with the plastic force.
/// Tabulated (laws/tabulated_law.hpp): F = P̄(Δ̄, branch)·πwR*, Δ̄ = δ/δ_s, δ_s =
/// (π²w²R*/K²)^{1/3}, K = 4E*/3; the branch lives in `touching` (0 approach, 1 contact: jump-in at
/// Δ̄_in, jump-out at Δ̄_out); δ_s of the contact is computed once and kept in
/// `jkr_critical_overlap_m` (its role for the JKR laws: a per-contact constant), and at that first
/// evaluation the contact's μ = (R*w²/(E*²z0³))^{1/3} is checked against the table's (relative
/// tolerance `tabulated_tabor_tolerance`); Δ̄ > Δ̄_max is refused. Both errors are reported through
/// ContactResult::law_error (the force loop throws, naming the particles and species). Damping and
/// Mindlin use the FEM contact radius a = Ā·(πwR*²/K)^{1/3} (0 on the approach branch: no damping
/// or friction before the neck forms); the Coulomb offset is 2|P̄_pull-off|πwR* (Thornton's rule
/// μ|F + 2F_c| with the table's pull-off as F_c). No history layout change: checkpoint format
/// unchanged for ContactState.
/// An EEPA contact lasts while δ > 0. A dropped record is forgotten: touching again later is virgin.
/// Rolling slot: type A τ_i = −μ_r N R_i ω̂_i (and τ_j likewise with the particle's own ω_j):
/// with ContactInput::defer_type_a only the sizes μ_r N R_i, μ_r N R_j are returned (the caller
/// applies contact::type_a_rolling_torque to each body's sum), otherwise each is capped here so
/// that it cannot reverse the spin within one step (|τ| ≤ I|ω|/Δt); type C (Ai et al. 2011): M_k += −k_r Δθ_r, k_r = 2.25 S_n μ_r² R*²,
/// |M_k| ≤ μ_r R* N, damping −η_r 2√(I_r k_r) ω_r (switched off while the spring is at its cap).
/// The same N (adhesion-augmented normal load) is used for rolling as for sliding: a documented choice.
inline ContactResult evaluate_contact(const PairCoefficients& c, const ContactInput& q, ContactState& h, double dt) {
    ContactResult r;
    NormalSlot ns;
    if (!normal_slot(c, q, h, ns, r)) return r;
    const Interaction& in = c.in;
    const double d = q.overlap_m;
    r.active = true;
    r.contact_radius_m = ns.a;
    if (d > h.max_overlap_m) h.max_overlap_m = d;

    const Vec3& n = q.normal;
    const double vn = dot(q.v_rel_contact, n);
    const bool eepa = in.normal == NormalModel::eepa;
    const double s_n = eepa ? in.eepa.exponent * in.eepa.k1 * std::pow(std::max(d, 0.0), in.eepa.exponent - 1.0) : 2.0 * c.e_star_pa * ns.a;
    r.normal_stiffness_n_m = eepa && d < h.max_overlap_m ? s_n / (1.0 - in.eepa.plasticity_ratio) : s_n;
    const double cn = damping_coefficient(c.damping_beta, s_n, q.m_star_kg);
    const double fn = ns.f_el - cn * vn;
    const double load = std::max(ns.f_el + ns.f_offset - cn * vn, 0.0);  // normal load for the Coulomb cap
    r.normal_force_n = fn;

    const Vec3 ft = tangential_slot(c, q, h, ns.a, vn, cn, load, dt);
    r.force_on_i = fn * n + ft;
    r.torque_i = -q.lever_i_m * cross(n, ft);
    r.torque_j = -q.lever_j_m * cross(n, ft);

    rolling_slot(c, q, h, s_n, load, dt, r);
    return r;
}

}  // namespace tabor::dem
