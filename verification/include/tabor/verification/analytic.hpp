// Tabor verification — analytic references for the contact laws (SI units; w = work of adhesion).
//
// These are closed forms (or, for Maugis–Dugdale, a bracketed root of a closed-form equation) that
// share no code with the DEM force loop. Symbols follow docs/contact_physics.md: R*, E*, m*
// effective radius, modulus, mass; K = 4E*/3; w = work of adhesion (EDEM's Γ = w/2).
//
// References:
//   [J85]  K.L. Johnson, Contact Mechanics, CUP (1985), ch. 4 (Hertz), 5.6 (JKR), 11.4 (impact).
//   [JKR]  K.L. Johnson, K. Kendall, A.D. Roberts, Proc. R. Soc. Lond. A 324 (1971) 301.
//   [DMT]  B.V. Derjaguin, V.M. Muller, Yu.P. Toporov, J. Colloid Interface Sci. 53 (1975) 314.
//   [M92]  D. Maugis, J. Colloid Interface Sci. 150 (1992) 243 (the Dugdale model; Maugis units).
//   [JG97] K.L. Johnson, J.A. Greenwood, J. Colloid Interface Sci. 192 (1997) 326 (adhesion map;
//          the same three MD equations written in Ā, m, λ).
//   [TN98] C. Thornton, Z. Ning, Powder Technol. 99 (1998) 154 (JKR impact: W, v_s, e(v)).
//   [CO11] Y.C. Chung, J.Y. Ooi, Granular Matter 13 (2011) 643 (gross-sliding formulas).
//   [SB77] A.R. Savkoor, G.A.D. Briggs, Proc. R. Soc. Lond. A 356 (1977) 103 (the effect of a
//          tangential force on the contact of elastic solids in adhesion).
//   [J97]  K.L. Johnson, Proc. R. Soc. Lond. A 453 (1997) 163 (adhesion and friction of a smooth
//          elastic sphere on a plane: the Savkoor–Briggs balance and its limits).
#pragma once

#include <vector>

namespace tabor::verification {

// ---------------------------------------------------------------------------------------------
// Hertz elastic impact
// ---------------------------------------------------------------------------------------------

/// Exact Hertz impact-duration constant  C = 2 ∫_0^1 dx/√(1 − x^{5/2}) = (4/5) B(2/5, 1/2)
///   = (4/5) Γ(2/5) Γ(1/2)/Γ(9/10) = 2.943275...   so that t_c = C α/v  [J85 §11.4].
/// (The usual 2.868 (m*²/(R*E*²v))^{1/5} is the same result with α substituted.)
double hertz_duration_constant();

struct HertzImpact {
    double peak_overlap = 0.0;  ///< α = (15 m* v²/(16 E* √R*))^{2/5}
    double peak_force = 0.0;    ///< P = (4/3) E* √R* α^{3/2}
    double duration = 0.0;      ///< t_c = hertz_duration_constant() · α / v
};

/// Elastic (undamped) Hertz impact at relative approach speed v > 0, from energy conservation
/// ½ m* v² = (8/15) E* √R* α^{5/2} and the quadrature of ½ m* δ̇² = ½ m* v² − (8/15)E*√R* δ^{5/2}
/// [J85 §11.4; benchmark inputs: data/impact_benchmarks.md].
HertzImpact hertz_impact(double v, double Estar, double Rstar, double mstar);

/// First-order (small-damping) restitution of the EDEM-damped Hertz impact. The scaled equation
/// x'' = −(5/4) x^{3/2} − (5/2)|β| x^{1/4} x' (x = δ/α, τ = t v/α) is velocity-independent; the
/// energy lost along the undamped path is (5/2)|β| · 2∫_0^1 x^{1/4}√(1 − x^{5/2}) dx = π|β|
/// (in units ½ m* v²·2), so  e = √(1 − 2π|β|) + O(β²) = 1 − π|β| + O(β²), β = ln e_in/√(ln²e_in + π²).
/// Derivation in analytic.cpp (this is why EDEM's factor √(5/6) exists: it matches the linear
/// spring–dashpot to first order). Returns √(1 − 2π|β|) (first order only).
double edem_hertz_restitution_first_order(double input_restitution);

// ---------------------------------------------------------------------------------------------
// JKR and DMT special points (Johnson's w) — closed forms, independent of contact_laws.cpp
// ---------------------------------------------------------------------------------------------

struct JkrSpecialPoints {
    double a0 = 0.0;                  ///< zero-load contact radius (9πwR*²/(2E*))^{1/3}            [JKR]
    double pull_off_force = 0.0;      ///< load-controlled pull-off F_c = (3/2)πwR* (magnitude)        [JKR]
    double a_pull_off = 0.0;          ///< a0/4^{1/3}                                                  [J85 5.6]
    double overlap_pull_off = 0.0;    ///< δ at a0/4^{1/3}: a²/R* − √(2πwa/E*)
    double a_first_touch = 0.0;       ///< δ = 0: a³ = 2πwR*²/E*                                       [M92]
    double force_first_touch = 0.0;   ///< −(8/9) F_c                                                  [M92]
    double critical_overlap = 0.0;    ///< δ_c = −(3/4)(π²w²R*/E*²)^{1/3} (displacement control)       [M92]
    double a_critical = 0.0;          ///< a0/6^{2/3}
    double force_critical = 0.0;      ///< −(5/9) F_c                                                  [M92]
};
/// All the JKR special points, from the Maugis-unit forms P̄ = Ā³ − √(6Ā³), Δ̄ = Ā² − (2/3)√(6Ā)
/// with Ā = a/(πwR*²/K)^{1/3}, Δ̄ = δ/(π²w²R*/K²)^{1/3}, P̄ = F/(πwR*)  [M92; PHYSICS_NOTES].
JkrSpecialPoints jkr_special_points(double w, double Estar, double Rstar);

/// Energy lost in one elastic JKR cycle (contact at δ = 0, separation at δ_c):
///   W = ∫_{δc}^{0} (−F) dδ, integrated in closed form in Maugis units:
///   ∫(−P̄)dΔ̄ = [(2√6/3)Ā^{7/2} − (2/5)Ā⁵ − Ā²] from Ā³ = 1/6 to Ā³ = 8/3, times πwR*(π²w²R*/K²)^{1/3}
///   = 7.0922 (w⁵R*⁴/E*²)^{1/3}   [TN98 quote 7.09].
double jkr_cycle_energy(double w, double Estar, double Rstar);
/// The constant of jkr_cycle_energy, evaluated from the closed form above (7.09219597...).
double jkr_cycle_energy_constant();

/// Critical sticking velocity of a JKR impact [TN98]: ½ m* v_s² = W  ⇒  v_s = √(2W/m*), with W the
/// elastic-cycle energy (jkr_cycle_energy). Below v_s the particles stick (elastic, undamped cycle).
double jkr_sticking_velocity(double w, double Estar, double Rstar, double mstar);

/// Thornton–Ning restitution above the sticking velocity: e(v) = √(1 − (v_s/v)²) for v > v_s, 0
/// otherwise [TN98, from ½m*v'² = ½m*v² − W]. Exact for an undamped hysteretic JKR cycle; only
/// approximate once damping also dissipates (damping adds loss, so the true v_s is larger).
double thornton_ning_restitution(double v, double v_s);

/// DMT pull-off force (magnitude) 2πwR*  [DMT].
double dmt_pull_off(double w, double Rstar);

// ---------------------------------------------------------------------------------------------
// Maugis–Dugdale (1992)
// ---------------------------------------------------------------------------------------------

/// Maugis scales: a = Ā·a_scale, δ = Δ̄·delta_scale, F = P̄·force_scale  [M92].
struct MaugisScales {
    double a_scale = 0.0;      ///< (πwR*²/K)^{1/3}, K = 4E*/3
    double delta_scale = 0.0;  ///< (π²w²R*/K²)^{1/3}
    double force_scale = 0.0;  ///< πwR*
};
MaugisScales maugis_scales(double w, double Estar, double Rstar);

/// Maugis' transition parameter λ = 2σ0 (9R*/(16πwE*²))^{1/3} = σ0 (9R*/(2πwE*²))^{1/3}
/// (σ0 the Dugdale cohesive stress; work of adhesion w = σ0 h0)  [M92; JG97].
double maugis_lambda(double sigma0, double w, double Estar, double Rstar);

/// One point of the MD curve for parameter λ at contact radius Ā (Maugis units).
struct MaugisPoint {
    double A = 0.0;      ///< Ā
    double m = 0.0;      ///< c/a, c the outer radius of the cohesive zone (m ≥ 1; +inf at Ā = 0)
    double c = 0.0;      ///< m·Ā (finite at Ā = 0)
    double P = 0.0;      ///< P̄
    double Delta = 0.0;  ///< Δ̄
};

/// The three Maugis–Dugdale equations (M92 eqs. 6.17, 6.18, 6.21 in JG97's form):
///   (1) λĀ²/2 [√(m²−1) + (m²−2) arctan√(m²−1)] + (4λ²Ā/3)[√(m²−1) arctan√(m²−1) − m + 1] = 1
///   (2) P̄ = Ā³ − λĀ² [√(m²−1) + m² arctan√(m²−1)]
///   (3) Δ̄ = Ā² − (4/3) λ Ā √(m²−1)
/// (1) is solved for s = √(m²−1) ∈ (0, ∞) by a bracketed Brent root (the left side is strictly
/// increasing in m for Ā, λ > 0; proof in analytic.cpp). Ā = 0 uses the limit c̄ = mĀ:
/// λ(π/4)c̄² + (4λ²/3)(π/2 − 1)c̄ = 1, P̄ = −(π/2)λc̄², Δ̄ = −(4/3)λc̄. λ > 0, Ā ≥ 0.
MaugisPoint maugis_dugdale_point(double lambda, double A);

/// The MD curve at the given Ā values.
std::vector<MaugisPoint> maugis_dugdale_curve(double lambda, const std::vector<double>& A_values);

/// Load-controlled pull-off force P̄_c(λ) = −min_{Ā≥0} P̄(Ā) (a positive number): grid search on
/// Ā ∈ [0, 3] then golden-section refinement (to ~1e-12 in Ā). λ → 0 gives 2 (DMT), λ → ∞ gives
/// 1.5 (JKR)  [M92 Fig. 4; JG97]. `A_at_min` (optional) receives the minimising Ā (it tends to 0 as
/// λ → 0: 0.0002 at λ = 1e-4, 0.20 at 0.1, 0.90 at 1, 1.1447 = 1.5^{1/3} in the JKR limit).
double maugis_dugdale_pull_off(double lambda, double* A_at_min = nullptr);

/// Displacement-controlled separation: the minimum of Δ̄(Ā) along the curve (the jump-out point
/// when the approach is imposed), with its Ā. JKR limit (λ → ∞): Δ̄_c = −3·6^{-2/3} = −0.9086 at
/// Ā = 6^{-1/3}, i.e. δ_c = −(3/4)(π²w²R*/E*²)^{1/3} [M92]; DMT limit (λ → 0): Δ̄ → −∞ (the
/// Dugdale zone reaches out without bound), so only moderate λ are meaningful.
MaugisPoint maugis_dugdale_min_approach(double lambda);

// ---------------------------------------------------------------------------------------------
// Adhesive contact under a tangential force: the Savkoor–Briggs energy balance
// ---------------------------------------------------------------------------------------------

/// The three stiffness coefficients of a circular contact of radius a that the energy balance
/// needs, each a ratio that is independent of a on a half-space (self-similarity):
///   normal     = k_n/a       the flat punch (frictionless, bonded edge): 2E*  [J85 ch. 3]
///   tangential = k_t/a       the no-slip patch under a tangential force: 8G*  [Mindlin 1949]
///   hertz      = P_H R*/a³   the Hertz force of a contact circle of radius a: 4E*/3  [J85 ch. 4]
/// The closed forms give savkoor_briggs_coefficients(E*, G*); a resolved solid (the 3-D FEM
/// block) gives its own measured values, and the same balance then says what that solid predicts.
struct AdhesivePatchCoefficients {
    double normal = 0.0;      ///< k_n/a (Pa)
    double tangential = 0.0;  ///< k_t/a (Pa)
    double hertz = 0.0;       ///< P_H R*/a³ (Pa)
};

/// The closed-form coefficients {2E*, 8G*, 4E*/3} (E*, G* of the pair, contact_laws.hpp).
AdhesivePatchCoefficients savkoor_briggs_coefficients(double Estar, double Gstar);

/// Contact radius of an adhesive sphere contact under a normal load P (compressive positive) and
/// a tangential force T, the interface bonded (no slip), from Griffith's balance G = w at the edge
/// [SB77; J97 §2]. The contact is the Hertz field of radius a plus a flat punch that carries
/// P_p = P_H(a) − P; with the compliance method (at fixed loads, dA = 2πa da, k ∝ a):
///   G = P_p²/(4π c_n a³) + T²/(4π c_t a³)   (c_n = k_n/a, c_t = k_t/a; the punch edge is singular,
///                                            the Hertz part is not and adds no energy release)
/// so with x = a³ and P_H = c_h x/R*:
///   (c_h/R*)² x² − (2P c_h/R* + 4πw c_n) x + P² + T² c_n/c_t = 0,
/// whose larger root is the stable contact. With the closed forms this is Savkoor and Briggs'
///   4E*a³/(3R*) = P + 3πwR* + √(6πwR*P + (3πwR*)² − T² E*/(4G*)),
/// and T = 0 is JKR. Returns NaN when no root exists: T above the peel force
/// (adhesive_patch_peel_force) or P below the JKR pull-off −(πw c_n R*/c_h) (= −(3/2)πwR*).
/// Preconditions: w ≥ 0, R* > 0, all coefficients > 0.
double adhesive_patch_contact_radius(double P, double T, double w, double Rstar, const AdhesivePatchCoefficients& c);

/// The tangential force at which the balance above loses its root (the discriminant vanishes) and
/// the adhesive contact "peels" [SB77]:
///   T_c² = 4πw c_t (P R*/c_h + πw c_n R*²/c_h²)  = (4G*/E*)(6πwR*P + (3πwR*)²)  (closed forms),
/// so T_c = 6πwR* √(G*/E*) at P = 0; there a³ = a0³/2 whatever the coefficients. Returns 0 for
/// P at or below the pull-off load. Preconditions as above.
double adhesive_patch_peel_force(double P, double w, double Rstar, const AdhesivePatchCoefficients& c);

// ---------------------------------------------------------------------------------------------
// Chung & Ooi gross sliding, rolling on a plane
// ---------------------------------------------------------------------------------------------

/// Gross sliding throughout the contact of a solid sphere (I = 2/5 m R², lever R) on a rigid
/// plane, valid for tan θ ≥ 3.5 μ(1+e) with tan θ = v_t/v_n [CO11, after Maw et al. 1976]:
///   v_t' = v_t − μ(1+e)v_n,   ω' = ω + 5μ(1+e)v_n/(2R)  (ω positive in the rolling sense of v_t).
struct GrossSliding { double vt_out = 0.0; double omega_out = 0.0; };
GrossSliding chung_ooi_gross_sliding(double vt, double vn, double mu, double e, double R, double omega_in = 0.0);

}  // namespace tabor::verification
