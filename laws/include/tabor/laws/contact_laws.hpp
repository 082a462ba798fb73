// Tabor DEM — contact laws as pure functions of plain numbers (SI units throughout).
//
// Every function here is a side-effect-free map from numbers to a number, so it can be tested
// without a simulation. The force loop wraps them. Symbols follow docs/contact_physics.md:
//   w   work of adhesion (J/m^2), Johnson's notation; EDEM's "interfacial energy" Gamma = w/2
//   E*  contact (effective) modulus, G* effective shear modulus, R* effective radius, m* mass
//   delta  normal overlap (> 0 when the undeformed surfaces interpenetrate), a contact radius
// Forces are normal forces with repulsion positive.
//
// References (cited per function):
//   [J85]  K.L. Johnson, Contact Mechanics, Cambridge University Press (1985), ch. 4 and 5.6.
//   [JKR]  K.L. Johnson, K. Kendall, A.D. Roberts, Proc. R. Soc. Lond. A 324 (1971) 301.
//   [DMT]  B.V. Derjaguin, V.M. Muller, Yu.P. Toporov, J. Colloid Interface Sci. 53 (1975) 314.
//   [M92]  D. Maugis, J. Colloid Interface Sci. 150 (1992) 243 (JKR/DMT in Maugis units).
//   [TN98] C. Thornton, Z. Ning, Powder Technol. 99 (1998) 154 (JKR adhesive impact, W = 7.09...).
//   [EDEM] EDEM Theory Reference Guide (DEM Solutions / Altair), Hertz-Mindlin (no slip) and
//          Hertz-Mindlin with JKR; the damping and stiffness forms are those of Tsuji et al.,
//          Powder Technol. 71 (1992) 239, with the Mindlin tangential stiffness.
//   [Ai11] J. Ai, J.-F. Chen, J.M. Rotter, J.Y. Ooi, Powder Technol. 206 (2011) 269, model C (EPSD).
//   [LXT05] Y. Li, Y. Xu, C. Thornton, Powder Technol. 160 (2005) 219 (Rayleigh time step), as
//          used by EDEM.
//   [T97]  C. Thornton, J. Appl. Mech. 64 (1997) 383 (elastic-perfectly plastic spheres: limiting
//          contact pressure, plastic loading, unloading with an enlarged radius R_p, e(v)).
//   [Th14] S.C. Thakur, J.P. Morrissey, J. Sun, J.F. Chen, J.Y. Ooi, Granular Matter 16 (2014) 383
//          (the Edinburgh elasto-plastic adhesion model, EEPA; as in EDEM since 2018).
// Equation numbers are not quoted where they were not checked against the printed source.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

namespace tabor::contact {

// ---------------------------------------------------------------------------------------------
// Effective properties
// ---------------------------------------------------------------------------------------------

/// Contact modulus  E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)   [J85, ch. 4].
/// E2 = +inf (a rigid body) is allowed and gives E1/(1 - nu1^2). Symmetric in the two bodies.
double effective_modulus(double E1, double nu1, double E2, double nu2);

/// Effective shear modulus as EDEM and Mindlin define it:
///   1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 = 2(2 - nu1)(1 + nu1)/E1 + 2(2 - nu2)(1 + nu2)/E2
/// with G = E/(2(1 + nu))  [EDEM; Mindlin, J. Appl. Mech. 16 (1949) 259]. E2 = +inf allowed.
double effective_shear_modulus(double E1, double nu1, double E2, double nu2);

/// Effective radius R* = R1 R2/(R1 + R2), evaluated as 1/(1/R1 + 1/R2) so that R2 = +inf
/// (a flat wall) gives exactly R1 [J85, ch. 4]. Symmetric.
double effective_radius(double R1, double R2);

/// Effective (reduced) mass m* = m1 m2/(m1 + m2), evaluated as 1/(1/m1 + 1/m2); m2 = +inf
/// (an immovable wall) gives m1. Symmetric.
double effective_mass(double m1, double m2);

/// Shear modulus of an isotropic solid, G = E/(2(1 + nu)).
inline double shear_modulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

/// Rayleigh time step  dt_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766),  G = E/(2(1+nu)):
/// the time a Rayleigh wave needs to cross a particle of radius R; EDEM's rule [EDEM; LXT05]. Use it for the smallest
/// particle and take a fraction (20-40 %) as the integration step.
double rayleigh_time_step(double radius, double density, double E, double nu);

// ---------------------------------------------------------------------------------------------
// The EDEM surface-energy convention: the one place where it is converted.
// EDEM's "interfacial (surface) energy" Gamma in its JKR law is half of Johnson's work of
// adhesion w (F_pull-off = 1.5 pi w R* = 3 pi Gamma R*); see data/pa6_sls_powder.toml
// [convention]. LAMMPS `pair granular jkr` uses the same half-value convention.
// ---------------------------------------------------------------------------------------------

/// w = 2 Gamma  (Gamma = EDEM interfacial energy, J/m^2).
constexpr double work_of_adhesion_from_edem_interfacial_energy(double edem_gamma) { return 2.0 * edem_gamma; }
/// Gamma = w/2.
constexpr double edem_interfacial_energy_from_work_of_adhesion(double w) { return 0.5 * w; }

// ---------------------------------------------------------------------------------------------
// Hertz-Mindlin (no slip), as EDEM defines it
// ---------------------------------------------------------------------------------------------

/// Hertz normal force F = (4/3) E* sqrt(R*) delta^{3/2} for delta > 0, and 0 for delta <= 0
/// [J85, ch. 4; Hertz 1882].
double hertz_force(double overlap, double Estar, double Rstar);

/// Hertz contact radius a = sqrt(R* delta) for delta > 0, 0 otherwise [J85, ch. 4].
double hertz_contact_radius(double overlap, double Rstar);

/// Normal contact stiffness S_n = dF/d delta = 2 E* a (Hertz, with a = sqrt(R* delta)) [EDEM; J85].
inline double normal_contact_stiffness(double contact_radius, double Estar) { return 2.0 * Estar * contact_radius; }

/// Tangential (Mindlin no-slip) stiffness S_t = 8 G* a [EDEM; Mindlin 1949].
inline double tangential_contact_stiffness(double contact_radius, double Gstar) { return 8.0 * Gstar * contact_radius; }

/// EDEM damping ratio parameter beta = ln e / sqrt(ln^2 e + pi^2) for a coefficient of restitution
/// 0 <= e <= 1 [EDEM; Tsuji et al. 1992]. beta <= 0; beta(1) = 0; beta(0) = -1 (limit, returned
/// exactly); increasing in e. Values e > 1 give beta > 0 (energy injection) and are not meant.
double edem_damping_beta(double restitution);

/// EDEM damping coefficient c = -2 sqrt(5/6) beta sqrt(S m*) >= 0 for a spring of stiffness S
/// (S_n or S_t) and reduced mass m*; the damping force is F_d = -c v_rel [EDEM].
double edem_damping_coefficient(double restitution, double stiffness, double mstar);

// ---------------------------------------------------------------------------------------------
// JKR in Johnson's notation (w = work of adhesion, J/m^2). All from [JKR], [J85 sec. 5.6], [M92];
// collected in PHYSICS_NOTES.md. Preconditions for all: w >= 0, E* > 0, R* > 0, all finite.
// ---------------------------------------------------------------------------------------------

/// Load-controlled pull-off force (magnitude) F_c = (3/2) pi w R* [JKR]. It is the minimum of
/// jkr_force over a, reached at a = a0/4^{1/3}.
inline double jkr_pull_off_force(double w, double Rstar) { return 1.5 * std::numbers::pi * w * Rstar; }

/// Contact radius at zero load, a0 = (9 pi w R*^2 / (2 E*))^{1/3} [JKR]; there delta = a0^2/(3R*).
double jkr_zero_load_contact_radius(double w, double Estar, double Rstar);

/// Contact radius at first touch (delta = 0): a^3 = 2 pi w R*^2/E* (from delta(a) = 0);
/// F there is -(8/9) F_c [M92; PHYSICS_NOTES].
double jkr_first_touch_contact_radius(double w, double Estar, double Rstar);

/// Displacement-controlled separation overlap (< 0 for w > 0; the minimum of delta(a)):
///   delta_c = -(3/4) (pi^2 w^2 R*/E*^2)^{1/3} = -a0^2/(2 6^{1/3} R*)  [M92; PHYSICS_NOTES],
/// with F = -(5/9) F_c there. Returns 0 for w = 0.
double jkr_critical_overlap(double w, double Estar, double Rstar);

/// Contact radius at delta_c (the turning point of delta(a)): a_c = a0/6^{2/3}.
double jkr_critical_contact_radius(double w, double Estar, double Rstar);

/// JKR overlap for a contact radius a >= 0:  delta = a^2/R* - sqrt(2 pi w a / E*)  [JKR; J85 5.6].
inline double jkr_overlap(double a, double w, double Estar, double Rstar) {
    return a * a / Rstar - std::sqrt(2.0 * std::numbers::pi * w * a / Estar);
}

/// JKR force for a contact radius a >= 0 (repulsive positive):
///   F = 4 E* a^3/(3 R*) - sqrt(8 pi w E* a^3)  [JKR; J85 5.6].
inline double jkr_force(double a, double w, double Estar, double Rstar) {
    return 4.0 * Estar * a * a * a / (3.0 * Rstar) - std::sqrt(8.0 * std::numbers::pi * w * Estar * a * a * a);
}

/// Contact radius on the stable (larger-a) branch of delta = a^2/R* - sqrt(2 pi w a/E*), in
/// closed form (Ferrari's solution of the quartic in sqrt(a), evaluated in double and rearranged
/// so that the only cancellation near the turning point is delta - delta_c itself).
///   Domain: delta >= jkr_critical_overlap(w, E*, R*) (the very same double comparison callers
///   should make). For delta < delta_c there is no contact on the stable branch: returns NaN.
///   w = 0 reduces exactly to Hertz, sqrt(R* delta) for delta > 0 and 0 for delta <= 0.
/// Accuracy (tests/dem/test_contact_laws.cpp, against a __float128 root for the same double
/// delta): relative error <= 1e-12 (measured max 2.3e-13) for (delta - delta_c)/|delta_c| from
/// 1e-6 to 1e12; closer to delta_c the problem itself is ill-conditioned (da/d delta -> inf,
/// cond = |delta/a da/d delta|) and the bound is 1e-12 + 4 eps cond (measured max 1.5 eps cond,
/// down to 1e-14). Backward error |delta(a) - delta| <= 5.3e-15 max(|delta|, |delta_c|).
/// Cost: two cbrt and four sqrt in double (a long-double path is kept only for w/E* so small
/// that the scales underflow in double).
double jkr_contact_radius(double overlap, double w, double Estar, double Rstar);

/// δ_c (jkr_critical_overlap) and, for overlap ≥ δ_c, a(δ) (jkr_contact_radius; NaN below δ_c),
/// from one evaluation of the scales (R* c)^{1/3}: what the force loop needs per JKR contact.
/// w = 0: δ_c = 0 and the Hertz radius.
struct JkrState {
    double critical_overlap;
    double contact_radius;
};
JkrState jkr_state(double overlap, double w, double Estar, double Rstar);

/// The square root s = √a of the stable-branch JKR contact radius by Newton's method from a guess
/// (the force loop's previous step). In s the JKR overlap is a quartic without roots or powers:
///   f(s) = s⁴/R* − c s − δ = 0,   c = √(2πw/E*)   [JKR; J85 5.6 with a = s²],
/// f'(s) = 4s³/R* − c, f'' = 12 s²/R* > 0: on the stable branch (f' > 0) Newton converges
/// monotonically after at most one overshoot, quadratically (relative error e → 1.5 e² for
/// s ≫ s_c). It stops when a step is below 2⁻⁴⁴ s (the next error is then far below eps) and
/// returns NaN — the caller uses the closed form `jkr_contact_radius` — when the iterate comes
/// within s³ ≤ 1.25 s_c³ of the turning point (4 s_c³ = c R*: f' is small and δ(a) ill-conditioned
/// there), or after 8 iterations. Cost: about one division per iteration, no cbrt or sqrt; a step
/// of the force loop changes s by ~1e-3 relative or less, so 2–3 iterations.
inline double jkr_sqrt_radius_newton(double overlap, double c, double Rstar, double s_guess) {
    double s = s_guess;
    const double inv_r = 1.0 / Rstar;
    for (int it = 0; it < 8; ++it) {
        const double s3 = s * s * s;
        const double fp = 4.0 * s3 * inv_r - c;
        if (!(fp > 0.25 * c)) return std::numeric_limits<double>::quiet_NaN();
        const double ds = (s3 * s * inv_r - c * s - overlap) / fp;
        s -= ds;
        if (std::abs(ds) <= 0x1p-44 * s) return s;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

/// JKR force from s = √a (repulsive positive): F = 4E* s⁶/(3R*) − 2E* c s³ with c = √(2πw/E*)
/// (the same law as jkr_force: √(8πwE* a³) = 2E* c s³), without a square root.
inline double jkr_force_from_sqrt_radius(double s, double c, double Estar, double Rstar) {
    const double s3 = s * s * s;
    return Estar * s3 * (4.0 * s3 / (3.0 * Rstar) - 2.0 * c);
}

/// Energy dissipated in one displacement-controlled JKR cycle (contact made at delta = 0 with the
/// jump to -(8/9) F_c, separation at delta_c with the jump from -(5/9) F_c to 0):
///   W = int_{delta_c}^{0} (-F) d delta = pi^{5/3} (6 2^{2/3} + 1)/10 (w^5 R*^4/E*^2)^{1/3}
///     = 7.0922 (w^5 R*^4 / E*^2)^{1/3}.
/// The constant is the exact value of the integral (derivation in the .cpp); [TN98] quote 7.09.
double jkr_hysteresis_energy(double w, double Estar, double Rstar);

/// Exact constant of jkr_hysteresis_energy: pi^{5/3} (6 2^{2/3} + 1)/10 = 7.09219597186...
double jkr_hysteresis_constant();

// ---------------------------------------------------------------------------------------------
// DMT
// ---------------------------------------------------------------------------------------------

/// DMT force F = (4/3) E* sqrt(R*) delta^{3/2} - 2 pi w R* for delta > 0; 0 for delta <= 0
/// [DMT; M92]. Documented choice: the contact (and its adhesion) breaks at delta = 0; the
/// attraction outside contact of the full DMT theory is not modelled.
double dmt_force(double overlap, double w, double Estar, double Rstar);

/// DMT pull-off force (magnitude) F = 2 pi w R* [DMT].
inline double dmt_pull_off_force(double w, double Rstar) { return 2.0 * std::numbers::pi * w * Rstar; }

// ---------------------------------------------------------------------------------------------
// Rolling resistance
// ---------------------------------------------------------------------------------------------

/// Rolling stiffness of the elastic-plastic spring-dashpot rolling model (type C):
///   k_r = 2.25 k_n mu_r^2 R_r^2  [Ai11, model C; after Iwashita & Oda 1998],
/// k_n the normal contact stiffness, mu_r the rolling friction coefficient, R_r the rolling radius.
inline double rolling_stiffness_type_c(double normal_stiffness, double rolling_friction, double rolling_radius) {
    return 2.25 * normal_stiffness * rolling_friction * rolling_friction * rolling_radius * rolling_radius;
}

/// Type A rolling resistance of one body as a static/kinetic friction of its spin, the torque
/// applied in one velocity-Verlet step (V: any 3-vector with +, −, scalar · and an ADL `dot`).
///
/// The continuous law. Each type A contact k of body i resists its spin with a torque of size
/// μ_r N_k R_i along −ω̂_i (EDEM's τ = −μ_r N R ω̂, the body's OWN spin), so all of them act along
/// one direction and add to one torque of size S = Σ_k μ_r N_k R_i. As for Coulomb friction:
///   ω ≠ 0:  τ = −S ω̂                                   (kinetic: rolling, braked by S)
///   ω = 0:  τ = −T_other  if |T_other| ≤ S               (static: the body does not start to roll)
///           else S along −T_other                         (it starts to roll)
/// where T_other is the sum of the body's other torques (the contact forces' levers, type C,
/// ...). A body under a driving torque below the threshold S does not roll.
///
/// The discrete rule. Velocity Verlet gives ω_{n+3/2} = ω_{n+1/2} + (Δt/I)(T_other + τ), so the
/// torque that stops the spin within the step is
///   τ_stop = −(I ω_{n+1/2}/Δt + T_other).
/// If |τ_stop| ≤ S the friction can supply it: τ = τ_stop (stick; ω_{n+3/2} = 0 to rounding).
/// Otherwise it saturates: τ = S τ_stop/|τ_stop| (roll). Once I|ω|/Δt ≫ |T_other| the direction
/// of τ_stop is −ω̂ and τ = −S ω̂, the kinetic law; at rest (ω = 0) it is the static law above.
/// As Δt → 0 at fixed ω ≠ 0, I|ω|/Δt → ∞: the rule converges to the continuous law.
///
/// Why not a cap per contact. Capping each contact at min(μ_r N_k R_i, I|ω|/Δt) (EDEM's device
/// against the sign function's chatter; run.type_a_rolling = "per_contact_cap") makes the torque
/// the viscous I ω/Δt wherever |ω| < S Δt/I. Under a steady driving torque T < S that reaches
/// ω_{n+1} = ω_n + (Δt/I)(T − I ω_n/Δt) = T Δt/I: the body rolls on for ever at a spin
/// proportional to the time step instead of sticking. And K contacts each allowed to stop the spin
/// change it by −K ω a step (a period-2 chatter for K ≥ 2). Both need the per-body sum S and
/// T_other, which one contact does not know: hence a rule on the body, after all its contacts.
///
/// `momentum_half` is the body's angular momentum at the half step, L_{n+1/2} (I ω_{n+1/2} for a
/// sphere; the lab-frame L of a clump, which NO_SQUISH advances by Δt T over a step like a
/// sphere's I ω); S ≥ 0 (0: no type A contact, no torque).
template <class V>
V type_a_rolling_torque_from_momentum(double S, const V& momentum_half, double dt, const V& T_other) {
    if (!(S > 0.0)) return V{};
    const V stop = -(momentum_half / dt + T_other);
    const double s2 = dot(stop, stop);
    if (s2 <= S * S) return stop;
    return (S / std::sqrt(s2)) * stop;
}

/// The same for a sphere of moment of inertia I spinning at ω_{n+1/2}: L = I ω.
template <class V>
V type_a_rolling_torque(double S, double I, const V& omega_half, double dt, const V& T_other) {
    return type_a_rolling_torque_from_momentum(S, I * omega_half, dt, T_other);
}

// ---------------------------------------------------------------------------------------------
// Thornton–Ning (1998): elastic–plastic adhesive spheres [TN98; non-adhesive limit T97]
//
// The model, as implemented (the relations are those of [TN98] sec. 2–3 and [T97] sec. 2; their
// equation numbers are not quoted because they were not checked against the printed pages):
//  * Elastic loading on the JKR curve (radius R*) until the Hertzian part of the JKR pressure,
//    whose centre value is 2E*a/(πR*), reaches the limiting contact pressure p_y:
//        a_y = π p_y R*/(2 E*),  δ_y = δ_JKR(a_y; R*),  F_y = F_JKR(a_y; R*).
//    (w = 0: Hertz, δ_y = a_y²/R*, F_y = π³p_y³R*²/(6E*²) [T97].) Tabor choice, where a_y is below
//    the first-touch radius (small R*: a_y ∝ R*, a_touch ∝ R*^{2/3}) the yield point is the first
//    touch itself, so that the law stays continuous.
//  * Plastic loading (δ > δ_y, δ = δ_max): the force grows linearly with the contact area,
//        F = F_y + π p_y (a² − a_y²),  with  a² − a_y² = R*(δ − δ_y),
//    i.e. linearly with the overlap, slope π p_y R* [T97; TN98].
//  * Unloading and reloading below δ_max: elastic JKR with an enlarged radius R_p, through the
//    point of maximum load (a_p, F_max):
//        R_p = 4E* a_p³ / (3 (F_max + √(8πwE*a_p³))),   δ − δ_p = a²/R_p − √(2πwa/E*),
//        F = 4E*a³/(3R_p) − √(8πwE*a³),   δ_p = δ_max − (a_p²/R_p − √(2πwa_p/E*)).
//    (w = 0: R_p = 4E*a_p³/(3F_max) [T97].) Below yield R_p = R*, δ_p = 0 (plain JKR).
//  * Adhesion grows with plastic deformation: the load-controlled pull-off is (3/2)πwR_p; under
//    displacement control the contact breaks at δ_sep = δ_p + δ_c(R_p) with
//    δ_c(R_p) = −(3/4)(π²w²R_p/E*²)^{1/3} (w = 0: at δ_p, where F = 0).
// The history is δ_max alone (the largest overlap of the contact): every other quantity of the
// unloading curve is a function of it.
// ---------------------------------------------------------------------------------------------

/// Yield point of the Thornton–Ning law (see the block comment): contact radius a_y, overlap δ_y,
/// force F_y. Preconditions: w ≥ 0, E*, R*, p_y > 0.
struct ThorntonNingYield {
    double contact_radius_m;
    double overlap_m;
    double force_n;
};
ThorntonNingYield thornton_ning_yield(double w, double Estar, double Rstar, double yield_pressure);

/// The elastic unloading curve after a maximum overlap δ_max (≥ 0): the point of maximum load
/// (a_p, F_max), R_p, δ_p, the displacement-controlled separation overlap δ_sep and the
/// load-controlled pull-off (3/2)πwR_p. For δ_max ≤ δ_y: R_p = R*, δ_p = 0.
struct ThorntonNingUnloading {
    double max_overlap_m;
    double max_force_n;             ///< F at δ_max on the loading curve
    double contact_radius_at_max_m; ///< a_p
    double plastic_radius_m;        ///< R_p ≥ R*
    double plastic_overlap_m;       ///< δ_p ≥ 0
    double separation_overlap_m;    ///< δ_sep = δ_p + δ_c(R_p)
    double pull_off_force_n;        ///< (3/2) π w R_p (magnitude)
};
ThorntonNingUnloading thornton_ning_unloading(double max_overlap, double w, double Estar, double Rstar, double yield_pressure);

/// Force on the virgin loading curve at δ = δ_max ≥ 0: JKR for δ ≤ δ_y, F_y + πp_yR*(δ − δ_y) above.
/// Its contact radius: a(δ) of JKR, and √(a_y² + R*(δ − δ_y)) above yield.
struct ThorntonNingPoint {
    bool in_contact;   ///< false: separated (δ < δ_sep); force and radius are then 0
    double force_n;
    double contact_radius_m;
    double plastic_radius_m;  ///< R_p of the unloading curve in use (R* on the loading curve below yield)
};
ThorntonNingPoint thornton_ning_loading(double overlap, double w, double Estar, double Rstar, double yield_pressure);

/// The law with its history: the force at overlap δ after the largest overlap `max_overlap`
/// (the caller passes max(history, δ); δ ≥ max_overlap means loading). Unloading points with
/// δ < δ_sep are separated. An adhesive contact forms at δ = 0 (as jkr_hysteretic; the caller
/// enforces that, this function does not know whether the contact has formed).
ThorntonNingPoint thornton_ning_force(double overlap, double max_overlap, double w, double Estar, double Rstar,
                                      double yield_pressure);

/// An upper bound of R_p over all δ_max ≤ R* (for the interaction range): from
/// F_max + √(8πwE*a_p³) ≥ (2/3)π p_y a_p² on the plastic branch, R_p ≤ 2E*a_p/(π p_y), with
/// a_p² ≤ a_y² + R*² ; and R_p ≥ R*. Returns max(R*, 2E*√(a_y² + R*²)/(π p_y)).
double thornton_ning_plastic_radius_bound(double w, double Estar, double Rstar, double yield_pressure);

// ---------------------------------------------------------------------------------------------
// EEPA, the Edinburgh elasto-plastic adhesion model [Th14] (EDEM's "Edinburgh Elasto-Plastic
// Adhesion"), with its own symbols: k1 loading stiffness (N/m^n), λ_p plasticity ratio, k2 =
// k1/(1 − λ_p) unloading/reloading stiffness, n exponent, f0 constant pull-off force (N, ≤ 0),
// k_adh adhesive stiffness (N/m^χ), χ adhesive-branch exponent. Force (repulsive positive) for
// δ > 0 after the largest overlap δ_max ≥ δ:
//     f = f0 + k1 δ^n                 loading           (k2(δ^n − δ_p^n) ≥ k1 δ^n, i.e. δ = δ_max)
//     f = f0 + k2 (δ^n − δ_p^n)       unloading/reloading (k1 δ^n > k2(δ^n − δ_p^n) > −k_adh δ^χ)
//     f = f0 − k_adh δ^χ              adhesive branch   (−k_adh δ^χ ≥ k2(δ^n − δ_p^n))
// with the plastic overlap δ_p = δ_max (1 − k1/k2)^{1/n} = δ_max λ_p^{1/n} [Th14 sec. 2]. Written
// as f = max(f0 − k_adh δ^χ, min(f0 + k1δ^n, f0 + k2(δ^n − δ_p^n))): the same three branches. The
// contact acts for δ > 0 only; the history is δ_max.
// ---------------------------------------------------------------------------------------------

struct EepaParameters {
    double k1 = 0.0;                  ///< loading stiffness, N/m^n (> 0)
    double plasticity_ratio = 0.0;    ///< λ_p ∈ [0, 1)
    double exponent = 1.5;            ///< n ≥ 1
    double constant_pull_off_n = 0.0; ///< f0 ≤ 0
    double adhesion_stiffness = 0.0;  ///< k_adh ≥ 0, N/m^χ
    double adhesion_exponent = 1.0;   ///< χ > 0
};

/// k2 = k1/(1 − λ_p) [Th14].
inline double eepa_unloading_stiffness(const EepaParameters& p) { return p.k1 / (1.0 - p.plasticity_ratio); }

/// δ_p = δ_max λ_p^{1/n} [Th14].
double eepa_plastic_overlap(double max_overlap, const EepaParameters& p);

/// The EEPA force at overlap δ > 0 after the largest overlap max_overlap (≥ δ; δ = max_overlap is
/// loading). Returns 0 for δ ≤ 0 (no contact).
double eepa_force(double overlap, double max_overlap, const EepaParameters& p);

/// The Coulomb normal load of EEPA, "including adhesion": the force measured from the adhesive
/// branch at the same overlap, N = f − (f0 − k_adh δ^χ) ≥ 0 [Th14 sec. 2, as recalled: the
/// printed form was not checked]. Zero on the adhesive branch.
double eepa_coulomb_load(double overlap, double normal_force, const EepaParameters& p);

}  // namespace tabor::contact
