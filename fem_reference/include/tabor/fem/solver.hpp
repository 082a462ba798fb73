// Tabor FEM reference — axisymmetric, small-strain, linear-elastic adhesive contact resolved with
// deal.II (quadratic elements), driven by the approach δ through loading and unloading.
//
// What is solved (one elastic half-space against a rigid profile; physics.hpp says why two
// elastic spheres reduce to it): the body occupies depth z > 0 of the (r, z) half-plane,
// truncated at |x| = L ≫ contact size (u = 0 there: the "distant point" of the Hertz/JKR
// theories), u_r = 0 on the axis. Its surface z = 0 carries the traction of the gap
//   h(r) = h0(r) − δ + u_z(r, 0),      p = p(h) (tension positive, physics.hpp),
// so the equilibrium is the stationarity of  Π(u; δ) = ½ uᵀKu + ∫_Γ φ(h(u)) 2πr dr,
// with residual  Ku + ∫ p(h) v_z dA  and consistent tangent  K + ∫ p'(h) v_z w_z dA,
// solved by Newton's method with a direct solver (UMFPACK: the tangent is indefinite where p' < 0).
// The force is F = −∫ p dA (repulsive positive) and dΠ/dδ = F along an equilibrium path, so
// ∮F dδ over a cycle equals the potential energy dropped at the jumps (reported both ways).
//
// Why a half-space and not a meshed sphere: the references the FEM is checked against (Hertz,
// JKR, DMT, Maugis–Dugdale) and the DEM laws it feeds are half-space theories. A meshed finite
// sphere with its centre displaced adds the bulk compliance of the sphere, ≈ F(1+ν)(3−2ν)/(2πER),
// i.e. a few % of δ at δ/R = 1e-2 (Boussinesq estimate), which no DEM law contains. The sphere
// enters exactly through its profile h0(r) (the two-sphere sags, or the paraboloid), evaluated
// at the quadrature points, so there is no chord sag on the (straight) surface at all; the
// spherical manifold and the MappingQ2 only shape the far boundary.
//
// Displacement control with jump detection: a step is accepted when Newton converges, the
// surface moved by no more than 3|Δδ| + z0 and the force lies within 0.05 πwR* of the secant
// extrapolation of the last two states (of the last state right after a jump);
// otherwise the step is halved, down to min_step_fraction of the nominal step. Below that the
// path has no nearby equilibrium on its branch (a fold: jump-in on loading, jump-out on
// unloading) and the state is carried to the other branch: on loading by minimising Π at the new
// δ (Newton with the convexified tangent K + ∫ max(p',0) and an Armijo line search on Π, then
// polished by full Newton), or by the converged Newton state when it already lies on the other
// branch; on unloading (jump-out) by Newton from a separated state (the last one before the
// jump-in, else u = 0), accepted if it converges below the fold's energy — the minimisation
// crawls there (solver.cpp says why) — with the minimisation as the fallback. Both states are
// recorded at (almost) the same δ; a "jump" whose force change is below 0.05 πwR* is recorded as
// an ordinary point.
//
// Mesh: a priori (default), every cell of the band r ≤ band_radius where the contact edge may ever
// sit at the finest size; or adaptive (MeshSpec::adaptive, Lennard-Jones only), a coarser start
// refined along the path in a window around the current contact edge (physics.hpp:
// contact_edge_window; solver.cpp: Solver::adapt and solve_fem's adapt_at), each refinement event
// followed by a re-solve of the state at the same δ on the new mesh.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tabor/fem/physics.hpp"

namespace tabor::fem {

enum class SurfaceLaw { lennard_jones, repulsive };
enum class ProfileShape { spheres, paraboloid };

/// Mesh: a quarter disc of radius L, refined a priori towards the interaction zone on the surface.
/// Zero (or negative) sizes mean "choose from the physics" (see solver.cpp, auto_mesh()).
struct MeshSpec {
    double far_field_factor = 1000.0;  ///< L = far_field_factor × zone radius
    double zone_radius_m = 0.0;        ///< surface region where cells are sized for the traction
    double band_radius_m = 0.0;        ///< r ≤ band: the contact edge may sit here (finest cells)
    double band_cell_m = 0.0;          ///< cell size in the band (LJ); repulsive: r/cells_per_radius
    double cells_per_radius = 24.0;    ///< repulsive law: surface cells of size max(r, r_min)/this
    double grading = 0.5;              ///< cell size ≤ surface size + grading × distance from the zone
    int refinement_offset = 0;         ///< mesh study: each +1 halves every target size
    unsigned degree = 2;               ///< FE_Q degree
    unsigned mapping_degree = 2;       ///< MappingQ degree
    unsigned face_quadrature = 5;      ///< Gauss points per surface face for the traction
    /// Adaptive refinement at the contact edge (Lennard-Jones only; off: the a-priori mesh above,
    /// unchanged). The path starts on the a-priori mesh with its band cell adaptive_start_factor
    /// times coarser; after every accepted step the surface window around the current contact edge
    /// (physics.hpp: contact_edge_window) is refined to the edge cell, the state is carried over
    /// (SolutionTransfer, hanging nodes redistributed), K re-assembled and the step re-solved.
    bool adaptive = false;
    double adaptive_start_factor = 4.0;  ///< band cell of the starting mesh / the a-priori one (≥ 1)
    bool adaptive_coarsen = true;        ///< at a refinement event also coarsen cells far from the edge
};

/// The imposed approach δ (the DEM overlap; > 0 compresses).
struct PathSpec {
    double delta_start_m = 0.0;
    double delta_max_m = 0.0;
    double delta_end_m = 0.0;     ///< = delta_max: loading only
    int steps_per_branch = 100;   ///< nominal steps of each branch
    bool log_spacing = false;     ///< loading in geometric steps (needs 0 < delta_start < delta_max; Hertz)
    double min_step_fraction = 1.0 / 32.0;   ///< smallest step (of the nominal) before a jump is declared
    /// Also refuse (halve) a step whose force lands ≥ 0.05 πwR* off the secant extrapolation of the
    /// last two states (solver.cpp): catches the μ ≈ 1 jump-in, whose neck lifts the surface by
    /// less than z0 so that the displacement test misses it. Off for the curved, jump-free DMT-side
    /// paths (μ < 0.3 in verification/src/cases_fem.cpp), where it halves every coarse step.
    bool force_jump_test = true;
};

struct FemProblem {
    FemContact contact;                ///< R*, E*, radii (physics.hpp: fem_contact_from_spheres)
    double poisson_ratio = 0.3;        ///< of the FEM half-space (results depend on E* only)
    SurfaceLaw law = SurfaceLaw::lennard_jones;
    ProfileShape profile = ProfileShape::spheres;
    double work_of_adhesion_j_m2 = 0.0;  ///< w (EDEM Γ = w/2)
    double equilibrium_distance_m = 0.0; ///< z0
    double penalty_stiffness_factor = 1e5;  ///< repulsive law: k = factor·E*/a_min (a_min = √(R*δ_start))
    MeshSpec mesh;
    PathSpec path;
    double newton_tolerance = 1e-10;   ///< on max|du| relative to the length scale of the path
    int newton_max_iterations = 25;
    int minimise_max_iterations = 400;
};

struct FemPoint {
    double delta_m = 0.0, force_n = 0.0, contact_radius_m = 0.0;
    double elastic_energy_j = 0.0;   ///< ½uᵀKu: the stored strain energy
    double surface_energy_j = 0.0;   ///< ∫φ dA
    double min_gap_m = 0.0;          ///< smallest gap at the surface quadrature points
    int branch = +1;                 ///< +1 loading, −1 unloading
    int newton_iterations = 0;
    bool after_jump = false;         ///< first state on the new branch after a jump
};

struct FemJump {
    double delta_before_m = 0.0, delta_after_m = 0.0, force_before_n = 0.0, force_after_n = 0.0;
    double energy_drop_j = 0.0;  ///< Π before − Π after (≥ 0 for a jump to a stable state)
    int branch = +1;             ///< +1: jump-in (loading), −1: jump-out (unloading)
};

struct FemResult {
    std::vector<FemPoint> points;
    std::vector<FemJump> jumps;
    double pull_off_force_n = 0.0;       ///< largest tension along the path (> 0), on the unloading branch if any
    double pull_off_delta_m = 0.0;
    double jump_in_delta_m = std::numeric_limits<double>::quiet_NaN();
    double jump_out_delta_m = std::numeric_limits<double>::quiet_NaN();
    double hysteresis_energy_j = 0.0;    ///< ∮F dδ (trapezoid along the recorded path, jumps vertical)
    double jump_energy_j = 0.0;          ///< Σ energy drops at the jumps (equals the above at convergence)
    double tabor_parameter = 0.0;
    unsigned n_cells = 0, n_dofs = 0;    ///< of the final mesh (adaptive: after the last event)
    /// Adaptive refinement (MeshSpec::adaptive): events (refinement + transfer + re-solve), the mesh
    /// at the start and the largest one, and the surface cell size at the final contact edge on the
    /// starting and on the final mesh. Non-adaptive: events 0, all meshes the same.
    int refinement_events = 0;
    unsigned initial_cells = 0, initial_dofs = 0, max_cells = 0, max_dofs = 0;
    double edge_cell_initial_m = 0.0, edge_cell_final_m = 0.0, final_edge_radius_m = 0.0;
    double smallest_cell_m = 0.0, band_cell_m = 0.0, zone_radius_m = 0.0, band_radius_m = 0.0, far_field_m = 0.0;
    long total_newton_iterations = 0;
    long factorizations = 0;
    double wall_time_s = 0.0;
    double min_gap_over_z0 = std::numeric_limits<double>::infinity();
    double penalty_stiffness_pa_m = 0.0;
    bool completed = false;
    std::string message;
};

/// Run the displacement-controlled path. Throws std::invalid_argument on inconsistent input.
/// `progress` sees every recorded state; with MeshSpec::adaptive a state re-solved after a
/// refinement event is reported again (it replaces the one before in FemResult::points).
FemResult solve_fem(const FemProblem& problem, const std::function<void(const FemPoint&)>& progress = {});

/// The consistent tangent against central finite differences of the residual, at a smooth
/// synthetic surface displacement (gaps spanning the whole LJ law, both signs of p') and δ:
/// returns max_i |(J v)_i − (R(u+εv) − R(u−εv))_i/(2ε)| / max_i |(J v)_i| for a few directions v.
struct TangentCheck {
    double max_rel_error = 0.0;
    double min_gap_over_z0 = 0.0, max_gap_over_z0 = 0.0;
    bool negative_slope_sampled = false;  ///< some quadrature point had p' < 0
};
TangentCheck check_tangent_fd(const FemProblem& problem, double delta_m, double epsilon_rel = 1e-6);

}  // namespace tabor::fem
