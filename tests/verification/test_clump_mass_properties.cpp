// Mass properties of rigid clumps (dem::union_mass_properties) against the closed-form union of
// two spheres in verification/rigid_body (stacked discs, exact Gauss–Legendre; its volume agrees with
// the sphere-lens formula) and the single sphere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tabor/dem/clump.hpp"
#include "tabor/verification/rigid_body.hpp"

using namespace tabor;
using tabor::Vec3;

namespace {
/// The accuracy union_mass_properties promises at its default resolution (n = 800, clump.hpp).
constexpr double kMassTol = 1e-5;
}  // namespace

TEST(ClumpMassProperties, SingleSphereMatchesClosedForm) {
    const double r = 0.7;
    const Vec3 c{0.3, -0.2, 1.1};
    const dem::MassProperties mp = dem::union_mass_properties({{c, r}});
    const double v = 4.0 / 3.0 * M_PI * r * r * r;  // sphere volume
    const double i = 0.4 * v * r * r;                // (2/5) m r² per unit density
    EXPECT_NEAR(mp.volume_m3 / v, 1.0, kMassTol);
    EXPECT_LT(tabor::norm(mp.centroid_m - c) / (2 * r), kMassTol);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) EXPECT_NEAR(mp.inertia_m5[a][b] / i, a == b ? 1.0 : 0.0, kMassTol) << a << b;
}

TEST(ClumpMassProperties, TwoSphereUnionMatchesClosedForm) {
    // unequal spheres, overlapping strongly, along an oblique axis so that all tensor entries are non-zero
    const double r1 = 1.0, r2 = 0.6, d = 1.1;
    const Vec3 axis = tabor::normalized(Vec3{1.0, 2.0, -0.5});
    const Vec3 c1{0.2, 0.1, -0.3};
    const dem::MassProperties mp = dem::union_mass_properties({{c1, r1}, {c1 + d * axis, r2}});
    const verification::AxialUnion u = verification::two_sphere_union(r1, r2, d);
    const double v1 = 4.0 / 3.0 * M_PI * r1 * r1 * r1, v2 = 4.0 / 3.0 * M_PI * r2 * r2 * r2;
    ASSERT_NEAR(u.volume, v1 + v2 - verification::sphere_lens_volume(r1, r2, d), 1e-12 * u.volume);  // the two closed forms agree
    EXPECT_NEAR(mp.volume_m3 / u.volume, 1.0, kMassTol);
    EXPECT_LT(tabor::norm(mp.centroid_m - (c1 + u.centroid_z * axis)) / (d + r1 + r2), kMassTol);
    // tensor about the centroid: I = I_t (1 − a aᵀ) + I_a a aᵀ
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            const double ref = u.transverse_moment * ((a == b ? 1.0 : 0.0) - axis[a] * axis[b]) + u.axial_moment * axis[a] * axis[b];
            EXPECT_NEAR(mp.inertia_m5[a][b] / u.transverse_moment, ref / u.transverse_moment, kMassTol) << a << b;
        }
}

// The error falls with the resolution (the accuracy statement in clump.hpp is measured, not assumed).
TEST(ClumpMassProperties, ConvergesWithResolution) {
    const double r1 = 1.0, r2 = 1.0, d = 1.0;
    const verification::AxialUnion u = verification::two_sphere_union(r1, r2, d);
    double previous = 1.0;
    for (int n : {50, 200, 800}) {
        const dem::MassProperties mp = dem::union_mass_properties({{{0, 0, 0}, r1}, {{0, 0, d}, r2}}, n);
        const double err = std::max({std::abs(mp.volume_m3 / u.volume - 1.0), std::abs(mp.inertia_m5[0][0] / u.transverse_moment - 1.0),
                                     std::abs(mp.inertia_m5[2][2] / u.axial_moment - 1.0)});
        EXPECT_LT(err, previous / 4.0) << "n = " << n;  // at least n^(−1) per factor 4 in n; n^(−3/2) expected
        previous = err;
    }
}
