// Tabor laws — the one map between the inputs of a DEM contact (R*, E*, w or EDEM's Γ, z0)
// and the non-dimensional scales of the FEM-resolved adhesive contact (fem_reference/), both ways.
// Pure functions of plain numbers (SI units); no deal.II, no DEM state.
//
// Units of the tabulated law (Maugis 1992, the units of the Maugis–Dugdale theory, also used by
// Johnson & Greenwood 1997 and by verification/src/cases_fem.cpp):
//   K = 4E*/3,
//   force scale     F_s = π w R*                    P̄ = F / F_s,
//   approach scale  δ_s = (π² w² R* / K²)^{1/3}     Δ̄ = δ / δ_s,
//   radius scale    a_s = (π w R*² / K)^{1/3}       Ā = a / a_s.
// With these, the JKR curve is P̄ = Ā³ − √(6Ā³), Δ̄ = Ā² − (2/3)√(6Ā) for every R*, E*, w; a
// Lennard-Jones contact depends in addition on ONE number, the Tabor parameter
//   μ = (R* w² / (E*² z0³))^{1/3}  [Tabor 1977; Greenwood 1997],
// because z0/δ_s = (16/(9π²))^{1/3}/μ. So a table of (Δ̄, P̄) computed by the FEM at one μ serves
// every particle size and modulus whose contacts have that μ — and only those.
//
// The approach Δ̄ of the table is the DEM overlap (the overlap of the undeformed profiles); the LJ
// surfaces rest at gap z0, so the approach of the half-space theories is δ + z0 (cases_fem.cpp):
// Δ̄_theory = Δ̄ + z0/δ_s.
//
// The factor of 2: EDEM's "surface energy" Γ is half the work of adhesion w (pull-off 1.5πwR* =
// 3πΓR*); data/pa6_sls_powder.toml gives Γ. Both inputs are accepted by name and converted here.
#pragma once

namespace tabor::contact {

/// What a DEM contact knows: effective radius R* = R1R2/(R1+R2) (R* = R at a flat wall), effective
/// modulus E* = 1/Σ(1−ν²)/E, work of adhesion w (Johnson's convention, J/m²), LJ range z0 (m).
struct DemContactParameters {
    double effective_radius_m = 0.0;
    double effective_modulus_pa = 0.0;
    double work_of_adhesion_j_m2 = 0.0;
    double equilibrium_distance_m = 0.0;
};

/// The non-dimensional scales of one contact (SI), and its Tabor parameter.
struct MaugisScales {
    double force_n = 0.0;          ///< F_s = π w R*
    double approach_m = 0.0;       ///< δ_s = (π² w² R*/K²)^{1/3}, K = 4E*/3
    double contact_radius_m = 0.0; ///< a_s = (π w R*²/K)^{1/3}
    double energy_j = 0.0;         ///< F_s δ_s (the unit of ∮F dδ in the table's units)
    double tabor_parameter = 0.0;  ///< μ = (R* w²/(E*² z0³))^{1/3}
    double z0_over_approach = 0.0; ///< z0/δ_s = (16/(9π²))^{1/3}/μ
};

/// DEM → FEM: the scales and μ of a contact [Maugis 1992, eqs. for λ, Ā, P̄, Δ̄; Tabor 1977].
/// Throws std::invalid_argument unless R*, E*, w, z0 are finite and > 0.
MaugisScales maugis_scales(const DemContactParameters& p);

/// w from EDEM's interfacial energy Γ: w = 2Γ (EDEM's JKR pull-off 3πΓR* = 1.5πwR*).
constexpr double work_of_adhesion_from_edem_gamma(double gamma_j_m2) { return 2.0 * gamma_j_m2; }

/// The z0 that gives a contact of (R*, E*, w) the Tabor parameter μ: z0 = (R* w²/E*²)^{1/3}/μ.
double equilibrium_distance_for_tabor(double effective_radius_m, double effective_modulus_pa, double work_of_adhesion_j_m2,
                                      double tabor_parameter);

/// FEM → DEM (the inverse map): a table point (Δ̄, P̄) to SI for a given contact: δ = Δ̄ δ_s, F = P̄ F_s.
struct DimensionalPoint {
    double overlap_m = 0.0, force_n = 0.0;
};
DimensionalPoint to_dimensional(const MaugisScales& s, double delta_bar, double force_bar);
/// SI → table units: Δ̄ = δ/δ_s, P̄ = F/F_s.
DimensionalPoint to_nondimensional(const MaugisScales& s, double overlap_m, double force_n);

}  // namespace tabor::contact
