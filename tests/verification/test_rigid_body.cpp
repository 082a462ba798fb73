// The rigid-body references of the clump verification cases (verification/src/rigid_body.cpp):
// Jacobi elliptic functions against their identities and tabulated values, the Euler-top closed
// form against Euler's equations and its conserved quantities, and the two-sphere union against
// the lens formula.
#include <gtest/gtest.h>

#include <cmath>

#include "tabor/verification/rigid_body.hpp"

using namespace tabor::verification;

TEST(JacobiElliptic, IdentitiesAndLimits) {
    for (double m : {0.0, 0.1, 0.5, 0.9, 0.999}) {
        for (double u : {-2.0, 0.0, 0.3, 1.0, 2.5, 7.0}) {
            const JacobiSnCnDn j = jacobi_elliptic(u, m);
            EXPECT_NEAR(j.sn * j.sn + j.cn * j.cn, 1.0, 1e-14);      // sn² + cn² = 1
            EXPECT_NEAR(j.dn * j.dn + m * j.sn * j.sn, 1.0, 1e-14);  // dn² + m sn² = 1 [AS64 16.9.1]
        }
        if (m < 1.0) {
            const JacobiSnCnDn q = jacobi_elliptic(complete_elliptic_k(m), m);  // quarter period: sn = 1, cn = 0
            EXPECT_NEAR(q.sn, 1.0, 1e-13);
            EXPECT_NEAR(q.cn, 0.0, 1e-7);
        }
    }
    EXPECT_NEAR(jacobi_elliptic(0.7, 0.0).sn, std::sin(0.7), 1e-15);
    EXPECT_NEAR(jacobi_elliptic(0.7, 1.0).sn, std::tanh(0.7), 1e-15);
    EXPECT_NEAR(complete_elliptic_k(0.0), M_PI / 2.0, 1e-15);
    EXPECT_NEAR(complete_elliptic_k(0.5), 1.8540746773013719, 1e-14);  // [AS64] table 17.1
    // derivative d sn/du = cn dn [AS64 16.16.1], by central differences
    const double m = 0.6, u = 0.9, h = 1e-5;
    const double dsn = (jacobi_elliptic(u + h, m).sn - jacobi_elliptic(u - h, m).sn) / (2 * h);
    const JacobiSnCnDn j = jacobi_elliptic(u, m);
    EXPECT_NEAR(dsn, j.cn * j.dn, 1e-9);
}

TEST(EulerTop, SatisfiesEulersEquationsAndConservesEnergyAndMomentum) {
    const std::array<double, 3> I{1.0, 2.0, 3.5};
    const EulerTop top(I, 1.0, 1.2);
    const auto w0 = top.omega(0.0);
    EXPECT_NEAR(w0[0], 1.0, 1e-14);
    EXPECT_NEAR(w0[1], 0.0, 1e-14);
    EXPECT_NEAR(w0[2], 1.2, 1e-14);
    auto energy = [&](const std::array<double, 3>& w) { return I[0] * w[0] * w[0] + I[1] * w[1] * w[1] + I[2] * w[2] * w[2]; };
    auto m2 = [&](const std::array<double, 3>& w) {
        return I[0] * I[0] * w[0] * w[0] + I[1] * I[1] * w[1] * w[1] + I[2] * I[2] * w[2] * w[2];
    };
    const double h = 1e-5;
    for (double t : {0.3, 1.7, 0.5 * top.period(), 3.0 * top.period() + 0.2}) {
        const auto w = top.omega(t), wp = top.omega(t + h), wm = top.omega(t - h);
        EXPECT_NEAR(energy(w), energy(w0), 1e-13);
        EXPECT_NEAR(m2(w), m2(w0), 1e-13);
        EXPECT_NEAR(I[0] * (wp[0] - wm[0]) / (2 * h), (I[1] - I[2]) * w[1] * w[2], 1e-8);
        EXPECT_NEAR(I[1] * (wp[1] - wm[1]) / (2 * h), (I[2] - I[0]) * w[2] * w[0], 1e-8);
        EXPECT_NEAR(I[2] * (wp[2] - wm[2]) / (2 * h), (I[0] - I[1]) * w[0] * w[1], 1e-8);
    }
    const auto wT = top.omega(top.period());  // ω is periodic with the stated period
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(wT[k], w0[k], 1e-12);
    EXPECT_THROW(EulerTop(I, 3.0, 0.1), std::invalid_argument);  // M² < 2EI2: the other branch
}

TEST(TwoSphereUnion, AgreesWithLensFormulaAndSphereLimit) {
    const AxialUnion u = two_sphere_union(1.0, 0.6, 1.1);
    EXPECT_NEAR(u.volume, 4.0 / 3.0 * M_PI * (1.0 + 0.216) - sphere_lens_volume(1.0, 0.6, 1.1), 1e-13);
    // a tiny second sphere (r = 1e-3) poking out of the first: the union differs from the first
    // sphere by less than the small sphere's volume 4.2e-9 (and its moments by less than ~1e-8)
    const AxialUnion s = two_sphere_union(1.0, 1e-3, 1.0 - 5e-4);
    EXPECT_NEAR(s.volume, 4.0 / 3.0 * M_PI, 4.2e-9);
    EXPECT_NEAR(s.axial_moment, 0.4 * 4.0 / 3.0 * M_PI, 1e-8);
    EXPECT_NEAR(s.transverse_moment, 0.4 * 4.0 / 3.0 * M_PI, 1e-8);
}
