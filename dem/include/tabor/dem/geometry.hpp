// Tabor DEM — wall geometries: rigid surfaces that spheres touch (planes, disks, cylinders,
// split moulds, hoppers, boxes, triangle meshes), with prescribed rigid motion.
//
// Conventions (SI units throughout):
//  * Every shape is stored in a *local frame* that coincides with the world frame at creation.
//    The rigid pose maps local to world: x_world = R * x_local + t, with R = I, t = 0 at creation.
//    Queries transform the sphere centre into the local frame, so after `advance` every contact
//    is evaluated in the moved pose.
//  * All surfaces are two-sided thin shells: a sphere on either side touches, and the contact
//    normal always points from the closest surface point towards the sphere centre.
//  * Finite shells include their boundary rims: the closest point is on the finite surface
//    (a sphere beyond the edge of a disk touches the rim circle, not the infinite plane).
//  * `contacts` is const and has no shared mutable state: safe to call concurrently.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "tabor/core/vec3.hpp"

namespace tabor::dem {

/// One point of a surface near a sphere centre.
struct SurfaceContact {
    Vec3 point;       ///< closest point on the surface (world frame)
    Vec3 normal;      ///< unit vector from `point` towards the sphere centre
    double distance;  ///< |centre - point| (>= 0)
    int element;      ///< facet/triangle/feature id (0 for single-surface shapes); stable history key
};

/// A triangle given by its three vertices (used by TriangleMesh and the STL reader/writers).
struct Triangle {
    Vec3 a, b, c;
};

/// Base class: rigid motion state, load accumulators and checkpoint state of a wall.
///
/// Motion model: translation velocity v and angular velocity w about a rotation centre c, all
/// prescribed (constant between calls to the setters). The rotation centre is a point attached to
/// the body: it moves with the translation (c += v dt each step). The velocity of the material
/// point at world position p is v + w x (p - c). `advance(dt)` applies the exact rigid motion for
/// constant v, w over dt (rotation by |w| dt about the axis through c, then translation v dt).
/// Orientation is stored as a unit quaternion; the rotation matrix is always derived from it.
class Geometry {
public:
    /// Number of doubles in `save_state()`:
    /// quaternion(4) translation(3) velocity(3) angular velocity(3) rotation centre(3)
    /// force(3) torque(3).
    static constexpr std::size_t kStateSize = 22;

    virtual ~Geometry() = default;

    /// Append to `out` every surface contact whose distance < `cutoff` (centre-to-surface; the
    /// caller passes radius + interaction range). cutoff <= 0 gives nothing.
    virtual void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const = 0;
    /// Axis-aligned bounding box of the surface (world frame, current pose). Unbounded directions
    /// (Plane) are reported as -/+infinity: callers that bin geometries into a grid must clamp.
    virtual void bounding_box(Vec3& lo, Vec3& hi) const = 0;
    /// The surface as triangles in the world frame, current pose, for ParaView output. Curved
    /// surfaces use `segments` facets around the circumference; an infinite plane is drawn as a
    /// square of side `extent_m` centred on its reference point.
    virtual std::vector<Triangle> surface_triangles(int segments, double extent_m) const = 0;

    // --- motion ---------------------------------------------------------------------------------
    /// Velocity of the surface material point at world position p: v + w x (p - c).
    Vec3 velocity_at(const Vec3& p) const;
    /// Advance the rigid motion by dt (exact for constant v, w). dt must be finite.
    void advance(double dt);
    void set_velocity(const Vec3& v);
    /// w in rad/s (world frame); centre_of_rotation in world coordinates at the time of the call.
    void set_angular_velocity(const Vec3& w, const Vec3& centre_of_rotation);
    const Vec3& velocity() const { return velocity_; }
    const Vec3& angular_velocity() const { return omega_; }
    const Vec3& rotation_centre() const { return rot_centre_; }

    // --- pose -----------------------------------------------------------------------------------
    /// Current world position of the reference point (each shape documents its reference point).
    Vec3 position() const { return world_point(reference_local_); }
    /// Displacement of the reference point since creation.
    Vec3 displacement() const { return position() - reference_local_; }
    /// Orientation as unit quaternion (w, x, y, z) and as row-major rotation matrix (local->world).
    const std::array<double, 4>& orientation() const { return quat_; }
    const std::array<double, 9>& rotation_matrix() const { return rot_; }
    const Vec3& translation() const { return trans_; }
    Vec3 world_point(const Vec3& local) const;  ///< R * local + t
    Vec3 local_point(const Vec3& world) const;  ///< R^T * (world - t)
    Vec3 world_direction(const Vec3& local) const;
    Vec3 local_direction(const Vec3& world) const;

    // --- identity -------------------------------------------------------------------------------
    const std::string& name() const { return name_; }
    void set_name(std::string name) { name_ = std::move(name); }
    /// Index into the simulation's material table.
    int material() const { return material_; }
    void set_material(int material);  ///< throws std::invalid_argument if material < 0

    // --- loads exerted BY particles ON this geometry (caller resets each step and adds) ---------
    void reset_load() { force_ = {}; torque_ = {}; }
    /// Add force f applied at world point p: torque += (p - position()) x f.
    void add_load(const Vec3& f, const Vec3& p);
    /// Add a force and a torque already taken about the reference point.
    void add_wrench(const Vec3& f, const Vec3& torque_about_reference);
    const Vec3& force() const { return force_; }
    const Vec3& torque() const { return torque_; }  ///< about the current reference point

    // --- checkpoint -----------------------------------------------------------------------------
    /// Full mutable state (pose, velocities, rotation centre, loads) as kStateSize doubles.
    std::vector<double> save_state() const;
    /// Inverse of save_state: restores bitwise. Throws std::invalid_argument on wrong size or
    /// non-finite values.
    void restore_state(const std::vector<double>& state);

protected:
    /// `reference_point` is in world coordinates at creation (= local coordinates).
    Geometry(std::string name, int material, const Vec3& reference_point);
    Geometry(const Geometry&) = default;
    Geometry(Geometry&&) noexcept = default;
    Geometry& operator=(const Geometry&) = default;
    Geometry& operator=(Geometry&&) noexcept = default;

    /// Append a contact computed in the local frame, transformed to the world frame.
    void emit(std::vector<SurfaceContact>& out, const Vec3& local_point, const Vec3& local_normal,
              double distance, int element) const;
    /// World bounding box of a local axis-aligned box (exact when unrotated, conservative else).
    void world_box_of_local_box(const Vec3& llo, const Vec3& lhi, Vec3& lo, Vec3& hi) const;

private:
    void update_matrix();

    std::string name_;
    int material_ = 0;
    Vec3 reference_local_;
    std::array<double, 4> quat_{1.0, 0.0, 0.0, 0.0};
    std::array<double, 9> rot_{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    Vec3 trans_;
    Vec3 velocity_;
    Vec3 omega_;
    Vec3 rot_centre_;
    Vec3 force_;
    Vec3 torque_;
};

/// Infinite plane through `point_m` with normal `normal` (normalised; need not be unit), two-sided.
/// Reference point: `point_m`. element = 0. On the plane itself the normal is +normal.
class Plane final : public Geometry {
public:
    Plane(const Vec3& point_m, const Vec3& normal, std::string name = "plane", int material = 0);
    void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const override;
    void bounding_box(Vec3& lo, Vec3& hi) const override;
    std::vector<Triangle> surface_triangles(int segments, double extent_m) const override;
    Vec3 normal() const { return world_direction(normal_); }  ///< current world normal

private:
    Vec3 point_, normal_;
};

/// Flat disk (a lid): centre, normal, radius. Two-sided, rim included. Reference point: centre.
/// element = 0 (face and rim alike, so history survives sliding over the rim).
class Disk final : public Geometry {
public:
    Disk(const Vec3& centre_m, const Vec3& normal, double radius_m, std::string name = "disk",
         int material = 0);
    void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const override;
    void bounding_box(Vec3& lo, Vec3& hi) const override;
    std::vector<Triangle> surface_triangles(int segments, double extent_m) const override;
    Vec3 centre() const { return position(); }
    Vec3 normal() const { return world_direction(normal_); }
    double radius() const { return radius_; }

private:
    Vec3 centre_, normal_;
    double radius_;
};

/// Surface of revolution whose meridian is the segment from (r0, z0) to (r1, z1), where z is
/// measured along the unit axis from `axis_point_m` and r from the axis. Open at both ends, rims
/// included, two-sided. Reference point: `axis_point_m`. element = 0 for all of it.
/// This is the common implementation of Cylinder and TruncatedCone.
class RevolvedShell : public Geometry {
public:
    void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const override;
    void bounding_box(Vec3& lo, Vec3& hi) const override;
    std::vector<Triangle> surface_triangles(int segments, double extent_m) const override;
    Vec3 axis() const { return world_direction(axis_); }
    Vec3 axis_point() const { return position(); }
    double z0() const { return z0_; }
    double z1() const { return z1_; }
    double r0() const { return r0_; }
    double r1() const { return r1_; }

protected:
    RevolvedShell(const Vec3& axis_point_m, const Vec3& axis, double z0_m, double z1_m, double r0_m,
                  double r1_m, std::string name, int material, const char* what);
    /// Closest point in the local frame; returns false if distance >= cutoff. `radial` is the unit
    /// radial direction used (a fixed perpendicular on the axis).
    bool closest_local(const Vec3& xl, double cutoff, Vec3& point, Vec3& normal, double& dist,
                       Vec3& radial) const;

    Vec3 apex_, axis_, perp_;  // local axis point, unit axis, a fixed unit perpendicular
    double z0_, z1_, r0_, r1_;
};

/// Open cylinder shell: bottom rim centred at `axis_point_m`, extending `height_m` along `axis`.
class Cylinder final : public RevolvedShell {
public:
    Cylinder(const Vec3& axis_point_m, const Vec3& axis, double radius_m, double height_m,
             std::string name = "cylinder", int material = 0);
    double radius() const { return r0_; }
    double height() const { return z1_ - z0_; }
};

/// Open truncated cone (a hopper): radius r0 at axial coordinate z0, r1 at z1 (z measured along
/// `axis` from `axis_point_m`, z1 > z0). One radius may be zero (a closed apex).
class TruncatedCone final : public RevolvedShell {
public:
    TruncatedCone(const Vec3& axis_point_m, const Vec3& axis, double z0_m, double z1_m,
                  double radius0_m, double radius1_m, std::string name = "cone", int material = 0);
};

/// Half of an open cylinder shell (one half of a split mould): the part of the Cylinder
/// (axis_point_m, axis, radius_m, height_m) on the side dot(x - axis_point, outward) >= 0.
/// `outward` is made perpendicular to the axis (its axial component is removed; it must not be
/// parallel to the axis). Rims include the two straight seam edges. Two halves with opposite
/// `outward` form a closed mould; move them apart with set_velocity(+/- speed * outward).
/// Reference point: axis_point_m. element = 0.
class HalfCylinder final : public Geometry {
public:
    HalfCylinder(const Vec3& axis_point_m, const Vec3& axis, double radius_m, double height_m,
                 const Vec3& outward, std::string name = "half_cylinder", int material = 0);
    void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const override;
    void bounding_box(Vec3& lo, Vec3& hi) const override;
    std::vector<Triangle> surface_triangles(int segments, double extent_m) const override;
    Vec3 axis() const { return world_direction(axis_); }
    Vec3 outward() const { return world_direction(out_); }
    double radius() const { return radius_; }
    double height() const { return height_; }

private:
    Vec3 base_, axis_, out_, side_;  // side_ = axis x outward
    double radius_, height_;
};

/// Closed axis-aligned box used as a container: the six faces are finite two-sided rectangles.
/// element = face index: 0 = -x (x = min.x), 1 = +x, 2 = -y, 3 = +y, 4 = -z, 5 = +z.
/// Rule: a centre inside (or on) the box gets one contact per face within cutoff (inner edges and
/// corners: one per touched face, which is right for concave corners). A centre outside gets at
/// most ONE contact: the closest point of the box surface (a convex edge/corner is one feature);
/// its element is the face on the axis along which the centre is furthest outside.
/// Reference point: box centre.
class Box final : public Geometry {
public:
    Box(const Vec3& min_corner_m, const Vec3& max_corner_m, std::string name = "box", int material = 0);
    void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const override;
    void bounding_box(Vec3& lo, Vec3& hi) const override;
    std::vector<Triangle> surface_triangles(int segments, double extent_m) const override;
    const Vec3& local_min() const { return lo_; }
    const Vec3& local_max() const { return hi_; }

private:
    Vec3 lo_, hi_;
};

/// Triangle mesh wall (two-sided), with a uniform grid over the triangles for O(1)-ish queries.
///
/// Vertices are welded by exact coordinate equality (after scale and translation); zero-area
/// triangles are dropped (num_dropped()). Coplanar triangles joined across an edge (normals
/// parallel within ~4.5e-5 rad, lying on opposite sides of the shared edge, orientation ignored)
/// form a *facet*.
///
/// Element ids: [0, num_facets()) facets; then num_facets() + e for edge e; then
/// num_facets() + num_edges() + v for vertex v. An edge interior to a facet (its two triangles are
/// in the same facet) and a vertex all of whose incident edges are interior to one facet are "flat"
/// and use the facet id, so a sphere sliding across a flat region keeps its key.
///
/// Dedupe rule (one contact per touched feature): for every triangle within cutoff the closest
/// point is classified by the Ericson region (face, edge, vertex). A contact on an edge or vertex F
/// is dropped if any triangle incident to F has its closest point elsewhere (that triangle is then
/// strictly closer, so the F contact is dominated by a neighbour; tolerance 1e-12 relative).
/// Remaining contacts with the same element, the same edge/vertex, or the same point (within
/// 1e-9 of the mesh size: rounding ties) are merged, keeping the nearest; the mesh's contacts are
/// appended in order of increasing distance. Consequences: a sphere on a shared edge/vertex of
/// a convex region gets one contact; a sphere over two coplanar triangles gets one; a sphere in a
/// concave corner (inside a closed cube mesh) gets one per face it touches, as with Box.
/// Reference point: centre of the (local) bounding box.
class TriangleMesh final : public Geometry {
public:
    /// Triangles in metres before scaling: vertex' = scale * vertex + translation_m.
    explicit TriangleMesh(const std::vector<Triangle>& triangles, double scale = 1.0,
                          const Vec3& translation_m = {}, std::string name = "mesh", int material = 0);
    /// Read an STL file (ASCII or binary, auto-detected) and build the mesh.
    static TriangleMesh from_stl(const std::string& path, double scale = 1.0,
                                 const Vec3& translation_m = {}, std::string name = "mesh",
                                 int material = 0);

    void contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const override;
    void bounding_box(Vec3& lo, Vec3& hi) const override;
    std::vector<Triangle> surface_triangles(int segments, double extent_m) const override;

    std::size_t num_triangles() const { return tris_.size(); }
    std::size_t num_vertices() const { return verts_.size(); }
    std::size_t num_edges() const { return edges_.size(); }
    std::size_t num_facets() const { return num_facets_; }
    std::size_t num_dropped() const { return dropped_; }
    /// Triangle t in the local frame (world at creation).
    Triangle triangle(std::size_t t) const;
    /// Facet id of triangle t.
    int facet_of(std::size_t t) const { return tri_facet_[t]; }

private:
    struct Tri {
        std::array<int, 3> v;  // vertex ids
        std::array<int, 3> e;  // edge ids: AB, BC, CA
        Vec3 n;                // unit normal (winding as given)
    };
    void build_topology();
    void build_grid();

    std::vector<Vec3> verts_;
    std::vector<Tri> tris_;
    std::vector<std::array<int, 2>> edges_;  // vertex pairs
    std::vector<int> edge_tri_start_, edge_tris_;
    std::vector<int> vert_tri_start_, vert_tris_;
    std::vector<int> tri_facet_, edge_element_, vert_element_;
    std::size_t num_facets_ = 0, dropped_ = 0;
    // uniform grid (local frame), CSR
    Vec3 glo_, ghi_;
    double cell_ = 1.0;
    std::array<int, 3> gn_{1, 1, 1};
    std::vector<int> cell_start_, cell_tris_;
    std::vector<std::array<int, 3>> tri_cell_lo_;  // first grid cell of each triangle's box
};

// --- STL I/O (stl.cpp) --------------------------------------------------------------------------
/// Read an STL file, ASCII or binary (auto-detected: a file whose size is exactly
/// 84 + 50 * (triangle count in bytes 80..83) is binary, even if it starts with "solid"; otherwise
/// a file starting with "solid" is ASCII). Facet normals in the file are ignored.
/// Throws std::runtime_error naming the file and the line (ASCII) or triangle (binary) on
/// malformed input, non-finite coordinates, or a file with no triangles.
std::vector<Triangle> read_stl(const std::string& path);
/// Write ASCII STL (normals from the right-hand winding). Throws std::runtime_error on I/O error.
void write_stl_ascii(const std::string& path, const std::vector<Triangle>& triangles,
                     const std::string& solid_name = "tabor");
/// Write binary little-endian STL (float32 coordinates). Throws std::runtime_error on I/O error.
void write_stl_binary(const std::string& path, const std::vector<Triangle>& triangles);

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection §5.1.5).
/// `region`: 0 = vertex a, 1 = vertex b, 2 = vertex c, 3 = edge ab, 4 = edge bc, 5 = edge ca,
/// 6 = face interior.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& region);

}  // namespace tabor::dem
