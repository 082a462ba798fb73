// Tests for the DEM wall geometries (tabor/dem/geometry.hpp) and the STL reader/writers.
#include "tabor/dem/geometry.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace tabor;
using namespace tabor::dem;
namespace fs = std::filesystem;

constexpr double kTol = 1e-12;

#define EXPECT_VEC_NEAR(a, b, tol)               \
    do {                                         \
        const Vec3 va_ = (a), vb_ = (b);         \
        EXPECT_NEAR(va_.x, vb_.x, tol) << #a;    \
        EXPECT_NEAR(va_.y, vb_.y, tol) << #a;    \
        EXPECT_NEAR(va_.z, vb_.z, tol) << #a;    \
    } while (0)

std::vector<SurfaceContact> query(const Geometry& g, const Vec3& c, double cutoff) {
    std::vector<SurfaceContact> out;
    g.contacts(c, cutoff, out);
    return out;
}

/// Every contact must satisfy the interface invariants: unit normal along centre - point,
/// distance = |centre - point| < cutoff.
void check_invariants(const std::vector<SurfaceContact>& cs, const Vec3& c, double cutoff) {
    for (const SurfaceContact& k : cs) {
        EXPECT_NEAR(norm(k.normal), 1.0, 1e-12);
        EXPECT_NEAR(k.distance, norm(c - k.point), 1e-12);
        EXPECT_LT(k.distance, cutoff);
        EXPECT_GE(k.distance, 0.0);
        if (k.distance > 1e-9) {
            EXPECT_VEC_NEAR(k.normal, (c - k.point) / k.distance, 1e-9);
        }
    }
}

// --- Plane ----------------------------------------------------------------------------------------

TEST(Plane, ClosestPointBothSides) {
    const Plane p({0, 0, 1}, {0, 0, 2});  // normal is normalised
    // Above: distance = z - 1 = 0.5, foot of the perpendicular (x, y, 1).
    auto c = query(p, {0.3, -0.2, 1.5}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0.3, -0.2, 1.0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(c[0].distance, 0.5, kTol);
    EXPECT_EQ(c[0].element, 0);
    // Below (two-sided): distance 1 - 0.8 = 0.2, normal -z.
    c = query(p, {1, 1, 0.8}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, -1), kTol);
    EXPECT_NEAR(c[0].distance, 0.2, 1e-15);
    // Out of range, and distance == cutoff is excluded (strict <).
    EXPECT_TRUE(query(p, {0, 0, 3}, 1.0).empty());
    EXPECT_TRUE(query(p, {0, 0, 2}, 1.0).empty());
    EXPECT_TRUE(query(p, {0, 0, 1.5}, 0.0).empty());
}

TEST(Plane, Tilted) {
    // Normal (1,1,0)/sqrt2 through the origin; centre (1,0,0): d = 1/sqrt2, foot (0.5,-0.5,0).
    const Plane p({0, 0, 0}, {1, 1, 0});
    auto c = query(p, {1, 0, 0}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].distance, 1 / std::sqrt(2.0), kTol);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0.5, -0.5, 0), kTol);
    Vec3 lo, hi;
    p.bounding_box(lo, hi);
    EXPECT_TRUE(std::isinf(lo.x) && std::isinf(hi.y));
    const Plane floor({0, 0, -2}, {0, 0, 1});
    floor.bounding_box(lo, hi);
    EXPECT_EQ(lo.z, -2.0);
    EXPECT_EQ(hi.z, -2.0);
    EXPECT_TRUE(std::isinf(lo.x) && lo.x < 0 && std::isinf(hi.x) && hi.x > 0);
}

// --- Disk -----------------------------------------------------------------------------------------

TEST(Disk, FaceAndRim) {
    const Disk d({0, 0, 0}, {0, 0, 1}, 1.0);
    // Over the face: foot of the perpendicular, distance = |z|.
    auto c = query(d, {0.5, 0, 0.2}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0.5, 0, 0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(c[0].distance, 0.2, kTol);
    c = query(d, {0, 0.3, -0.1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, -1), kTol);
    // Beyond the rim: rim point (1,0,0); centre - rim = (0.3, 0, 0.4): a 3-4-5 triangle, dist 0.5.
    c = query(d, {1.3, 0, 0.4}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 0, 0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0.6, 0, 0.8), kTol);
    EXPECT_NEAR(c[0].distance, 0.5, kTol);
    // In the plane beyond the rim: radial normal.
    c = query(d, {0, -1.2, 0}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, -1, 0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, -1, 0), kTol);
    EXPECT_NEAR(c[0].distance, 0.2, kTol);
    // Close to the infinite plane but far from the finite disk: no contact.
    EXPECT_TRUE(query(d, {2, 0, 0.1}, 0.5).empty());
    check_invariants(query(d, {1.1, 0.7, -0.3}, 1.0), {1.1, 0.7, -0.3}, 1.0);
}

TEST(Disk, BoundingBox) {
    const Disk d({1, 2, 3}, {1, 0, 0}, 0.5);
    Vec3 lo, hi;
    d.bounding_box(lo, hi);
    EXPECT_VEC_NEAR(lo, Vec3(1, 1.5, 2.5), kTol);
    EXPECT_VEC_NEAR(hi, Vec3(1, 2.5, 3.5), kTol);
}

// --- Cylinder -------------------------------------------------------------------------------------

TEST(Cylinder, InsideOutsideAndRims) {
    const Cylinder cy({0, 0, 0}, {0, 0, 1}, 1.0, 2.0);  // r = 1, z in [0, 2]
    // Inside: rho = 0.6, wall at rho = 1: distance 0.4, normal points inwards (-x).
    auto c = query(cy, {0.6, 0, 1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 0, 1), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(-1, 0, 0), kTol);
    EXPECT_NEAR(c[0].distance, 0.4, kTol);
    // Outside: rho = 1.5 -> distance 0.5, normal +y.
    c = query(cy, {0, 1.5, 0.5}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, 1, 0.5), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 1, 0), kTol);
    EXPECT_NEAR(c[0].distance, 0.5, kTol);
    // Below the open bottom end, inside radius: closest is the bottom rim (1,0,0);
    // centre - rim = (-0.2, 0, -0.3), distance sqrt(0.13).
    c = query(cy, {0.8, 0, -0.3}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 0, 0), kTol);
    EXPECT_NEAR(c[0].distance, std::sqrt(0.13), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(-0.2, 0, -0.3) / std::sqrt(0.13), kTol);
    // Above the top rim, outside: rim (1,0,2), offset (0.3, 0, 0.4): distance 0.5.
    c = query(cy, {1.3, 0, 2.4}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 0, 2), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0.6, 0, 0.8), kTol);
    // Open end: a centre on the axis just beyond the end is far from the rim, not at 0.1.
    c = query(cy, {0, 0, 2.1}, 0.5);
    EXPECT_TRUE(c.empty());
    // On the axis: all wall points at distance 1; exactly one contact.
    c = query(cy, {0, 0, 1}, 1.5);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].distance, 1.0, kTol);
    check_invariants(c, {0, 0, 1}, 1.5);
}

TEST(Cylinder, TiltedAxisAndBox) {
    const Cylinder cy({0, 0, 0}, {1, 0, 0}, 1.0, 2.0);  // axis along x
    auto c = query(cy, {1, 0, 0.7}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 0, 1), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, -1), kTol);
    EXPECT_NEAR(c[0].distance, 0.3, kTol);
    Vec3 lo, hi;
    Cylinder({0, 0, 0}, {0, 0, 1}, 1.0, 2.0).bounding_box(lo, hi);
    EXPECT_VEC_NEAR(lo, Vec3(-1, -1, 0), kTol);
    EXPECT_VEC_NEAR(hi, Vec3(1, 1, 2), kTol);
}

// --- TruncatedCone --------------------------------------------------------------------------------

TEST(TruncatedCone, Hopper) {
    // Meridian from (r, z) = (0.5, 0) to (1.5, 1): direction (1,1)/sqrt2.
    const TruncatedCone h({0, 0, 0}, {0, 0, 1}, 0.0, 1.0, 0.5, 1.5);
    // Query (rho, z) = (0.5, 0.5): projection parameter s = ((0.5-0.5)*1 + 0.5*1) / 2 = 0.25,
    // foot (0.75, 0.25); offset (-0.25, 0.25): distance 0.25*sqrt2, normal (-1, 1)/sqrt2 (inside).
    auto c = query(h, {0.5, 0, 0.5}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0.75, 0, 0.25), kTol);
    EXPECT_NEAR(c[0].distance, 0.25 * std::sqrt(2.0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(-1, 0, 1) / std::sqrt(2.0), kTol);
    // Same in another meridian (rotated 90 deg about the axis).
    c = query(h, {0, 0.5, 0.5}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, 0.75, 0.25), kTol);
    // Below the outlet: (rho, z) = (0.5, -0.4): s < 0 -> outlet rim (0.5, 0): distance 0.4.
    c = query(h, {0, 0.5, -0.4}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, 0.5, 0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, -1), kTol);
    EXPECT_NEAR(c[0].distance, 0.4, kTol);
    // Beyond the top rim (1.5, 1): (rho, z) = (1.8, 1.4): offset (0.3, 0.4): distance 0.5.
    c = query(h, {1.8, 0, 1.4}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1.5, 0, 1), kTol);
    EXPECT_NEAR(c[0].distance, 0.5, kTol);
    Vec3 lo, hi;
    h.bounding_box(lo, hi);
    EXPECT_VEC_NEAR(lo, Vec3(-1.5, -1.5, 0), kTol);
    EXPECT_VEC_NEAR(hi, Vec3(1.5, 1.5, 1), kTol);
}

TEST(TruncatedCone, Apex) {
    // r1 = 0: a closed cone tip at z = 1. Above the tip on the axis: distance 0.5 to the tip.
    const TruncatedCone cone({0, 0, 0}, {0, 0, 1}, 0.0, 1.0, 1.0, 0.0);
    auto c = query(cone, {0, 0, 1.5}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(c[0].distance, 0.5, kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, 1), kTol);
}

// --- HalfCylinder ---------------------------------------------------------------------------------

TEST(HalfCylinder, SurfaceSeamsAndSplit) {
    // Half with outward +x: the surface is x >= 0 of the cylinder r = 1, z in [0, 2]; the seams are
    // the lines (0, +-1, z).
    HalfCylinder a({0, 0, 0}, {0, 0, 1}, 1.0, 2.0, {1, 0, 0}, "left");
    auto c = query(a, {0.5, 0, 1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 0, 1), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(-1, 0, 0), kTol);
    EXPECT_NEAR(c[0].distance, 0.5, kTol);
    // Centre in the missing half, towards +y: closest is the seam (0, 1, 1): offset (-0.5,-0.7,0).
    c = query(a, {-0.5, 0.3, 1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, 1, 1), kTol);
    EXPECT_NEAR(c[0].distance, std::sqrt(0.74), kTol);
    // Outside near the -y seam and below the bottom rim: corner point (0, -1, 0).
    c = query(a, {-0.2, -1.1, -0.2}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, -1, 0), kTol);
    EXPECT_NEAR(c[0].distance, std::sqrt(0.09), kTol);
    check_invariants(c, {-0.2, -1.1, -0.2}, 1.0);

    Vec3 lo, hi;
    a.bounding_box(lo, hi);
    EXPECT_VEC_NEAR(lo, Vec3(0, -1, 0), kTol);
    EXPECT_VEC_NEAR(hi, Vec3(1, 1, 2), kTol);

    // Split mould: the other half (outward -x), then move the halves apart at 0.1 m/s for 1 s.
    HalfCylinder b({0, 0, 0}, {0, 0, 1}, 1.0, 2.0, {-1, 0, 0}, "right");
    c = query(b, {-0.5, 0, 1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(-1, 0, 1), kTol);
    a.set_velocity({0.1, 0, 0});
    b.set_velocity({-0.1, 0, 0});
    for (int i = 0; i < 10; ++i) {
        a.advance(0.1);
        b.advance(0.1);
    }
    c = query(a, {0.5, 0, 1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].point.x, 1.1, 1e-12);
    EXPECT_NEAR(c[0].distance, 0.6, 1e-12);
    c = query(b, {-0.5, 0, 1}, 1.0);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].point.x, -1.1, 1e-12);
    EXPECT_VEC_NEAR(b.displacement(), Vec3(-0.1, 0, 0), 1e-12);

    EXPECT_THROW(HalfCylinder({0, 0, 0}, {0, 0, 1}, 1.0, 2.0, {0, 0, 3}), std::invalid_argument);
}

TEST(HalfCylinder, FarQueriesSkipOnlyWhatTheExactPathRejects) {
    // HalfCylinder::contacts leaves early, without the hypot, where the squared radial distance
    // lies clearly inside R − cutoff or outside R + cutoff. The reference here is the exact rule
    // of the full path: a contact iff |hypot(x, y) − R| < cutoff (the half x ≥ 0, z inside). Queries
    // lie within a few ulps of both thresholds, where rounding decides, and far from them.
    const double R = 0.25e-3, cutoff = 40e-6;
    HalfCylinder m({0, 0, 0}, {0, 0, 1}, R, 3.4e-3, {1, 0, 0}, "mould");
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(-0.5 * M_PI, 0.5 * M_PI), ulps(-40.0, 40.0), far(0.0, 2.0);
    int contacts = 0, near_threshold = 0;
    for (int k = 0; k < 200000; ++k) {
        const double threshold = k % 2 ? R - cutoff : R + cutoff;
        const double rho = k % 10 == 9 ? far(rng) * R : threshold * (1.0 + ulps(rng) * 0x1p-52);
        const double phi = angle(rng);
        const Vec3 x{rho * std::cos(phi), rho * std::sin(phi), 1e-3};
        const double exact = std::fabs(std::hypot(x.x, x.y) - R);
        const auto c = query(m, x, cutoff);
        ASSERT_EQ(c.size(), exact < cutoff ? 1u : 0u) << "rho = " << rho << ", phi = " << phi;
        contacts += static_cast<int>(c.size());
        near_threshold += std::fabs(exact - cutoff) < 1e-12 * cutoff;
    }
    EXPECT_GT(contacts, 1000);         // both outcomes are exercised
    EXPECT_GT(near_threshold, 100000);  // and most queries sit on the thresholds
}

// --- Box ------------------------------------------------------------------------------------------

TEST(Box, InnerWallsEdgesAndOutside) {
    const Box b({0, 0, 0}, {1, 2, 3});
    // Near the (-x, -y) inner edge: one contact per touched face, elements 0 and 2.
    auto c = query(b, {0.1, 0.1, 1.5}, 0.2);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0].element, 0);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(1, 0, 0), kTol);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0, 0.1, 1.5), kTol);
    EXPECT_EQ(c[1].element, 2);
    EXPECT_VEC_NEAR(c[1].normal, Vec3(0, 1, 0), kTol);
    // Inner corner: three faces.
    EXPECT_EQ(query(b, {0.9, 1.9, 2.9}, 0.2).size(), 3u);
    // Centre of the box: nearest faces are the x faces at 0.5.
    EXPECT_TRUE(query(b, {0.5, 1, 1.5}, 0.4).empty());
    c = query(b, {0.5, 1, 1.5}, 0.6);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[1].element, 1);
    EXPECT_VEC_NEAR(c[1].normal, Vec3(-1, 0, 0), kTol);
    // Outside near a convex edge: ONE contact at the edge point (1, 2, 1.5).
    c = query(b, {1.2, 2.1, 1.5}, 0.5);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 2, 1.5), kTol);
    EXPECT_NEAR(c[0].distance, std::sqrt(0.05), kTol);
    EXPECT_EQ(c[0].element, 1);  // x is the axis furthest outside
    // Outside above the top face.
    c = query(b, {0.5, 1, 3.2}, 0.5);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c[0].element, 5);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(c[0].distance, 0.2, 1e-12);
}

// --- Triangle meshes --------------------------------------------------------------------------------

/// Unit cube [0,1]^3 as 12 triangles with outward winding; each face split along a diagonal.
std::vector<Triangle> unit_cube() {
    const Vec3 p[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};
    std::vector<Triangle> t;
    for (const auto& q : quads) {
        t.push_back({p[q[0]], p[q[1]], p[q[2]]});
        t.push_back({p[q[0]], p[q[2]], p[q[3]]});
    }
    return t;
}

/// Squared distance from p to the nearest triangle, brute force.
double brute_distance(const std::vector<Triangle>& tris, const Vec3& p) {
    double best = 1e300;
    for (const Triangle& t : tris) {
        int region;
        best = std::min(best, norm2(p - closest_point_on_triangle(p, t.a, t.b, t.c, region)));
    }
    return std::sqrt(best);
}

TEST(ClosestPointOnTriangle, Regions) {
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    int r;
    EXPECT_VEC_NEAR(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c, r), Vec3(0.2, 0.2, 0), kTol);
    EXPECT_EQ(r, 6);
    EXPECT_VEC_NEAR(closest_point_on_triangle({-1, -1, 0.5}, a, b, c, r), a, kTol);
    EXPECT_EQ(r, 0);
    EXPECT_VEC_NEAR(closest_point_on_triangle({2, -0.5, 0}, a, b, c, r), b, kTol);
    EXPECT_EQ(r, 1);
    EXPECT_VEC_NEAR(closest_point_on_triangle({-0.5, 2, 0}, a, b, c, r), c, kTol);
    EXPECT_EQ(r, 2);
    EXPECT_VEC_NEAR(closest_point_on_triangle({0.5, -1, 0}, a, b, c, r), Vec3(0.5, 0, 0), kTol);
    EXPECT_EQ(r, 3);
    EXPECT_VEC_NEAR(closest_point_on_triangle({1, 1, 0}, a, b, c, r), Vec3(0.5, 0.5, 0), kTol);
    EXPECT_EQ(r, 4);
    EXPECT_VEC_NEAR(closest_point_on_triangle({-1, 0.5, 3}, a, b, c, r), Vec3(0, 0.5, 0), kTol);
    EXPECT_EQ(r, 5);
}

TEST(TriangleMesh, CubeTopology) {
    const TriangleMesh m(unit_cube());
    EXPECT_EQ(m.num_triangles(), 12u);
    EXPECT_EQ(m.num_vertices(), 8u);
    EXPECT_EQ(m.num_edges(), 18u);  // 12 cube edges + 6 face diagonals
    EXPECT_EQ(m.num_facets(), 6u);  // each pair of coplanar triangles is one facet
    EXPECT_EQ(m.num_dropped(), 0u);
    Vec3 lo, hi;
    m.bounding_box(lo, hi);
    EXPECT_VEC_NEAR(lo, Vec3(0, 0, 0), 0.0);
    EXPECT_VEC_NEAR(hi, Vec3(1, 1, 1), 0.0);
    EXPECT_VEC_NEAR(m.position(), Vec3(0.5, 0.5, 0.5), 0.0);
}

TEST(TriangleMesh, CubeOneContactPerTouchedFeature) {
    const TriangleMesh m(unit_cube());
    const int nf = 6, ne = 18;
    // Inside, over the bottom face, exactly above the face diagonal (0,0,0)-(1,1,0) shared by the
    // two coplanar triangles: ONE contact, distance 0.1, normal +z.
    auto c = query(m, {0.5, 0.5, 0.1}, 0.2);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0.5, 0.5, 0), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, 0, 1), kTol);
    EXPECT_NEAR(c[0].distance, 0.1, kTol);
    EXPECT_LT(c[0].element, nf);  // a facet id
    const int bottom = c[0].element;
    // Over the bottom face, near (but not on) the diagonal, in each triangle: same single facet.
    for (const Vec3& p : {Vec3{0.3, 0.6, 0.1}, Vec3{0.6, 0.3, 0.1}, Vec3{0.5, 0.52, 0.05}}) {
        c = query(m, p, 0.2);
        ASSERT_EQ(c.size(), 1u) << p.x << " " << p.y;
        EXPECT_EQ(c[0].element, bottom);
        EXPECT_NEAR(c[0].distance, p.z, kTol);
    }
    // Inside near the edge y = 0, z = 0: the sphere touches two faces (concave edge) -> 2 contacts.
    c = query(m, {0.5, 0.1, 0.1}, 0.2);
    ASSERT_EQ(c.size(), 2u);
    for (const auto& k : c) {
        EXPECT_NEAR(k.distance, 0.1, kTol);
        EXPECT_LT(k.element, nf);
    }
    EXPECT_NE(c[0].element, c[1].element);
    // Inside near the corner: three faces.
    EXPECT_EQ(query(m, {0.1, 0.1, 0.1}, 0.2).size(), 3u);
    EXPECT_EQ(query(m, {0.9, 0.85, 0.95}, 0.2).size(), 3u);
    // Outside over the top face: one contact.
    c = query(m, {0.3, 0.6, 1.1}, 0.2);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].distance, 0.1, kTol);
    // Outside near the convex edge y = 0, z = 0 (shared by two triangles of different faces): ONE
    // contact at the edge point (0.5, 0, 0), distance sqrt(0.1^2 + 0.1^2), element = an edge id.
    c = query(m, {0.5, -0.1, -0.1}, 0.2);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(0.5, 0, 0), kTol);
    EXPECT_NEAR(c[0].distance, std::sqrt(0.02), kTol);
    EXPECT_VEC_NEAR(c[0].normal, Vec3(0, -1, -1) / std::sqrt(2.0), kTol);
    EXPECT_GE(c[0].element, nf);
    EXPECT_LT(c[0].element, nf + ne);
    // Outside near a vertex shared by 3..6 triangles: ONE contact at the vertex.
    for (const Vec3& p : {Vec3{-0.1, -0.1, -0.1}, Vec3{1.1, 1.1, 1.1}, Vec3{1.05, -0.1, 1.08}}) {
        c = query(m, p, 0.3);
        ASSERT_EQ(c.size(), 1u);
        EXPECT_GE(c[0].element, nf + ne);
        check_invariants(c, p, 0.3);
    }
}

TEST(TriangleMesh, CubeMatchesBoxEverywhere) {
    // The Box rule and the mesh dedupe rule agree on a cube: compare at random points inside and
    // around it (cutoff 0.3 < half the edge so the far side is never reached).
    const std::vector<Triangle> tris = unit_cube();
    const TriangleMesh m(tris);
    const Box b({0, 0, 0}, {1, 1, 1});
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-0.25, 1.25);
    int compared = 0;
    for (int i = 0; i < 4000; ++i) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        auto cm = query(m, p, 0.3), cb = query(b, p, 0.3);
        ASSERT_EQ(cm.size(), cb.size()) << p.x << " " << p.y << " " << p.z;
        auto by_d = [](const SurfaceContact& x, const SurfaceContact& y) { return x.distance < y.distance; };
        std::sort(cm.begin(), cm.end(), by_d);
        std::sort(cb.begin(), cb.end(), by_d);
        for (std::size_t k = 0; k < cm.size(); ++k) {
            EXPECT_NEAR(cm[k].distance, cb[k].distance, 1e-12);
            EXPECT_VEC_NEAR(cm[k].normal, cb[k].normal, 1e-9);
        }
        check_invariants(cm, p, 0.3);
        compared += static_cast<int>(cm.size());
    }
    EXPECT_GT(compared, 1000);
}

TEST(TriangleMesh, OpenSquareRimsAndFlatGrid) {
    // A 10 x 10 grid of unit squares in z = 0 (200 triangles): one facet; interior edges and
    // vertices are flat, so every contact above the interior is element 0 and unique.
    std::vector<Triangle> tris;
    const int n = 10;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const Vec3 a{double(i), double(j), 0}, b{double(i + 1), double(j), 0}, c{double(i + 1), double(j + 1), 0},
                d{double(i), double(j + 1), 0};
            tris.push_back({a, b, c});
            tris.push_back({a, c, d});
        }
    const TriangleMesh m(tris, 0.1, {1, 2, 3});  // 1 m x 1 m at (1..2, 2..3, 3)
    EXPECT_EQ(m.num_facets(), 1u);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 500; ++k) {
        const Vec3 p{1 + u(rng), 2 + u(rng), 3 + (u(rng) - 0.5) * 0.2};
        auto c = query(m, p, 0.15);
        ASSERT_EQ(c.size(), 1u) << k;
        EXPECT_EQ(c[0].element, 0);
        EXPECT_NEAR(c[0].distance, std::fabs(p.z - 3), 1e-12);
        EXPECT_NEAR(c[0].point.x, p.x, 1e-12);
    }
    // Exactly above interior grid vertices and edges: still one contact.
    for (const Vec3& p : {Vec3{1.5, 2.5, 3.05}, Vec3{1.3, 2.45, 3.05}, Vec3{1.45, 2.3, 2.95}}) {
        auto c = query(m, p, 0.1);
        ASSERT_EQ(c.size(), 1u);
        EXPECT_EQ(c[0].element, 0);
        EXPECT_NEAR(c[0].distance, 0.05, 1e-12);
    }
    // Beyond the boundary edge x = 2 at (2.03, 2.55, 3.04): closest is the rim point (2, 2.55, 3),
    // distance 0.05 (3-4-5); the edge is a boundary (not flat) so it has its own element.
    auto c = query(m, {2.03, 2.55, 3.04}, 0.1);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(2, 2.55, 3), 1e-12);
    EXPECT_NEAR(c[0].distance, 0.05, 1e-12);
    EXPECT_GE(c[0].element, 1);
    // Beyond the corner (1, 2, 3).
    c = query(m, {0.97, 1.96, 3.0}, 0.1);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, Vec3(1, 2, 3), 1e-12);
    EXPECT_NEAR(c[0].distance, 0.05, 1e-12);
    // Far away: nothing (outside the grid).
    EXPECT_TRUE(query(m, {5, 5, 5}, 0.1).empty());
}

/// Triangulated unit sphere (latitude-longitude), many triangles.
std::vector<Triangle> uv_sphere(int nlat, int nlon) {
    auto pt = [&](int i, int j) {
        const double th = std::numbers::pi * i / nlat, ph = 2 * std::numbers::pi * (j % nlon) / nlon;
        if (i == 0) return Vec3{0, 0, 1};
        if (i == nlat) return Vec3{0, 0, -1};
        return Vec3{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
    };
    std::vector<Triangle> t;
    for (int i = 0; i < nlat; ++i)
        for (int j = 0; j < nlon; ++j) {
            if (i > 0) t.push_back({pt(i, j), pt(i + 1, j), pt(i, j + 1)});
            if (i < nlat - 1) t.push_back({pt(i, j + 1), pt(i + 1, j), pt(i + 1, j + 1)});
        }
    return t;
}

TEST(TriangleMesh, ConvexSphereGridVsBruteForce) {
    const std::vector<Triangle> tris = uv_sphere(40, 80);  // 6240 triangles
    const TriangleMesh m(tris);
    EXPECT_EQ(m.num_dropped(), 0u);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.8, 1.2);
    for (int k = 0; k < 600; ++k) {
        const Vec3 p = normalized(Vec3{g(rng), g(rng), g(rng)}) * u(rng);
        const double cutoff = 0.3;
        auto c = query(m, p, cutoff);
        const double ref = brute_distance(tris, p);
        if (ref >= cutoff) continue;
        ASSERT_FALSE(c.empty());
        double best = 1e300;
        for (const auto& s : c) best = std::min(best, s.distance);
        EXPECT_NEAR(best, ref, 1e-12);
        check_invariants(c, p, cutoff);
        // Outside a convex mesh (and closer than its thickness) there is exactly one contact.
        if (norm(p) > 1.0 + 1e-9) {
            EXPECT_EQ(c.size(), 1u) << k;
        }
        for (std::size_t i = 0; i < c.size(); ++i)
            for (std::size_t j = i + 1; j < c.size(); ++j) EXPECT_NE(c[i].element, c[j].element);
    }
}

TEST(TriangleMesh, Validation) {
    EXPECT_THROW(TriangleMesh(std::vector<Triangle>{}), std::invalid_argument);
    EXPECT_THROW(TriangleMesh(unit_cube(), 0.0), std::invalid_argument);
    EXPECT_THROW(TriangleMesh(unit_cube(), -1.0), std::invalid_argument);
    EXPECT_THROW(TriangleMesh(std::vector<Triangle>{{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}}), std::invalid_argument);
    auto tris = unit_cube();
    tris.push_back({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}});  // degenerate: dropped
    const TriangleMesh m(tris);
    EXPECT_EQ(m.num_triangles(), 12u);
    EXPECT_EQ(m.num_dropped(), 1u);
    tris.push_back({{0, 0, 0}, {NAN, 0, 0}, {1, 0, 0}});
    EXPECT_THROW(TriangleMesh{tris}, std::invalid_argument);
}

// --- Motion ----------------------------------------------------------------------------------------

TEST(Motion, VelocityAt) {
    Disk d({1, 0, 0}, {0, 0, 1}, 0.5);
    d.set_velocity({0, 0, 0.5});
    d.set_angular_velocity({0, 0, 2}, {1, 0, 0});
    // v + w x (p - c) = (0,0,0.5) + (0,0,2) x (0,1,0) = (0,0,0.5) + (-2,0,0).
    EXPECT_VEC_NEAR(d.velocity_at({1, 1, 0}), Vec3(-2, 0, 0.5), kTol);
    // On the rotation axis only the translation remains.
    EXPECT_VEC_NEAR(d.velocity_at({1, 0, 7}), Vec3(0, 0, 0.5), kTol);
}

/// Rodrigues rotation of v by angle about unit axis k.
Vec3 rodrigues(const Vec3& v, const Vec3& k, double angle) {
    return v * std::cos(angle) + cross(k, v) * std::sin(angle) + k * (dot(k, v) * (1 - std::cos(angle)));
}

TEST(Motion, RotatingTranslatingDiskMatchesExact) {
    // Disk centred at (1,0,0) with normal +x, rotating at |w| = 2 rad/s about the axis (1,1,1)/sqrt3
    // through the origin, while translating at v = (0, 0, 0.1) (the rotation centre moves with it).
    // Exact pose after time T = N dt: centre = R(2T) (1,0,0) + v T; normal = R(2T) (1,0,0).
    Disk d({1, 0, 0}, {1, 0, 0}, 0.25);
    const Vec3 k = normalized(Vec3{1, 1, 1});
    d.set_angular_velocity(2.0 * k, {0, 0, 0});
    d.set_velocity({0, 0, 0.1});
    const int n = 1000;
    const double dt = 1e-3;
    for (int i = 0; i < n; ++i) d.advance(dt);
    const double T = n * dt;
    const Vec3 c_exact = rodrigues({1, 0, 0}, k, 2.0 * T) + Vec3{0, 0, 0.1 * T};
    const Vec3 n_exact = rodrigues({1, 0, 0}, k, 2.0 * T);
    EXPECT_VEC_NEAR(d.centre(), c_exact, 1e-12);
    EXPECT_VEC_NEAR(d.normal(), n_exact, 1e-12);
    EXPECT_VEC_NEAR(d.displacement(), c_exact - Vec3(1, 0, 0), 1e-12);
    EXPECT_VEC_NEAR(d.rotation_centre(), Vec3(0, 0, 0.1 * T), 1e-12);
    // Contacts are evaluated in the moved pose: a centre 0.1 along the normal from the disk centre.
    auto c = query(d, c_exact + 0.1 * n_exact, 0.2);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, c_exact, 1e-12);
    EXPECT_VEC_NEAR(c[0].normal, n_exact, 1e-12);
    EXPECT_NEAR(c[0].distance, 0.1, 1e-12);
    // And the rim is at the moved place too: a point in the disk plane at 0.35 from the centre.
    const Vec3 inplane = normalized(cross(n_exact, {0, 0, 1}));
    c = query(d, c_exact + 0.35 * inplane, 0.2);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_VEC_NEAR(c[0].point, c_exact + 0.25 * inplane, 1e-12);
}

TEST(Motion, SpinAboutOwnAxisOffCentre) {
    // Disk in the xy plane at (1,0,0), rotating about z through the origin: the centre goes around
    // the unit circle; after a quarter turn it is at (0,1,0).
    Disk d({1, 0, 0}, {0, 0, 1}, 0.25);
    d.set_angular_velocity({0, 0, std::numbers::pi / 2}, {0, 0, 0});
    for (int i = 0; i < 100; ++i) d.advance(0.01);
    EXPECT_VEC_NEAR(d.centre(), Vec3(0, 1, 0), 1e-13);
    EXPECT_VEC_NEAR(d.normal(), Vec3(0, 0, 1), 1e-15);
}

TEST(Motion, RotatedBoxAndMesh) {
    // Rotate a box and the equivalent cube mesh by 90 deg about z around (0.5, 0.5, 0.5), then
    // translate by (2, 0, 0): a point 0.1 inside the moved -x face must see distance 0.1.
    Box b({0, 0, 0}, {1, 1, 1});
    TriangleMesh m(unit_cube());
    for (Geometry* g : {static_cast<Geometry*>(&b), static_cast<Geometry*>(&m)}) {
        g->set_angular_velocity({0, 0, std::numbers::pi / 2}, {0.5, 0.5, 0.5});
        g->advance(1.0);
        g->set_angular_velocity({0, 0, 0}, {0, 0, 0});
        g->set_velocity({2, 0, 0});
        g->advance(1.0);
        auto c = query(*g, {2.1, 0.5, 0.5}, 0.2);
        ASSERT_EQ(c.size(), 1u) << g->name();
        EXPECT_NEAR(c[0].distance, 0.1, 1e-12);
        EXPECT_VEC_NEAR(c[0].normal, Vec3(1, 0, 0), 1e-12);
        EXPECT_VEC_NEAR(g->position(), Vec3(2.5, 0.5, 0.5), 1e-12);
        Vec3 lo, hi;
        g->bounding_box(lo, hi);
        EXPECT_VEC_NEAR(lo, Vec3(2, 0, 0), 1e-12);
        EXPECT_VEC_NEAR(hi, Vec3(3, 1, 1), 1e-12);
    }
}

TEST(Motion, LoadsAndTorque) {
    Disk d({1, 2, 3}, {0, 0, 1}, 1.0);
    d.add_load({0, 0, 1}, {2, 2, 3});  // lever (1,0,0) x (0,0,1) = (0,-1,0)
    d.add_wrench({1, 0, 0}, {0, 0, 5});
    EXPECT_VEC_NEAR(d.force(), Vec3(1, 0, 1), 0.0);
    EXPECT_VEC_NEAR(d.torque(), Vec3(0, -1, 5), 0.0);
    d.reset_load();
    EXPECT_VEC_NEAR(d.force(), Vec3(0, 0, 0), 0.0);
}

TEST(Motion, CheckpointRestartIsBitwise) {
    auto make = [] {
        auto c = std::make_unique<Cylinder>(Vec3{0.1, 0.2, 0.3}, Vec3{0.2, 0.1, 1}, 0.5, 1.0);
        c->set_velocity({0.01, -0.02, 0.03});
        c->set_angular_velocity({0.3, 0.7, -1.1}, {0.1, 0.0, 0.2});
        return c;
    };
    auto a = make();
    for (int i = 0; i < 137; ++i) a->advance(1e-3);
    a->add_load({1, 2, 3}, {0, 0, 1});
    const std::vector<double> s = a->save_state();
    ASSERT_EQ(s.size(), Geometry::kStateSize);
    auto b = std::make_unique<Cylinder>(Vec3{0.1, 0.2, 0.3}, Vec3{0.2, 0.1, 1}, 0.5, 1.0);  // fresh, at rest
    b->restore_state(s);
    EXPECT_EQ(b->save_state(), s);
    for (int i = 0; i < 500; ++i) {
        a->advance(1e-3);
        b->advance(1e-3);
    }
    EXPECT_EQ(a->save_state(), b->save_state());
    const Vec3 p{0.4, 0.1, 0.9};
    auto ca = query(*a, p, 1.0), cb = query(*b, p, 1.0);
    ASSERT_EQ(ca.size(), 1u);
    ASSERT_EQ(cb.size(), 1u);
    EXPECT_EQ(ca[0].point, cb[0].point);
    EXPECT_EQ(ca[0].normal, cb[0].normal);
    EXPECT_EQ(ca[0].distance, cb[0].distance);
    EXPECT_THROW(b->restore_state(std::vector<double>(5, 0.0)), std::invalid_argument);
    std::vector<double> bad = s;
    bad[7] = NAN;
    EXPECT_THROW(b->restore_state(bad), std::invalid_argument);
}

// --- Validation -------------------------------------------------------------------------------------

TEST(Validation, BadParametersThrow) {
    EXPECT_THROW(Plane({0, 0, 0}, {0, 0, 0}), std::invalid_argument);
    EXPECT_THROW(Plane({NAN, 0, 0}, {0, 0, 1}), std::invalid_argument);
    EXPECT_THROW(Disk({0, 0, 0}, {0, 0, 1}, 0.0), std::invalid_argument);
    EXPECT_THROW(Disk({0, 0, 0}, {0, 0, 1}, -1.0), std::invalid_argument);
    EXPECT_THROW(Cylinder({0, 0, 0}, {0, 0, 1}, 1.0, 0.0), std::invalid_argument);
    EXPECT_THROW(Cylinder({0, 0, 0}, {0, 0, 1}, NAN, 1.0), std::invalid_argument);
    EXPECT_THROW(TruncatedCone({0, 0, 0}, {0, 0, 1}, 1.0, 1.0, 1.0, 2.0), std::invalid_argument);
    EXPECT_THROW(TruncatedCone({0, 0, 0}, {0, 0, 1}, 0.0, 1.0, 0.0, 0.0), std::invalid_argument);
    EXPECT_THROW(TruncatedCone({0, 0, 0}, {0, 0, 1}, 0.0, 1.0, -0.1, 1.0), std::invalid_argument);
    EXPECT_THROW(Box({0, 0, 0}, {1, 0, 1}), std::invalid_argument);
    EXPECT_THROW(Disk({0, 0, 0}, {0, 0, 1}, 1.0, "lid", -1), std::invalid_argument);
    Disk d({0, 0, 0}, {0, 0, 1}, 1.0, "lid", 2);
    EXPECT_EQ(d.name(), "lid");
    EXPECT_EQ(d.material(), 2);
    EXPECT_THROW(d.set_velocity({INFINITY, 0, 0}), std::invalid_argument);
    EXPECT_THROW(d.advance(NAN), std::invalid_argument);
    try {
        Disk({0, 0, 0}, {0, 0, 1}, -2.0, "lid");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("lid"), std::string::npos) << e.what();
    }
}

// --- STL -----------------------------------------------------------------------------------------------

class StlTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("tabor_test_geometry_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string path(const std::string& n) const { return (dir_ / n).string(); }
    void write_text(const std::string& p, const std::string& s) const { std::ofstream(p, std::ios::binary) << s; }
    fs::path dir_;
};

void expect_same_triangles(const std::vector<Triangle>& a, const std::vector<Triangle>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].a, b[i].a);
        EXPECT_EQ(a[i].b, b[i].b);
        EXPECT_EQ(a[i].c, b[i].c);
    }
}

TEST_F(StlTest, AsciiAndBinaryRoundTrip) {
    const auto cube = unit_cube();
    write_stl_ascii(path("cube_ascii.stl"), cube, "cube");
    write_stl_binary(path("cube_bin.stl"), cube);
    EXPECT_EQ(fs::file_size(path("cube_bin.stl")), 84u + 50u * 12u);
    expect_same_triangles(read_stl(path("cube_ascii.stl")), cube);
    expect_same_triangles(read_stl(path("cube_bin.stl")), cube);
    // ASCII keeps full double precision.
    const std::vector<Triangle> odd{{{0.1, 1.0 / 3.0, 2e-7}, {1, 0, 0}, {0, 1, 0}}};
    write_stl_ascii(path("odd.stl"), odd);
    expect_same_triangles(read_stl(path("odd.stl")), odd);

    // A mesh from the STL, scaled 2x and shifted: a sphere inside touching one face -> 1 contact;
    // touching an inner edge -> one per face touched (2); outside near an edge -> 1.
    for (const char* f : {"cube_ascii.stl", "cube_bin.stl"}) {
        const TriangleMesh m = TriangleMesh::from_stl(path(f), 2.0, {1, 0, 0}, "cube");  // [1,3]x[0,2]x[0,2]
        EXPECT_EQ(m.num_triangles(), 12u);
        auto c = query(m, {2.0, 1.0, 0.15}, 0.2);
        ASSERT_EQ(c.size(), 1u);
        EXPECT_NEAR(c[0].distance, 0.15, kTol);
        EXPECT_EQ(query(m, {2.0, 0.1, 0.15}, 0.2).size(), 2u);
        EXPECT_EQ(query(m, {2.0, -0.1, -0.1}, 0.2).size(), 1u);
    }
}

TEST_F(StlTest, BinaryWhoseHeaderStartsWithSolid) {
    write_stl_binary(path("b.stl"), unit_cube());
    std::fstream f(path("b.stl"), std::ios::in | std::ios::out | std::ios::binary);
    f.write("solid trap", 10);
    f.close();
    expect_same_triangles(read_stl(path("b.stl")), unit_cube());
}

TEST_F(StlTest, AsciiLenientFormatting) {
    // Upper-case keywords, CRLF line ends, '+' signs, exponent notation, a name on endsolid and two
    // solids in one file are all accepted.
    write_text(path("x.stl"),
               "SOLID part one\r\n facet normal 0 0 1\r\n  outer loop\r\n   VERTEX 0 0 0\r\n"
               "   vertex +1e0 0 0\r\n   vertex 0 1.0E+00 0\r\n  endloop\r\n endfacet\r\nendsolid part one\r\n"
               "solid b\nfacet normal 0 0 0 outer loop vertex 0 0 1 vertex 1 0 1 vertex 0 1 1 endloop endfacet\n"
               "endsolid\n");
    const auto t = read_stl(path("x.stl"));
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0].b, Vec3(1, 0, 0));
    EXPECT_EQ(t[1].c, Vec3(0, 1, 1));
}

/// Expect read_stl(p) to throw std::runtime_error whose message contains every fragment.
void expect_stl_error(const std::string& p, const std::vector<std::string>& fragments) {
    try {
        read_stl(p);
        ADD_FAILURE() << "no error for " << p;
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(p), std::string::npos) << m;
        for (const auto& f : fragments) EXPECT_NE(m.find(f), std::string::npos) << "'" << f << "' not in: " << m;
    }
}

TEST_F(StlTest, MalformedInputNamesFileAndLocation) {
    const std::string good_head = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
    write_text(path("typo.stl"), good_head + "vertx 0 1 0\nendloop\nendfacet\nendsolid s\n");
    expect_stl_error(path("typo.stl"), {"line 6", "vertx", "'vertex'"});
    write_text(path("num.stl"), good_head + "vertex 0 abc 0\nendloop\nendfacet\nendsolid s\n");
    expect_stl_error(path("num.stl"), {"line 6", "abc"});
    write_text(path("nan.stl"), good_head + "vertex 0 nan 0\nendloop\nendfacet\nendsolid s\n");
    expect_stl_error(path("nan.stl"), {"line 6", "non-finite"});
    write_text(path("quad.stl"), good_head + "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid s\n");
    expect_stl_error(path("quad.stl"), {"line 7", "more than 3"});
    write_text(path("trunc.stl"), good_head);
    expect_stl_error(path("trunc.stl"), {"end of file"});
    write_text(path("noend.stl"), good_head + "vertex 0 1 0\nendloop\nendfacet\n");
    expect_stl_error(path("noend.stl"), {"endsolid"});
    // The second facet is broken: the message names its line and triangle index 1.
    write_text(path("second.stl"), good_head +
                                       "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\n"
                                       "vertex 0 0 0\nendloop\nendfacet\nendsolid s\n");
    expect_stl_error(path("second.stl"), {"line 12", "triangle 1", "'vertex'"});
    write_text(path("empty.stl"), "");
    expect_stl_error(path("empty.stl"), {"too short"});
    write_text(path("nothing.stl"), "solid s\nendsolid s\n");
    expect_stl_error(path("nothing.stl"), {"no triangles"});
    write_text(path("junk.stl"), "hello");
    expect_stl_error(path("junk.stl"), {"not an STL"});
    expect_stl_error(path("missing.stl"), {"cannot open"});
    // Binary, truncated in the middle of triangle 7.
    write_stl_binary(path("cut.stl"), unit_cube());
    fs::resize_file(path("cut.stl"), 84 + 50 * 7 + 20);
    expect_stl_error(path("cut.stl"), {"declares 12 triangles", "triangle 7"});
    // Binary with a NaN coordinate in triangle 3.
    write_stl_binary(path("nanb.stl"), unit_cube());
    {
        std::fstream f(path("nanb.stl"), std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(84 + 50 * 3 + 12 + 4);
        const float nan = NAN;
        f.write(reinterpret_cast<const char*>(&nan), 4);
    }
    expect_stl_error(path("nanb.stl"), {"triangle 3"});
    // from_stl passes read errors through.
    EXPECT_THROW(TriangleMesh::from_stl(path("typo.stl")), std::runtime_error);
}

}  // namespace
