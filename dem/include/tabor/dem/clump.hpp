// Tabor DEM — rigid multi-sphere clumps: shape templates, mass properties of a union of
// overlapping spheres, quaternions, and the NO_SQUISH free-rotation step.
//
// A clump is a rigid body made of overlapping member spheres. Its mass, centre of mass and
// inertia tensor are those of the union of the spheres (overlaps counted once), found by column
// integration (below); the body frame is the principal frame, so the inertia tensor there is
// diagonal (I1 ≤ I2 ≤ I3). Orientation is a unit quaternion q mapping body to lab coordinates.
//
// References:
//   [MI02] T.F. Miller III, M. Eleftheriou, P. Pattnaik, A. Ndirango, D. Newns, G.J. Martyna,
//          J. Chem. Phys. 116 (2002) 8649 ("NO_SQUISH": symplectic, time-reversible splitting of
//          the free rigid rotor into exact rotations about the body axes).
//   [SH85] K. Shoemake, SIGGRAPH '85 (quaternions); Graphics Gems III (1992) (uniform random
//          rotations).
//   [LL76] L.D. Landau, E.M. Lifshitz, Mechanics, 3rd ed. (1976) §32 (inertia tensor), §35–37
//          (Euler's equations).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tabor/core/vec3.hpp"

namespace tabor::dem {

// ---------------------------------------------------------------------------------------------
// Quaternions
// ---------------------------------------------------------------------------------------------

/// Unit quaternion w + x i + y j + z k (rotation by angle θ about unit axis n:
/// (cos θ/2, sin θ/2 n)). Trivially copyable (checkpoints write it byte for byte).
struct Quat {
    double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

/// Hamilton product a ⊗ b (rotation b first, then a).
constexpr Quat operator*(const Quat& a, const Quat& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
constexpr Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline Quat normalized(const Quat& q) {
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    return {q.w / n, q.x / n, q.y / n, q.z / n};
}
/// Rotation by angle_rad about a unit axis.
Quat axis_angle(const Vec3& unit_axis, double angle_rad);
/// v' = q v q* (body → lab when q is a clump orientation): v + 2w (u × v) + 2 u × (u × v), u = (x, y, z).
inline Vec3 rotate(const Quat& q, const Vec3& v) {
    const Vec3 u{q.x, q.y, q.z};
    const Vec3 t = 2.0 * cross(u, v);
    return v + q.w * t + cross(u, t);
}
/// v' = q* v q (lab → body).
inline Vec3 rotate_inverse(const Quat& q, const Vec3& v) { return rotate(conjugate(q), v); }

/// The rotation matrix of a unit quaternion, for applying one rotation to many vectors.
struct Rotation {
    double m[3][3];
    Vec3 apply(const Vec3& v) const {  ///< R v  (= rotate(q, v))
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    Vec3 apply_transposed(const Vec3& v) const {  ///< Rᵀ v  (= rotate_inverse(q, v))
        return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z, m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
                m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
    }
};
inline Rotation rotation_of(const Quat& q) {
    const double w = q.w, x = q.x, y = q.y, z = q.z;
    return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
             {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
             {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}
/// Quaternion of a proper rotation matrix (row-major, columns = images of the axes), Shepperd's method.
Quat from_rotation_matrix(const std::array<std::array<double, 3>, 3>& m);
/// Uniformly distributed random rotation (Shoemake 1992 [SH85]): with u1, u2, u3 uniform on (0, 1),
/// q = (√(1−u1) sin 2πu2, √(1−u1) cos 2πu2, √u1 sin 2πu3, √u1 cos 2πu3).
Quat random_orientation(std::mt19937_64& rng);

// ---------------------------------------------------------------------------------------------
// Shapes and their mass properties
// ---------------------------------------------------------------------------------------------

/// One member sphere of a clump: centre offset and radius (m, or any length unit in a template).
struct ClumpSphere {
    Vec3 offset_m{};
    double radius_m = 0.0;
};

/// Volume, centroid and second moments of a solid of unit density.
struct MassProperties {
    double volume_m3 = 0.0;
    Vec3 centroid_m{};
    /// Inertia tensor per unit density about the centroid, I_ab = ∫ (|r|² δ_ab − r_a r_b) dV (m⁵) [LL76 §32].
    std::array<std::array<double, 3>, 3> inertia_m5{};
};

/// Mass properties of the union of spheres, overlaps counted once, by column integration: the
/// bounding box's xy projection is divided into n × n cells; along the z column through each cell
/// midpoint the union of the member chords [z_c − h, z_c + h], h = √(r² − ρ²), is formed exactly
/// (interval merge) and ∫1, ∫z, ∫z² over it are taken in closed form; the xy integral is the
/// midpoint rule. Only the xy quadrature errs: the integrand has a square-root edge at each
/// projected disc, so the error falls as n^(−3/2) or faster. Accuracy, measured against the
/// analytic sphere and two-sphere union (tests/dem/test_clumps.cpp, verification case
/// clump_mass_properties): at n = 800, volume, centroid and principal moments within 1e-5
/// relative (centroid: of the clump's length). Throws std::invalid_argument for no spheres, a
/// radius ≤ 0 or n < 8.
MassProperties union_mass_properties(const std::vector<ClumpSphere>& spheres, int n = 800);

/// Eigen-decomposition of a symmetric 3×3 matrix by cyclic Jacobi rotations: eigenvalues in
/// ascending order, and the orthonormal eigenvectors as the columns of a proper rotation (det +1).
struct SymmetricEigen {
    std::array<double, 3> values{};
    std::array<std::array<double, 3>, 3> vectors{};  ///< vectors[row][col]: column k is eigenvector k
};
SymmetricEigen symmetric_eigen(const std::array<std::array<double, 3>, 3>& a);

/// A clump shape in its principal body frame, scaled to a volume-equivalent diameter of 1 m (a
/// particle of volume-equivalent diameter d has offsets and radii × d, volume × d³, moments × d⁵).
struct ClumpShape {
    std::string name;                   ///< "pair", "triplet", "spheres"
    std::vector<ClumpSphere> members;   ///< in the principal frame, centred on the centre of mass; empty: a plain sphere
    double volume_m3 = 0.0;             ///< = π/6 (d = 1 m)
    std::array<double, 3> principal_m5{};  ///< principal moments per unit density, ascending (d = 1 m)

    bool is_clump() const { return !members.empty(); }
    /// Smallest and largest member radius over the volume-equivalent diameter.
    double min_radius_ratio() const;
    double max_radius_ratio() const;
    /// Largest distance of a member surface from the centre of mass, over d.
    double extent_ratio() const;
};

/// Build a shape from member spheres in any frame and length unit: integrate the union
/// (union_mass_properties with n), move to the centroid, rotate into the principal frame and
/// scale to unit volume-equivalent diameter. Throws std::invalid_argument naming the problem
/// (no spheres, radius ≤ 0, members that do not form one connected overlapping body).
ClumpShape make_clump_shape(std::string name, const std::vector<ClumpSphere>& spheres, int n = 800);

/// Two equal overlapping spheres whose union has length/width = aspect_ratio ∈ [1, 2): radius r,
/// centre distance 2r(AR − 1). AR = 1 is the single sphere.
std::vector<ClumpSphere> pair_template(double aspect_ratio);
/// Three equal spheres on a line, union length/width = aspect_ratio ∈ [1, 3): neighbour distance r(AR − 1).
std::vector<ClumpSphere> triplet_template(double aspect_ratio);

// ---------------------------------------------------------------------------------------------
// Rigid-body rotation
// ---------------------------------------------------------------------------------------------

/// Free rotation of a rigid body over h by NO_SQUISH [MI02], written for the body-frame angular
/// momentum L (the conjugate-momentum form of [MI02] is equivalent): the free-rotor Hamiltonian
/// T = Σ_k L_k²/(2 I_k) is split into its three terms, each solved exactly — term k rotates the
/// body about its axis k by φ_k = t L_k/I_k (q ← q ⊗ (cos φ/2, sin φ/2 e_k)) while L turns by −φ_k
/// about e_k in the body frame (L_k unchanged) — and composed symmetrically,
/// R3(h/2) R2(h/2) R1(h) R2(h/2) R3(h/2). Symplectic and time-reversible, second order; each
/// sub-step conserves |L| and the lab-frame L exactly, and the energy error stays bounded, O(h²).
/// Stable for asymmetric tops (no drift onto the unstable intermediate axis).
void no_squish_free_rotation(Quat& q, Vec3& angular_momentum_body, const std::array<double, 3>& principal_inertia, double h);

/// Angular velocity in the lab frame, ω = q (L_k / I_k) q*.
Vec3 lab_angular_velocity(const Quat& q, const Vec3& angular_momentum_body, const std::array<double, 3>& principal_inertia);

}  // namespace tabor::dem
