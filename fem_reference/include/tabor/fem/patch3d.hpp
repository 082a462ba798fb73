// Tabor FEM reference — 3-D linear elasticity of a block under a rigid circular patch on its top
// face (`tabor fem FILE` with `[problem] kind = "bonded_patch_3d"`): the normal and tangential
// stiffness of a circular contact of radius a, measured against the half-space closed forms.
//
// What is solved (src/patch3d.cpp, the only translation unit of it that includes deal.II): small-
// strain isotropic elasticity in a block of depth L whose mantle is a square prism of half-
// diagonal L (its sides at L/√2 from the axis; the half-space truncated at L ≫ a), top face z = 0,
// u = 0 on the bottom and the mantle. On the top face the disk r ≤ a (a circle of mesh lines: the
// mesh conforms to it, and the mapping of degree ≥ 2 follows it) is displaced rigidly:
//   normal load:     u_z = −δ on the patch;
//   tangential load: u_x = δ on the patch;
//   hertz load:      u_z = −δ (1 − r²/(2a²)) on the patch: the surface of a rigid sphere of radius
//                    R = a²/δ pressed in by δ, a being its Hertz contact radius √(Rδ) (frictionless:
//                    mixed only);
// with the other components either free, the patch shear (normal load) or normal (tangential load)
// traction being zero ("mixed", the conditions of the closed forms below), or held at 0 ("bonded").
// Elsewhere the top face is traction free. The stiffness is k = 2W/δ², W the strain energy of the
// discrete solution (for the discrete equilibrium 2W equals the work F·δ of the patch force, so this
// is the reaction force over δ; with displacement data the FE energy is an upper bound: the error of
// k on a given block is ≥ 0 and shrinks with refinement). The patch force itself is the discrete
// reaction a(u, v) for a field v equal to the unit load direction on the patch and zero on the fixed
// faces (any such v gives the same value: u is in equilibrium against every field that vanishes on
// the patch); for the Hertz load, whose data are not uniform, the stiffness is that force over δ. Q1 or Q2 elements, p4est mesh refined
// towards the patch edge (the r^{-1/2} stress singularity of a rigid punch), Trilinos CG with ML
// algebraic multigrid (constant modes of the three components as near-null space).
//
// The finite block is stiffer than the half-space (u = 0 at distance L instead of at infinity): the
// relative excess is of order a/L, reported as the error against the closed form; the mesh study
// and the block-size study (docs/fem_reference.md) separate the two.
//
// References:
//   [J85] K.L. Johnson, Contact Mechanics, CUP (1985): ch. 3 (rigid flat circular punch on a
//         half-space, Boussinesq: P = 2aE*δ, E* = E/(1−ν²); frictionless punch, no shear traction
//         under it) and §3.6, §7.2 (tangential traction q(r) = q0 (1 − r²/a²)^{−1/2} on a circle
//         gives the uniform displacement u_x = π(2−ν) q0 a/(4G), so Q = 2πa²q0 = 8Gaδ/(2−ν);
//         Mindlin 1949; the normal displacement it causes is left free, zero normal traction).
//         ch. 3–4 (Hertz: the pressure p0 √(1 − r²/a²) on a circle of radius a gives the surface
//         displacement u_z = −(δ − r²/(2R)) inside, δ = a²/R, and
//         u_z = −(δ/π)[(2 − r²/a²) asin(a/r) + √(r²/a² − 1)] outside, which just meets the sphere at
//         r = a; the force is P = (4/3) E* R^{1/2} δ^{3/2} = (4/3) a E* δ, E* = E/(1−ν²) against a
//         rigid sphere; the second moment of the pressure ∫p r² dA = (2/5) P a²).
//   [M49] R.D. Mindlin, J. Appl. Mech. 16 (1949) 259 (compliance of elastic bodies in contact).
#pragma once

#include <limits>
#include <string>

namespace tabor::fem {

// ---------------------------------------------------------------------------------------------
// Closed forms (SI units; pure functions)
// ---------------------------------------------------------------------------------------------

/// Shear modulus G = E/(2(1+ν)).
inline double shear_modulus(double youngs_modulus_pa, double poisson_ratio) { return youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio)); }

/// Plane-strain modulus of one body E' = E/(1−ν²) (the E* of a rigid partner) [J85 ch. 3].
inline double plane_strain_modulus(double youngs_modulus_pa, double poisson_ratio) {
    return youngs_modulus_pa / (1.0 - poisson_ratio * poisson_ratio);
}

/// Normal stiffness of a rigid, frictionless flat circular punch of radius a on an elastic
/// half-space (Boussinesq) [J85 ch. 3]: k_n = P/δ = 2 a E/(1−ν²)  (N/m).
inline double punch_normal_stiffness(double youngs_modulus_pa, double poisson_ratio, double radius_m) {
    return 2.0 * radius_m * plane_strain_modulus(youngs_modulus_pa, poisson_ratio);
}

/// Force on a rigid, frictionless sphere of radius R = a²/δ pressed by δ into an elastic half-space,
/// a = √(Rδ) its contact radius (Hertz) [J85 ch. 4]: P = (4/3) E/(1−ν²) R^{1/2} δ^{3/2}
/// = (4/3) a E/(1−ν²) δ  (N). Its secant stiffness P/δ is 2/3 of the flat punch's of the same radius.
inline double hertz_rigid_sphere_force(double youngs_modulus_pa, double poisson_ratio, double radius_m, double displacement_m) {
    return 4.0 / 3.0 * radius_m * plane_strain_modulus(youngs_modulus_pa, poisson_ratio) * displacement_m;
}

/// The second moment of the Hertz pressure over the force and a²: ∫ p r² dA / (P a²) = 2/5
/// (∫_0^1 √(1−s²) s³ ds / ∫_0^1 √(1−s²) s ds = (2/15)/(1/3)); a uniform pressure gives 1/2 and the
/// flat punch's (1 − s²)^{−1/2} gives 2/3, so the number tells the three apart.
inline constexpr double kHertzSecondMomentRatio = 0.4;

/// Tangential stiffness of a circular area of radius a displaced rigidly by δ in its plane without
/// slip, normal traction zero [J85 §3.6, §7.2; M49]: k_t = Q/δ = 8 G a/(2−ν)  (N/m).
/// For two identical spheres in the DEM (each body contributes this compliance, the normal-
/// tangential coupling cancels by symmetry) the pair stiffness is half of it: 8 G* a with
/// G* = G/(2(2−ν)) (contact_laws.hpp).
inline double patch_tangential_stiffness(double youngs_modulus_pa, double poisson_ratio, double radius_m) {
    return 8.0 * shear_modulus(youngs_modulus_pa, poisson_ratio) * radius_m / (2.0 - poisson_ratio);
}

// ---------------------------------------------------------------------------------------------
// Problem and result
// ---------------------------------------------------------------------------------------------

enum class PatchLoad { normal, tangential, hertz };
/// The input's and the summary's name of a load: "normal", "tangential", "hertz".
inline const char* patch_load_name(PatchLoad load) {
    return load == PatchLoad::normal ? "normal" : load == PatchLoad::tangential ? "tangential" : "hertz";
}
/// What holds the patch components that are not loaded: free (zero traction: the closed forms'
/// condition) or held at zero displacement (bonded, rigid patch).
enum class PatchCondition { mixed, bonded };
/// The communicator a solve runs on: all ranks together or each rank alone (the rank-count check).
enum class PatchCommunicator { world, self };
/// The linear solver: CG with ML algebraic multigrid, or a sparse direct factorisation (Amesos KLU,
/// on one rank's worth of memory: for the comparison at sizes that still fit).
enum class PatchSolver { cg_amg, direct };

struct Patch3dProblem {
    double youngs_modulus_pa = 0.0, poisson_ratio = 0.0;
    double radius_m = 0.0;
    double displacement_m = 0.0;       ///< δ (the stiffness is independent of it: linear problem)
    PatchLoad load = PatchLoad::normal;
    PatchCondition condition = PatchCondition::mixed;
    double block_size_over_radius = 16.0;  ///< L/a: block depth and the mantle's half-diagonal
    int global_refinements = 0;            ///< uniform refinements of the coarse mesh
    int patch_refinements = 0;             ///< refinements of the cells within edge_band cell diameters of the patch disk (uniform on the patch)
    int edge_refinements = 3;              ///< refinements of the cells within edge_band cell diameters of the patch edge
    double edge_band = 1.0;                ///< in cell diameters, for the patch and the edge refinements
    int degree = 1;                        ///< Q1 or Q2 (isoparametric mapping of the same degree)
    double cg_relative_tolerance = 1e-10;  ///< on the residual, relative to the right-hand side
    int cg_max_iterations = 5000;
    PatchSolver solver = PatchSolver::cg_amg;
};

struct Patch3dResult {
    double stiffness_n_m = 0.0;          ///< k = 2W/δ² (normal, tangential); P/δ (hertz)
    double closed_form_n_m = 0.0;        ///< punch_normal_stiffness, patch_tangential_stiffness, or (4/3) a E* (hertz)
    double relative_error = 0.0;         ///< k/closed_form − 1
    double patch_force_n = 0.0;          ///< the patch reaction in the load direction (normal, hertz: the compressive force P > 0)
    /// Hertz load only (NaN otherwise): ∫ p r² dA / (P a²) of the discrete patch reaction (Hertz 2/5),
    /// and the smallest gap between the sphere and the free top face (r > a) over δ (Hertz: > 0,
    /// ≈ 1.2 (r/a − 1)^{3/2} near the edge; negative would mean the surface outside the patch penetrates
    /// the sphere, i.e. the true contact is larger than the patch).
    double second_moment_over_force_a2 = std::numeric_limits<double>::quiet_NaN();
    double min_gap_outside_over_delta = std::numeric_limits<double>::quiet_NaN();
    double strain_energy_j = 0.0;
    unsigned long long n_dofs = 0, n_cells = 0;
    double smallest_cell_m = 0.0;        ///< smallest cell diameter (at the patch edge)
    double patch_area_over_pi_a2 = 0.0;  ///< area of the discrete patch over πa² (1 when the edge is resolved)
    double volume_over_pi_l3 = 0.0;      ///< volume of the discrete block over πL³
    int cg_iterations = 0;               ///< 0 for the direct solver
    double cg_residual = 0.0;
    double wall_time_s = 0.0;            ///< mesh, assembly, AMG setup and CG (or the factorisation) together
    double solve_time_s = 0.0;           ///< AMG setup and CG, or the direct factorisation and solve
    int n_ranks = 1;
    int rank = 0;
};

/// Solve one load case. Throws std::invalid_argument for inputs out of range, std::runtime_error
/// when CG does not converge. MPI must be initialised (MpiSession) before the first call.
Patch3dResult solve_patch3d(const Patch3dProblem& problem, PatchCommunicator comm = PatchCommunicator::world);

/// MPI (and p4est, Trilinos) initialisation for a process that solves 3-D problems: the first
/// MpiSession object of a process initialises and its destruction finalises (once per process);
/// one made while MPI is already initialised does nothing. Threads: one per rank.
class MpiSession {
public:
    MpiSession(int& argc, char**& argv);
    MpiSession();  ///< without command-line arguments
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    static int world_rank();
    static int world_size();

private:
    struct Impl;
    Impl* impl_ = nullptr;
};

}  // namespace tabor::fem
