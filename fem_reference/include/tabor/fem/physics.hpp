// Tabor FEM reference — the physics of the resolved adhesive contact as pure functions of plain
// numbers (SI units): the surface traction as a function of the gap, its derivative and potential,
// the Tabor parameter and its Maugis–Dugdale match, and the map from two spheres (DEM inputs) to
// the one elastic half-space of the FEM and back. No deal.II here: tests and the CLI use these
// without the solver.
//
// Sign conventions: the gap h > 0 separates the surfaces; the traction p(h) is positive in TENSION
// (attraction); the total normal force F on the bodies is positive when REPULSIVE (F = -∫p dA), as
// in the DEM laws (tabor/laws/contact_laws.hpp). The approach δ is the DEM overlap: the gap at the
// axis is h(0) = -δ + u(0) (u the surface displacement into the body).
//
// References:
//   [MYD80] V.M. Muller, V.S. Yushchenko, B.V. Derjaguin, J. Colloid Interface Sci. 77 (1980) 91
//           (the Lennard-Jones 3-9 surface law p(h) used for spheres).
//   [G97]   J.A. Greenwood, Proc. R. Soc. Lond. A 453 (1997) 1277 (adhesion of elastic spheres
//           with that law; Tabor parameter, jump-in/jump-out).
//   [T77]   D. Tabor, J. Colloid Interface Sci. 58 (1977) 2 (μ = (R* w²/(E*² z0³))^{1/3}).
//   [M92]   D. Maugis, J. Colloid Interface Sci. 150 (1992) 243 (λ, Dugdale stress σ0).
//   [J85]   K.L. Johnson, Contact Mechanics, CUP (1985), §3.4 and §4.2: the normal surface
//           displacement of an elastic half-space under normal surface traction is
//           u_z = ((1-ν²)/(πE)) ∫ p dA/|x-x'|, so two half-spaces with the same traction close the
//           gap by (1/E1' + 1/E2')·(same integral) = (1/E*)·(...) (no tangential traction).
#pragma once

#include <cmath>
#include <limits>

namespace tabor::fem {

// ---------------------------------------------------------------------------------------------
// Surface laws: traction p(h) (tension positive), its derivative dp/dh, and the potential φ(h)
// (interaction energy per unit area, φ' = p, φ(∞) = 0), so that the FEM problem is the
// stationarity of Π(u) = U_el(u) + ∫ φ(h(u)) dA.
// ---------------------------------------------------------------------------------------------

/// Lennard-Jones 3-9 surface traction [MYD80; G97; PHYSICS_NOTES]:
///   p(h) = (8w/(3z0)) [(z0/h)³ − (z0/h)⁹],  h > 0,
/// zero at h = z0 (equilibrium), maximum tension 16w/(9√3 z0) at h = 3^{1/6} z0, ∫_{z0}^{∞} p dh = w.
double lj_traction(double gap, double w, double z0);

/// dp/dh of lj_traction: (8w/(3z0²)) [9(z0/h)¹⁰ − 3(z0/h)⁴]  (negative for h > 3^{1/6} z0).
double lj_traction_derivative(double gap, double w, double z0);

/// Potential of lj_traction: φ(h) = −(4w/3)(z0/h)² + (w/3)(z0/h)⁸, φ(z0) = −w, φ(∞) = 0.
double lj_potential(double gap, double w, double z0);

/// Gap below which the solver uses the C¹ linear continuation of p (and the matching quadratic
/// continuation of φ) instead of the singular (z0/h)⁹ wall: h_c = 0.5 z0. It only keeps Newton
/// iterates finite; converged states must stay above it, and the solver reports the smallest gap
/// (min_gap_over_z0 in the JSON). At h_c the LJ compression is already 1344 w/z0, far above the
/// contact pressures of any case here (≈ w/(μ z0) in the JKR regime).
constexpr double lj_safeguard_gap_fraction = 0.5;

/// Maximum LJ tension σ_max = 16 w/(9√3 z0) at h = 3^{1/6} z0 [G97]; d/dh of p vanishes there.
double lj_max_tension(double w, double z0);

/// A purely repulsive (non-adhesive, "Hertz") surface law: a penalty wall
///   p(h) = k·min(h, 0)  (compression for interpenetration, nothing for h > 0),  φ = ½ k min(h,0)².
/// The penalty stiffness k (Pa/m) is chosen by the solver so that the interpenetration at the
/// Hertz pressure stays below 1e-4 of the approach (FemProblem::penalty_stiffness_factor).
inline double penalty_traction(double gap, double k) { return gap < 0.0 ? k * gap : 0.0; }
inline double penalty_traction_derivative(double gap, double k) { return gap < 0.0 ? k : 0.0; }
inline double penalty_potential(double gap, double k) { return gap < 0.0 ? 0.5 * k * gap * gap : 0.0; }

/// Traction, its derivative and the potential at one gap: what the solver needs per quadrature point.
struct SurfaceResponse {
    double traction = 0.0;    ///< p (Pa, tension positive)
    double derivative = 0.0;  ///< dp/dh (Pa/m)
    double potential = 0.0;   ///< φ (J/m²)
};
/// LJ law with the safeguard: the exact lj_* functions for h ≥ h_c = lj_safeguard_gap_fraction·z0;
/// below, p continues linearly with slope p'(h_c) (C¹) and φ quadratically (so φ' = p still holds
/// and the energy stays consistent for the line search).
SurfaceResponse lj_response(double gap, double w, double z0);
/// The penalty law, the three values together.
inline SurfaceResponse penalty_response(double gap, double k) {
    return {penalty_traction(gap, k), penalty_traction_derivative(gap, k), penalty_potential(gap, k)};
}

// ---------------------------------------------------------------------------------------------
// Dimensionless groups
// ---------------------------------------------------------------------------------------------

/// Tabor parameter μ = (R* w² / (E*² z0³))^{1/3} [T77; G97]: the elastic neck height over the range
/// of the surface forces. μ ≳ 5: JKR; μ ≲ 0.1: DMT; in between Maugis–Dugdale.
double tabor_parameter(double Rstar, double Estar, double w, double z0);

/// Range of the surface forces z0 that gives Tabor parameter μ: z0 = (R* w²/E*²)^{1/3} / μ.
double equilibrium_distance_for_tabor(double Rstar, double Estar, double w, double mu);

/// Maugis' λ for the Dugdale stress matched to the LJ maximum tension, σ0 = 16w/(9√3 z0):
///   λ = σ0 (9R*/(2πwE*²))^{1/3} = (16/(9√3)) (9/(2π))^{1/3} μ = 1.1570 μ  [M92; PHYSICS_NOTES].
double maugis_lambda_from_tabor(double mu);
/// The constant of maugis_lambda_from_tabor, (16/(9√3)) (9/(2π))^{1/3} = 1.15697...
double maugis_lambda_per_tabor();

/// The usual regime label of μ: "JKR" (μ ≥ 5), "DMT" (μ ≤ 0.1), else "Maugis-Dugdale" [J85; G97;
/// Johnson & Greenwood 1997 adhesion map, whose boundaries are not sharp: labels, not physics].
const char* tabor_regime(double mu);

// ---------------------------------------------------------------------------------------------
// Contact-edge resolution: the criterion of the adaptive mesh ([mesh] adaptive = true, solver.cpp)
// Plain numbers in any one length unit (the solver passes its scaled lengths).
// ---------------------------------------------------------------------------------------------

/// The two lateral lengths of a Lennard-Jones contact edge, from the physics of the case:
///   cohesive_zone s = 0.31 a0/μ²: the Dugdale crack estimate of the annulus outside the contact
///     radius a in which the adhesive traction acts (PHYSICS_NOTES; a0 the JKR zero-load radius);
///   neck = √(2R*z0): the lateral distance over which the rigid profile opens the gap by z0 at the
///     axis (h0 = r²/2R*); at an edge of radius a it opens the gap by z0 within z0R*/a ≤ that.
/// The a-priori mesh (solver.cpp, make_setup) builds its band cell and band width from the same two.
struct EdgeLengths {
    double cohesive_zone = 0.0;
    double neck = 0.0;
};

/// The surface window [inner, outer] around the contact edge that gets the edge cell size `cell`.
struct EdgeWindow {
    double inner = 0.0, outer = 0.0, cell = 0.0;
};

/// Window and cell size at a contact edge of radius a (a = 0: separated, the edge is the axis).
///   cell  = cell_scale × min(s/4, neck/4, max(a, neck)/40),
///   inner = max(0, a − (s + neck)),  outer = a + s + 2·neck.
/// Why: the cell is the a-priori band cell (solver.cpp: 20 Gauss points across s with quadratic
/// elements and 5 points per face, a/40 for the contact radius), but with the CURRENT contact radius
/// a instead of the largest one of the path, floored at the neck (the lateral scale of the separated
/// state, where a = 0); cell_scale = 2^−refinement_offset for the mesh study. The traction is
/// significant from the compressive peak, within about s of the edge inside, to a gap of ≈ 3 z0
/// outside (the LJ tension there is < 10 % of its peak 16w/(9√3 z0)); outside the edge the gap opens
/// from z0 to 3 z0 over at most s + √2·neck (the rigid profile from the axis, √(4R*z0), plus the
/// cohesive zone; an elastic crack opens faster), so the window is [a − s − neck, a + s + 2 neck],
/// with a neck of margin inside. Beyond it the mesh grades (edge_surface_target).
/// Small against z0 and against a: laterally the gap varies on the scales s and neck, not z0, so
/// what a cell must keep small against z0 is the change of the gap across it. Across neck/4 at the
/// axis the rigid profile opens the gap by (neck/4)²/(2R*) = z0/16; across a/40 at the edge by
/// (a/40)·a/R* = z0 (a/neck)²/20, ≤ z0/5 while a ≤ 2 neck (the FEM at μ = 1 to Δ̄ = 1: a ≤ 1.7 neck).
inline EdgeWindow contact_edge_window(double contact_radius, const EdgeLengths& L, double cell_scale) {
    const double a = contact_radius > 0.0 ? contact_radius : 0.0;
    const double by_radius = (a > L.neck ? a : L.neck) / 40.0;
    double cell = L.cohesive_zone / 4.0;
    if (L.neck / 4.0 < cell) cell = L.neck / 4.0;
    if (by_radius < cell) cell = by_radius;
    const double inner = a - (L.cohesive_zone + L.neck);
    return {inner > 0.0 ? inner : 0.0, a + L.cohesive_zone + 2.0 * L.neck, cell * cell_scale};
}

/// The same window widened by `margin` on both sides (inner stays ≥ 0): the solver refines to the
/// window widened by one margin and coarsens only outside two, so that the edge must move by about a
/// margin before the next refinement event (hysteresis: no refine/coarsen ping-pong).
inline EdgeWindow widened(const EdgeWindow& w, double margin) {
    const double inner = w.inner - margin;
    return {inner > 0.0 ? inner : 0.0, w.outer + margin, w.cell};
}

/// Surface cell-size target with the edge window: the window's cell inside it, growing by `grading`
/// per unit distance outside it (the a-priori mesh's grading), never coarser than the target
/// `coarse` the mesh had without the window.
inline double edge_surface_target(double r, const EdgeWindow& w, double grading, double coarse) {
    const double dist = r < w.inner ? w.inner - r : r > w.outer ? r - w.outer : 0.0;
    const double t = w.cell + grading * dist;
    return t < coarse ? t : coarse;
}

// ---------------------------------------------------------------------------------------------
// DEM inputs <-> FEM inputs (the one place this map lives)
// ---------------------------------------------------------------------------------------------

/// Two spheres (or a sphere and a flat: R2 = +inf; a rigid partner: E2 = +inf) as the DEM sees them.
struct TwoSpheres {
    double radius1_m = 0.0, youngs_modulus1_pa = 0.0, poisson_ratio1 = 0.0;
    double radius2_m = std::numeric_limits<double>::infinity();
    double youngs_modulus2_pa = std::numeric_limits<double>::infinity(), poisson_ratio2 = 0.0;
};

/// What the FEM solves: ONE elastic half-space (modulus E*, any ν: with frictionless surfaces only
/// E/(1−ν²) enters, [J85 §3.4]) against a rigid body whose profile is the sum of the two spheres'
/// sags, h0(r) = Σ (R_i − √(R_i² − r²)) ≈ r²/(2R*) [J85 §4.2]. For two equal spheres this is the
/// symmetric half doubled: each sphere sees a mid-plane distance g = h/2, deforms by u/2, and has
/// modulus E/(1−ν²) = 2E*.
struct FemContact {
    double effective_radius_m = 0.0;   ///< R* = 1/(1/R1 + 1/R2)
    double effective_modulus_pa = 0.0; ///< E* = 1/((1−ν1²)/E1 + (1−ν2²)/E2)
    double radius1_m = 0.0, radius2_m = 0.0;  ///< for the exact two-sphere profile
};

/// DEM → FEM: R* and E* through tabor::contact::effective_radius / effective_modulus (the same
/// functions as the DEM force loop), plus the radii for the sphere profile.
FemContact fem_contact_from_spheres(const TwoSpheres& s);

/// FEM → DEM: the Young's modulus a sphere of Poisson ratio ν needs so that two equal spheres of
/// radius R = 2R* give the FEM's (R*, E*): E = 2E*(1 − ν²).
double equal_sphere_youngs_modulus(double Estar, double poisson_ratio);

/// The undeformed gap of the two-sphere profile at radius r (exact sags, R = inf allowed):
///   h0(r) = (R1 − √(R1² − r²)) + (R2 − √(R2² − r²)), written as r²/(R + √(R² − r²)) (no
///   cancellation). For r ≥ min(R1, R2) there is no facing surface: returns +inf (no traction; the
///   FEM surface extends far beyond the spheres to reach the half-space's far field).
double sphere_profile_gap(double r, double R1, double R2);

/// Paraboloid profile h0 = r²/(2R*): the one of the Hertz/JKR/DMT/Maugis theories.
inline double paraboloid_profile_gap(double r, double Rstar) { return r * r / (2.0 * Rstar); }

}  // namespace tabor::fem
