// Triangulated surfaces of the wall geometries, for ParaView output only (contacts use the exact
// shapes in geometry.cpp).
#include <cmath>

#include "tabor/dem/geometry.hpp"

namespace tabor::dem {

namespace {
/// Quad (a, b, c, d in order around it) as two triangles.
void quad(std::vector<Triangle>& out, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    out.push_back({a, b, c});
    out.push_back({a, c, d});
}
/// A unit vector perpendicular to n.
Vec3 perpendicular(const Vec3& n) {
    const Vec3 t = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    return normalized(cross(n, t));
}
}  // namespace

std::vector<Triangle> Plane::surface_triangles(int, double extent_m) const {
    const Vec3 n = normal(), u = perpendicular(n), v = cross(n, u);
    const Vec3 c = position();
    const double h = 0.5 * extent_m;
    std::vector<Triangle> out;
    quad(out, c - h * u - h * v, c + h * u - h * v, c + h * u + h * v, c - h * u + h * v);
    return out;
}

std::vector<Triangle> Disk::surface_triangles(int segments, double) const {
    const Vec3 n = normal(), u = perpendicular(n), v = cross(n, u), c = centre();
    std::vector<Triangle> out;
    for (int k = 0; k < segments; ++k) {
        const double a0 = 2 * M_PI * k / segments, a1 = 2 * M_PI * (k + 1) / segments;
        out.push_back({c, c + radius_ * (std::cos(a0) * u + std::sin(a0) * v), c + radius_ * (std::cos(a1) * u + std::sin(a1) * v)});
    }
    return out;
}

std::vector<Triangle> RevolvedShell::surface_triangles(int segments, double) const {
    const Vec3 side = cross(axis_, perp_);
    auto at = [&](double z, double r, double phi) {
        return world_point(apex_ + z * axis_ + r * (std::cos(phi) * perp_ + std::sin(phi) * side));
    };
    std::vector<Triangle> out;
    for (int k = 0; k < segments; ++k) {
        const double p0 = 2 * M_PI * k / segments, p1 = 2 * M_PI * (k + 1) / segments;
        quad(out, at(z0_, r0_, p0), at(z0_, r0_, p1), at(z1_, r1_, p1), at(z1_, r1_, p0));
    }
    return out;
}

std::vector<Triangle> HalfCylinder::surface_triangles(int segments, double) const {
    auto at = [&](double z, double phi) {
        return world_point(base_ + z * axis_ + radius_ * (std::cos(phi) * out_ + std::sin(phi) * side_));
    };
    std::vector<Triangle> out;
    const int n = std::max(2, segments / 2);
    for (int k = 0; k < n; ++k) {
        const double p0 = -0.5 * M_PI + M_PI * k / n, p1 = -0.5 * M_PI + M_PI * (k + 1) / n;
        quad(out, at(0, p0), at(0, p1), at(height_, p1), at(height_, p0));
    }
    return out;
}

std::vector<Triangle> Box::surface_triangles(int, double) const {
    const Vec3 l = lo_, h = hi_;
    auto w = [&](double x, double y, double z) { return world_point({x, y, z}); };
    std::vector<Triangle> out;
    quad(out, w(l.x, l.y, l.z), w(l.x, h.y, l.z), w(l.x, h.y, h.z), w(l.x, l.y, h.z));  // -x
    quad(out, w(h.x, l.y, l.z), w(h.x, l.y, h.z), w(h.x, h.y, h.z), w(h.x, h.y, l.z));  // +x
    quad(out, w(l.x, l.y, l.z), w(l.x, l.y, h.z), w(h.x, l.y, h.z), w(h.x, l.y, l.z));  // -y
    quad(out, w(l.x, h.y, l.z), w(h.x, h.y, l.z), w(h.x, h.y, h.z), w(l.x, h.y, h.z));  // +y
    quad(out, w(l.x, l.y, l.z), w(h.x, l.y, l.z), w(h.x, h.y, l.z), w(l.x, h.y, l.z));  // -z
    quad(out, w(l.x, l.y, h.z), w(l.x, h.y, h.z), w(h.x, h.y, h.z), w(h.x, l.y, h.z));  // +z
    return out;
}

std::vector<Triangle> TriangleMesh::surface_triangles(int, double) const {
    std::vector<Triangle> out;
    out.reserve(tris_.size());
    for (std::size_t t = 0; t < tris_.size(); ++t) {
        const Triangle l = triangle(t);
        out.push_back({world_point(l.a), world_point(l.b), world_point(l.c)});
    }
    return out;
}

}  // namespace tabor::dem
