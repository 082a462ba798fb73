// Tabor FEM reference — Cattaneo–Mindlin partial slip of a circular contact on the 3-D elastic
// block of patch3d.hpp (`tabor fem FILE` with `[problem] kind = "bonded_patch_3d"` and
// `[patch] load = "partial_slip"`), with the closed forms it is measured against.
//
// The problem. A rigid indenter presses on the block's top face over the disk r ≤ a with the
// Hertz pressure p(r) = p0 √(1 − r²/a²), p0 = 3P/(2πa²), and is then moved tangentially (x) by δ
// under a prescribed history of the tangential force Q. Coulomb friction with coefficient μ_f acts
// node by node on the patch: the x-displacement of a STICK node follows the indenter, u_x = δ − s_i
// (s_i the node's accumulated slip), and a SLIP node carries the force ±μ_f f_i, f_i = ∫ p φ_i dA
// its consistent normal nodal force. The normal pressure only sets these limits: it is not applied
// to the block, and the patch's u_y and u_z are traction free (Cattaneo–Mindlin's uncoupled
// assumption, exact for two identical spheres: no normal–tangential coupling, no tangential
// traction across the load direction). Limitation: the y-traction is held at 0 rather than solved
// for by friction, as in the closed forms; the slip is along x only.
//
// Method (src/partial_slip.cpp and src/patch3d_compliance.cpp). The elastic problem is linear for
// fixed stick/slip sets, and the contact conditions involve only the patch's x-dofs. So the FE
// model (the mesh, elements and solver of patch3d.hpp, Q1, patch refined uniformly) is condensed
// once onto them: the compliance matrix C_ij = u_x,i for a unit x-force at node j (everything else
// of the top face free), one CG solve per patch node with one AMG hierarchy. For the nodal contact
// law this is the same discrete problem as solving the FE system with the stick nodes as
// Dirichlet data (AffineConstraints) and the slip forces as Neumann data, to the CG tolerance; it
// replaces a reassembly, an AMG setup and two solves per active-set iteration and load step by
// dense algebra on the patch nodes. Per load step (Q prescribed, δ an unknown):
//   C_SS f_S = δ 1 − s_S − C_SL f_L,   Σ_S f + Σ_L f = Q,   f_L = μ_f f_i d_i (d_i = ±1)
// is solved (Cholesky of C_SS, δ by superposition); a stick node with |f_i| > μ_f f_i becomes
// slip with d_i = sign f_i, a slip node whose slip increment Δs_i = δ − s_i − u_i has the sign
// opposite to d_i becomes stick; repeat until the sets stop changing; then s_i += Δs_i.
//
// References:
//   [J85]  K.L. Johnson, Contact Mechanics, CUP (1985), §7.2 (Cattaneo 1938, Mindlin 1949: partial
//          slip of a Hertz contact under a tangential force Q < μP) and §7.3 (oscillating
//          tangential force, Mindlin & Deresiewicz 1953). Equation numbers are not quoted: they
//          were not checked against the printed page.
//   [MD53] R.D. Mindlin, H. Deresiewicz, J. Appl. Mech. 20 (1953) 327.
// One body on a rigid indenter: Johnson's pair compliance (2 − ν1)/G1 + (2 − ν2)/G2 becomes
// (2 − ν)/G = 1/G1*, the one-body tangential modulus G1* = G/(2 − ν). Its no-slip stiffness is
// 8 G1* a = 8Ga/(2 − ν), patch_tangential_stiffness. For two identical spheres G* = G1*/2.
#pragma once

#include <string>
#include <vector>

#include "tabor/fem/patch3d.hpp"

namespace tabor::fem {

// ---------------------------------------------------------------------------------------------
// Closed forms (SI units; pure functions). x = Q/(μP) throughout, 0 ≤ x ≤ 1.
// ---------------------------------------------------------------------------------------------

/// One-body tangential modulus G1* = G/(2 − ν) (Pa): the body's share of Mindlin's compliance,
/// 1/G1* = (2 − ν)/G [J85 §7.2]; 8 G1* a is the no-slip stiffness of one body.
inline double one_body_tangential_modulus(double youngs_modulus_pa, double poisson_ratio) {
    return shear_modulus(youngs_modulus_pa, poisson_ratio) / (2.0 - poisson_ratio);
}

/// Hertz peak pressure p0 = 3P/(2πa²) (Pa) of the pressure p0 √(1 − r²/a²) [J85 ch. 4].
double hertz_peak_pressure(double normal_force_n, double radius_m);

/// Cattaneo–Mindlin stick radius c = a (1 − Q/(μP))^{1/3} (m) [J85 §7.2].
double cattaneo_mindlin_stick_radius(double radius_m, double load_ratio);

/// Cattaneo–Mindlin tangential displacement of one body on a rigid indenter under a monotonic
/// (virgin) load Q = x μP [J85 §7.2, one body]:
///   δ(Q) = (3μP/(16 G1* a)) [1 − (1 − x)^{2/3}]   (m).
/// Its slope at Q = 0 is 1/(8 G1* a): the no-slip stiffness.
double cattaneo_mindlin_displacement(double mu_p_n, double one_body_modulus_pa, double radius_m, double load_ratio);

/// Mindlin–Deresiewicz unloading branch from (Q*, δ*) [J85 §7.3; MD53]: the counter-slip spreads
/// as for a virgin load of twice the friction, δ(Q) = δ_m(Q*) − 2 δ_m((Q* − Q)/2), with δ_m the
/// virgin curve above. The reloading branch is its point reflection, δ_r(Q) = −δ_u(−Q).
double mindlin_deresiewicz_unloading_displacement(double mu_p_n, double one_body_modulus_pa, double radius_m, double amplitude_ratio,
                                                  double load_ratio);

/// Energy dissipated per cycle of Q between ±Q* (x* = Q*/(μP)), one body on a rigid indenter:
///   W = (9 μ²P²/(10 a G1*)) [1 − (1 − x*)^{5/3} − (5x*/6)(1 + (1 − x*)^{2/3})]   (J),
/// the loop area ∮Q dδ = 4Q*δ_m(Q*) − 8∫_0^{Q*} δ_m dQ of the two branches above [J85 §7.3;
/// MD53]. Small amplitudes: W → Q*³/(36 G1* a μP) = (2 − ν)Q*³/(36 G a μP); gross slip (x* = 1):
/// W = (3/20) μ²P²/(G1* a). Note the sign inside the bracket: with
/// (1 − (1 − x*)^{2/3}) in place of (1 + (1 − x*)^{2/3}) the loss would not vanish as x*³.
double mindlin_deresiewicz_dissipation(double mu_p_n, double one_body_modulus_pa, double radius_m, double amplitude_ratio);

// ---------------------------------------------------------------------------------------------
// The condensed FE model (patch3d_compliance.cpp, deal.II) and the partial-slip history
// ---------------------------------------------------------------------------------------------

/// The FE model of patch3d.hpp condensed onto the x-dofs of the patch nodes (Q1 vertices on
/// r ≤ a, z = 0; the edge r = a included). SI units.
struct PatchCompliance {
    std::vector<double> x_m, y_m;                ///< node positions
    std::vector<double> area_m2;                 ///< ∫_patch φ_i dA
    std::vector<double> hertz_weight_m2;         ///< ∫_patch √(1 − r²/a²) φ_i dA: the nodal normal force is p0 × this
    std::vector<double> compliance_m_per_n;      ///< n × n, row major, symmetric: u_x,i per unit x-force at node j
    double radius_m = 0.0;
    unsigned long long n_dofs = 0, n_cells = 0;
    double smallest_cell_m = 0.0;
    long long cg_iterations_total = 0;           ///< over the n solves
    int cg_iterations_max = 0;
    double wall_time_s = 0.0;                    ///< mesh, assembly, AMG setup and the n solves
    int n_ranks = 1;
    std::size_t size() const { return x_m.size(); }
};

/// Condense the FE model of `problem` (its material, radius and mesh keys; load and displacement
/// are not used) onto the patch x-dofs. Needs degree 1 and a patch without hanging nodes
/// (edge_refinements = 0; patch_refinements refines the patch uniformly): throws
/// std::invalid_argument otherwise, std::runtime_error when CG does not converge. MPI as for
/// solve_patch3d: every rank of `comm` takes part and receives the whole matrix.
PatchCompliance compute_patch_compliance(const Patch3dProblem& problem, PatchCommunicator comm = PatchCommunicator::world);

struct PartialSlipLoading {
    double normal_force_n = 0.0;        ///< P, sets p0 = 3P/(2πa²)
    double friction_coefficient = 0.0;  ///< μ_f
    /// Q*/(μP_h) of the cycles, increasing, each < 1. The history: virgin loading 0 → Q1*, the
    /// cycle Q1* → −Q1* → Q1*, virgin loading on to Q2*, its cycle, … (after a closed MD loop the
    /// contact is in its virgin state at Q*, so each cycle is the one of its own amplitude).
    std::vector<double> amplitudes_over_mu_p;
    int steps_per_branch = 16;          ///< equal steps in Q per virgin segment and per half cycle
    int max_active_set_iterations = 2000;
};

/// One converged load step.
struct PartialSlipPoint {
    int cycle = 0;                      ///< index into amplitudes_over_mu_p
    int branch = 0;                     ///< 0 virgin loading, 1 unloading (Q* → −Q*), 2 reloading (−Q* → Q*)
    double tangential_force_n = 0.0;    ///< Q
    double displacement_m = 0.0;        ///< δ
    double stick_radius_m = 0.0;        ///< a √(A_stick/A_patch): A from the nodal areas of the stick set
    int stick_nodes = 0, slip_nodes = 0;
    int active_set_iterations = 0;
    double frictional_work_j = 0.0;     ///< Σ over slip nodes of f_i Δs_i in this step (≥ 0)
};

/// One cycle, FEM and closed form (one body, G1*; and the FEM's own no-slip stiffness).
struct PartialSlipCycle {
    double amplitude_over_mu_p = 0.0;
    double amplitude_n = 0.0;                  ///< Q*
    double displacement_at_amplitude_m = 0.0;  ///< δ at the end of the virgin segment (Q = Q*)
    double stick_radius_at_amplitude_m = 0.0;
    double loop_area_j = 0.0;                  ///< ∮ Q dδ over the two half cycles (trapezoids)
    double frictional_work_j = 0.0;            ///< Σ f_i Δs_i over the two half cycles
    double closure_error_m = 0.0;              ///< δ after reloading to Q* minus δ before the cycle
    double closed_form_displacement_m = 0.0;   ///< cattaneo_mindlin_displacement(Q*)
    double closed_form_stick_radius_m = 0.0;   ///< cattaneo_mindlin_stick_radius(Q*)
    double closed_form_dissipation_j = 0.0;    ///< mindlin_deresiewicz_dissipation(Q*)
};

struct PartialSlipResult {
    std::vector<PartialSlipPoint> points;
    std::vector<PartialSlipCycle> cycles;
    double mu_p_n = 0.0;                ///< μ_f P_h, P_h = Σ f_i the discrete normal force (the gross-slip load)
    double normal_force_over_p = 0.0;   ///< P_h/P (quadrature of p on the discrete patch)
    double no_slip_stiffness_n_m = 0.0; ///< 1ᵀ C⁻¹ 1: all nodes stick
    double closed_form_stiffness_n_m = 0.0;  ///< 8 G1* a
    double one_body_modulus_pa = 0.0;   ///< G1*
    int patch_nodes = 0;
    int active_set_iterations_total = 0, active_set_iterations_max = 0;
    double history_time_s = 0.0;        ///< the dense active-set history (after the compliance)
};

/// Run the load history on a condensed model. Pure C++ (no deal.II): the model may come from
/// compute_patch_compliance or be built by hand (tests). `youngs_modulus_pa`, `poisson_ratio` are
/// used for the closed forms only. Throws std::invalid_argument for a bad loading,
/// std::runtime_error when the active set does not settle.
PartialSlipResult run_partial_slip(const PatchCompliance& model, const PartialSlipLoading& loading, double youngs_modulus_pa,
                                   double poisson_ratio);

// The Tabor DEM's tangential law (tabor::dem::tangential_slot: the Mindlin spring S_t = 8G*a,
// capped at μN) is not linked here (the FEM reference does not link the engine it checks); the
// verification case fem_partial_slip drives it beside this solver (verification/src/cases_fem.cpp).

}  // namespace tabor::fem
