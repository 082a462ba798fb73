// Tabor verification — independent references for rigid clumps: the torque-free asymmetric top
// (closed form in Jacobi elliptic functions, and CVODE on Euler's equations) and the mass
// properties of a union of two spheres (closed form). No DEM code.
//
// References:
//   [LL76] L.D. Landau, E.M. Lifshitz, Mechanics, 3rd ed. (1976) §37 (free asymmetric top).
//   [AS64] M. Abramowitz, I.A. Stegun, Handbook of Mathematical Functions (1964) §16.4 (Jacobi
//          elliptic functions by the arithmetic–geometric mean), §17.6 (K(m)), §25.4.29 (Gauss).
#pragma once

#include <array>
#include <vector>

namespace tabor::verification {

/// Jacobi elliptic functions sn, cn, dn of argument u and parameter m = k² ∈ [0, 1], by the
/// descending AGM / Landen scheme [AS64 16.4.14]: a0 = 1, b0 = √(1 − m), c0 = √m; a_{n+1} =
/// (a_n + b_n)/2, b_{n+1} = √(a_n b_n), c_{n+1} = (a_n − b_n)/2 until c_N ≈ 0; φ_N = 2^N a_N u;
/// φ_{n−1} = (φ_n + asin(c_n sin φ_n / a_n))/2; sn = sin φ_0, cn = cos φ_0, dn = cos φ_0/cos(φ_1 − φ_0).
struct JacobiSnCnDn {
    double sn = 0.0, cn = 1.0, dn = 1.0;
};
JacobiSnCnDn jacobi_elliptic(double u, double m);

/// Complete elliptic integral of the first kind K(m) = π / (2 AGM(1, √(1 − m))) [AS64 17.6].
double complete_elliptic_k(double m);

/// The torque-free asymmetric top I1 < I2 < I3 started from body angular velocity ω(0) =
/// (ω1_0, 0, ω3_0), ω1_0, ω3_0 > 0, with M² = Σ(I_k ω_k)² > 2 E I2 (the angular velocity
/// circulates about body axis 3: ω3 never changes sign) [LL76 §37, eq. 37.10]:
///   ω1 = √((2EI3 − M²)/(I1(I3 − I1))) cn τ,  ω2 = √((2EI3 − M²)/(I2(I3 − I2))) sn τ,
///   ω3 = √((M² − 2EI1)/(I3(I3 − I1))) dn τ,  τ = t √((I3 − I2)(M² − 2EI1)/(I1 I2 I3)),
///   m = k² = (I2 − I1)(2EI3 − M²) / ((I3 − I2)(M² − 2EI1));  period of ω: 4K(m)/(dτ/dt).
/// Throws std::invalid_argument if the start is not of that form.
class EulerTop {
public:
    EulerTop(const std::array<double, 3>& inertia, double omega1_0, double omega3_0);
    std::array<double, 3> omega(double t) const;  ///< body-frame angular velocity (rad/s)
    double period() const { return period_; }      ///< of ω(t) (s)
    double parameter() const { return m_; }

private:
    std::array<double, 3> amp_{};
    double rate_ = 0.0, m_ = 0.0, period_ = 0.0;
};

/// Euler's equations I1 ω̇1 = (I2 − I3) ω2 ω3 (and cyclic) integrated by CVODE (Adams, rtol)
/// from ω0, sampled at `times` (ascending, ≥ 0): body angular velocity at each.
std::vector<std::array<double, 3>> euler_equations_cvode(const std::array<double, 3>& inertia, const std::array<double, 3>& omega0,
                                                         const std::vector<double>& times, double rtol = 1e-12);

/// Mass properties (unit density) of the union of two spheres with centres on the z axis at 0
/// and d, |r1 − r2| < d < r1 + r2. The union is a solid of revolution with ρ²(z) = r1² − z² below
/// the plane z* = (d² + r1² − r2²)/(2d) where the surfaces meet and r2² − (z − d)² above; V = ∫πρ²,
/// z_c = ∫πzρ²/V, axial moment ∫πρ⁴/2, transverse moment about the centroid ∫π(ρ⁴/4 + z²ρ²) − V z_c²
/// (stacked discs, parallel axes). The integrands are polynomials of degree ≤ 4 on each side of z*,
/// integrated exactly by 5-point Gauss–Legendre [AS64 25.4.29]. The volume equals the sphere
/// volumes less the lens π(r1 + r2 − d)²(d² + 2d(r1 + r2) − 3(r1 − r2)²)/(12d).
struct AxialUnion {
    double volume = 0.0, centroid_z = 0.0, axial_moment = 0.0, transverse_moment = 0.0;
};
AxialUnion two_sphere_union(double r1, double r2, double d);
double sphere_lens_volume(double r1, double r2, double d);

}  // namespace tabor::verification
