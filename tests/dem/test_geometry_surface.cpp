// Triangulated wall surfaces (ParaView output): vertices lie on the exact shapes, in the current pose.
#include <gtest/gtest.h>

#include <cmath>

#include "tabor/dem/geometry.hpp"

using namespace tabor;
using namespace tabor::dem;

namespace {
/// Every vertex of the triangulation lies on the exact surface: its own closest-point query finds
/// it at distance ~0.
void expect_vertices_on_surface(const Geometry& g, const std::vector<Triangle>& tris, double tol) {
    std::vector<SurfaceContact> sc;
    for (const Triangle& t : tris)
        for (const Vec3& p : {t.a, t.b, t.c}) {
            sc.clear();
            g.contacts(p, tol, sc);
            EXPECT_FALSE(sc.empty()) << g.name() << ": vertex (" << p.x << ", " << p.y << ", " << p.z << ") is off the surface";
        }
}
}  // namespace

TEST(GeometrySurface, VerticesOnTheExactShapes) {
    Box box({0, 0, 0}, {1, 2, 3}, "box");
    const auto bt = box.surface_triangles(32, 0);
    EXPECT_EQ(bt.size(), 12u);
    expect_vertices_on_surface(box, bt, 1e-12);

    Cylinder cyl({0, 0, 0}, {0, 0, 1}, 0.5, 2.0, "cyl");
    const auto ct = cyl.surface_triangles(32, 0);
    EXPECT_EQ(ct.size(), 64u);
    expect_vertices_on_surface(cyl, ct, 1e-12);

    TruncatedCone cone({0, 0, 0}, {0, 0, 1}, 0.0, 1e-3, 100e-6, 400e-6, "hopper");
    expect_vertices_on_surface(cone, cone.surface_triangles(48, 0), 1e-15);

    HalfCylinder half({0, 0, 0}, {0, 0, 1}, 0.25e-3, 1.5e-3, {1, 0, 0}, "half");
    const auto ht = half.surface_triangles(48, 0);
    expect_vertices_on_surface(half, ht, 1e-15);
    for (const Triangle& t : ht) EXPECT_GE(t.a.x, -1e-18);  // only the +x half

    Disk lid({0, 0, 1}, {0, 0, -1}, 0.25, "lid");
    expect_vertices_on_surface(lid, lid.surface_triangles(32, 0), 1e-12);

    Plane floor({0, 0, 0}, {0, 0, 1}, "floor");
    const auto pt = floor.surface_triangles(0, 2.0);
    EXPECT_EQ(pt.size(), 2u);
    expect_vertices_on_surface(floor, pt, 1e-12);
}

TEST(GeometrySurface, FollowsTheMotion) {
    Disk lid({0, 0, 1}, {0, 0, -1}, 0.25, "lid");
    lid.set_velocity({0, 0, -0.5});
    for (int k = 0; k < 10; ++k) lid.advance(0.1);
    for (const Triangle& t : lid.surface_triangles(16, 0))
        for (const Vec3& p : {t.a, t.b, t.c}) EXPECT_NEAR(p.z, 0.5, 1e-12);
}
