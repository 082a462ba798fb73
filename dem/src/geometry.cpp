// Tabor DEM — wall geometries: rigid motion and closest-point queries of the analytic shapes
// (plane, disk, shells of revolution, half-cylinder, box). Triangle meshes: triangle_mesh.cpp.
#include "tabor/dem/geometry.hpp"
#include "geometry_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace tabor::dem {

using namespace geometry_checks;

namespace {


/// A fixed unit vector perpendicular to unit vector a.
Vec3 any_perpendicular(const Vec3& a) {
    const Vec3 helper = std::fabs(a.x) <= std::fabs(a.y) && std::fabs(a.x) <= std::fabs(a.z) ? Vec3{1, 0, 0}
                        : (std::fabs(a.y) <= std::fabs(a.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
    return normalized(cross(a, helper));
}

/// Bounding box of a circle (centre c, unit normal n, radius r) merged into lo/hi.
void merge_circle_box(const Vec3& c, const Vec3& n, double r, Vec3& lo, Vec3& hi) {
    for (int k = 0; k < 3; ++k) {
        const double e = r * std::sqrt(std::max(0.0, 1.0 - n[k] * n[k]));
        lo[k] = std::min(lo[k], c[k] - e);
        hi[k] = std::max(hi[k], c[k] + e);
    }
}

void reset_box(Vec3& lo, Vec3& hi) {
    lo = {kInf, kInf, kInf};
    hi = {-kInf, -kInf, -kInf};
}

}  // namespace

// ================================================================================================
// Geometry base
// ================================================================================================

Geometry::Geometry(std::string name, int material, const Vec3& reference_point)
    : name_(std::move(name)), reference_local_(reference_point) {
    if (!is_finite(reference_point)) throw std::invalid_argument("geometry '" + name_ + "': reference point not finite");
    set_material(material);
}

void Geometry::set_material(int material) {
    if (material < 0)
        throw std::invalid_argument("geometry '" + name_ + "': material index must be >= 0, got " +
                                    std::to_string(material));
    material_ = material;
}

void Geometry::set_velocity(const Vec3& v) {
    if (!is_finite(v)) throw std::invalid_argument("geometry '" + name_ + "': velocity must be finite, got " + fmt_vec(v));
    velocity_ = v;
}

void Geometry::set_angular_velocity(const Vec3& w, const Vec3& centre_of_rotation) {
    if (!is_finite(w))
        throw std::invalid_argument("geometry '" + name_ + "': angular velocity must be finite, got " + fmt_vec(w));
    if (!is_finite(centre_of_rotation))
        throw std::invalid_argument("geometry '" + name_ + "': centre of rotation must be finite, got " +
                                    fmt_vec(centre_of_rotation));
    omega_ = w;
    rot_centre_ = centre_of_rotation;
}

Vec3 Geometry::velocity_at(const Vec3& p) const { return velocity_ + cross(omega_, p - rot_centre_); }

Vec3 Geometry::world_direction(const Vec3& l) const {
    const auto& r = rot_;
    return {r[0] * l.x + r[1] * l.y + r[2] * l.z, r[3] * l.x + r[4] * l.y + r[5] * l.z,
            r[6] * l.x + r[7] * l.y + r[8] * l.z};
}

Vec3 Geometry::local_direction(const Vec3& w) const {
    const auto& r = rot_;
    return {r[0] * w.x + r[3] * w.y + r[6] * w.z, r[1] * w.x + r[4] * w.y + r[7] * w.z,
            r[2] * w.x + r[5] * w.y + r[8] * w.z};
}

Vec3 Geometry::world_point(const Vec3& l) const { return world_direction(l) + trans_; }
Vec3 Geometry::local_point(const Vec3& w) const { return local_direction(w - trans_); }

void Geometry::update_matrix() {
    const double w = quat_[0], x = quat_[1], y = quat_[2], z = quat_[3];
    rot_ = {1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z),       2.0 * (x * z + w * y),
            2.0 * (x * y + w * z),       1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
            2.0 * (x * z - w * y),       2.0 * (y * z + w * x),       1.0 - 2.0 * (x * x + y * y)};
}

void Geometry::advance(double dt) {
    if (!std::isfinite(dt)) throw std::invalid_argument("geometry '" + name_ + "': advance(dt) needs a finite dt");
    const double wn = norm(omega_);
    const double angle = wn * dt;
    if (angle != 0.0) {
        // Step rotation qs (exact axis-angle), applied about the rotation centre c:
        //   x' = Rs (x - c) + c + v dt  =>  R' = Rs R,  t' = Rs (t - c) + c + v dt.
        const Vec3 axis = omega_ / wn;
        const double s = std::sin(0.5 * angle), c = std::cos(0.5 * angle);
        const std::array<double, 4> qs{c, s * axis.x, s * axis.y, s * axis.z};
        const std::array<double, 4>& q = quat_;
        std::array<double, 4> r{qs[0] * q[0] - qs[1] * q[1] - qs[2] * q[2] - qs[3] * q[3],
                                qs[0] * q[1] + qs[1] * q[0] + qs[2] * q[3] - qs[3] * q[2],
                                qs[0] * q[2] - qs[1] * q[3] + qs[2] * q[0] + qs[3] * q[1],
                                qs[0] * q[3] + qs[1] * q[2] - qs[2] * q[1] + qs[3] * q[0]};
        const double rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
        for (double& v : r) v /= rn;
        // Rotate t - c with Rodrigues' formula (same rotation as qs).
        const Vec3 d = trans_ - rot_centre_;
        const double ca = std::cos(angle), sa = std::sin(angle);
        const Vec3 rd = d * ca + cross(axis, d) * sa + axis * (dot(axis, d) * (1.0 - ca));
        trans_ = rd + rot_centre_;
        quat_ = r;
        update_matrix();
    }
    const Vec3 step = velocity_ * dt;
    trans_ += step;
    rot_centre_ += step;
}

void Geometry::add_load(const Vec3& f, const Vec3& p) {
    force_ += f;
    torque_ += cross(p - position(), f);
}

void Geometry::add_wrench(const Vec3& f, const Vec3& t) {
    force_ += f;
    torque_ += t;
}

std::vector<double> Geometry::save_state() const {
    std::vector<double> s;
    s.reserve(kStateSize);
    for (double v : quat_) s.push_back(v);
    for (const Vec3* v : {&trans_, &velocity_, &omega_, &rot_centre_, &force_, &torque_}) {
        s.push_back(v->x);
        s.push_back(v->y);
        s.push_back(v->z);
    }
    return s;
}

void Geometry::restore_state(const std::vector<double>& s) {
    if (s.size() != kStateSize)
        throw std::invalid_argument("geometry '" + name_ + "': restore_state needs " + std::to_string(kStateSize) +
                                    " values, got " + std::to_string(s.size()));
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!std::isfinite(s[i]))
            throw std::invalid_argument("geometry '" + name_ + "': restore_state value " + std::to_string(i) +
                                        " is not finite");
    const double qn = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + s[3] * s[3]);
    if (std::fabs(qn - 1.0) > 1e-6)
        throw std::invalid_argument("geometry '" + name_ + "': restore_state quaternion is not unit");
    for (int i = 0; i < 4; ++i) quat_[i] = s[i];
    std::size_t k = 4;
    for (Vec3* v : {&trans_, &velocity_, &omega_, &rot_centre_, &force_, &torque_}) {
        v->x = s[k++];
        v->y = s[k++];
        v->z = s[k++];
    }
    update_matrix();
}

void Geometry::emit(std::vector<SurfaceContact>& out, const Vec3& lp, const Vec3& ln, double distance,
                    int element) const {
    out.push_back(SurfaceContact{world_point(lp), world_direction(ln), distance, element});
}

void Geometry::world_box_of_local_box(const Vec3& llo, const Vec3& lhi, Vec3& lo, Vec3& hi) const {
    reset_box(lo, hi);
    for (int i = 0; i < 8; ++i) {
        const Vec3 c{(i & 1) ? lhi.x : llo.x, (i & 2) ? lhi.y : llo.y, (i & 4) ? lhi.z : llo.z};
        const Vec3 w = world_point(c);
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], w[k]);
            hi[k] = std::max(hi[k], w[k]);
        }
    }
}

// ================================================================================================
// Plane
// ================================================================================================

Plane::Plane(const Vec3& point_m, const Vec3& normal, std::string name, int material)
    : Geometry(std::move(name), material, point_m) {
    require_point(point_m, "point_m", "Plane", this->name());
    normal_ = require_direction(normal, "normal", "Plane", this->name());
    point_ = point_m;
}

void Plane::contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const {
    if (!(cutoff > 0.0)) return;
    const Vec3 x = local_point(centre);
    const double d = dot(x - point_, normal_);
    const double dist = std::fabs(d);
    if (!(dist < cutoff)) return;
    emit(out, x - d * normal_, d >= 0.0 ? normal_ : -normal_, dist, 0);
}

void Plane::bounding_box(Vec3& lo, Vec3& hi) const {
    const Vec3 n = normal();
    const Vec3 p = position();
    for (int k = 0; k < 3; ++k) {
        // Finite only along an axis the (world) normal is exactly parallel to.
        const bool aligned = std::fabs(n[k]) == 1.0;
        lo[k] = aligned ? p[k] : -kInf;
        hi[k] = aligned ? p[k] : kInf;
    }
}

// ================================================================================================
// Disk
// ================================================================================================

Disk::Disk(const Vec3& centre_m, const Vec3& normal, double radius_m, std::string name, int material)
    : Geometry(std::move(name), material, centre_m) {
    require_point(centre_m, "centre_m", "Disk", this->name());
    normal_ = require_direction(normal, "normal", "Disk", this->name());
    require_positive(radius_m, "radius_m", "Disk", this->name());
    centre_ = centre_m;
    radius_ = radius_m;
}

void Disk::contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const {
    if (!(cutoff > 0.0)) return;
    const Vec3 x = local_point(centre);
    const Vec3 rel = x - centre_;
    const double d = dot(rel, normal_);
    if (!(std::fabs(d) < cutoff)) return;
    const Vec3 q = rel - d * normal_;  // in-plane offset
    const double rho = norm(q);
    if (rho <= radius_) {
        emit(out, centre_ + q, d >= 0.0 ? normal_ : -normal_, std::fabs(d), 0);
        return;
    }
    // Beyond the rim: closest point is on the rim circle. dist^2 = (rho - R)^2 + d^2.
    const Vec3 e = q / rho;
    const double dr = rho - radius_;
    const double dist = std::hypot(dr, d);
    if (!(dist < cutoff)) return;
    emit(out, centre_ + radius_ * e, (dr * e + d * normal_) / dist, dist, 0);
}

void Disk::bounding_box(Vec3& lo, Vec3& hi) const {
    reset_box(lo, hi);
    merge_circle_box(position(), normal(), radius_, lo, hi);
}

// ================================================================================================
// RevolvedShell, Cylinder, TruncatedCone
// ================================================================================================

RevolvedShell::RevolvedShell(const Vec3& axis_point_m, const Vec3& axis, double z0_m, double z1_m, double r0_m,
                             double r1_m, std::string name, int material, const char* what)
    : Geometry(std::move(name), material, axis_point_m) {
    require_point(axis_point_m, "axis_point_m", what, this->name());
    axis_ = require_direction(axis, "axis", what, this->name());
    if (!std::isfinite(z0_m) || !std::isfinite(z1_m) || !(z1_m > z0_m)) {
        std::ostringstream s;
        s << "axial range needs finite z0 < z1, got z0 = " << z0_m << ", z1 = " << z1_m;
        bad(what, this->name(), s.str());
    }
    if (!std::isfinite(r0_m) || !std::isfinite(r1_m) || r0_m < 0.0 || r1_m < 0.0 || !(r0_m + r1_m > 0.0)) {
        std::ostringstream s;
        s << "radii must be finite, >= 0 and not both zero, got " << r0_m << " and " << r1_m;
        bad(what, this->name(), s.str());
    }
    apex_ = axis_point_m;
    perp_ = any_perpendicular(axis_);
    z0_ = z0_m;
    z1_ = z1_m;
    r0_ = r0_m;
    r1_ = r1_m;
}

bool RevolvedShell::closest_local(const Vec3& xl, double cutoff, Vec3& point, Vec3& normal, double& dist,
                                  Vec3& radial) const {
    // The closest point of a surface of revolution lies in the meridian half-plane of the query,
    // so the problem is 2-D: closest point of Q = (rho, z) on the segment P0 = (r0, z0) .. P1.
    const Vec3 d = xl - apex_;
    const double z = dot(d, axis_);
    const Vec3 q = d - z * axis_;
    const double rho = norm(q);
    radial = rho > 0.0 ? q / rho : perp_;  // on the axis every meridian is equivalent
    const double sr = r1_ - r0_, sz = z1_ - z0_;
    const double len2 = sr * sr + sz * sz;
    const double s = ((rho - r0_) * sr + (z - z0_) * sz) / len2;
    double pr, pz;
    if (s > 0.0 && s < 1.0) {
        // Interior of the meridian: distance along the segment's 2-D normal m = (sz, -sr) / L.
        const double len = std::sqrt(len2);
        const double mr = sz / len, mz = -sr / len;
        const double sd = (rho - r0_) * mr + (z - z0_) * mz;
        dist = std::fabs(sd);
        if (!(dist < cutoff)) return false;
        pr = r0_ + s * sr;
        pz = z0_ + s * sz;
        const double sg = sd >= 0.0 ? 1.0 : -1.0;
        normal = sg * mr * radial + sg * mz * axis_;
    } else {
        // A rim circle (or the apex when that radius is zero).
        pr = s <= 0.0 ? r0_ : r1_;
        pz = s <= 0.0 ? z0_ : z1_;
        const double dr = rho - pr, dz = z - pz;
        dist = std::hypot(dr, dz);
        if (!(dist < cutoff)) return false;
        if (dist > 0.0) {
            normal = (dr * radial + dz * axis_) / dist;
        } else {
            const double len = std::sqrt(len2);
            normal = (sz / len) * radial + (-sr / len) * axis_;
        }
    }
    point = apex_ + pz * axis_ + pr * radial;
    return true;
}

void RevolvedShell::contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const {
    if (!(cutoff > 0.0)) return;
    Vec3 p, n, radial;
    double dist;
    if (closest_local(local_point(centre), cutoff, p, n, dist, radial)) emit(out, p, n, dist, 0);
}

void RevolvedShell::bounding_box(Vec3& lo, Vec3& hi) const {
    reset_box(lo, hi);
    const Vec3 a = axis();
    merge_circle_box(world_point(apex_ + z0_ * axis_), a, r0_, lo, hi);
    merge_circle_box(world_point(apex_ + z1_ * axis_), a, r1_, lo, hi);
}

Cylinder::Cylinder(const Vec3& axis_point_m, const Vec3& axis, double radius_m, double height_m, std::string name,
                   int material)
    : RevolvedShell(axis_point_m, axis, 0.0, (require_positive(height_m, "height_m", "Cylinder", name), height_m),
                    (require_positive(radius_m, "radius_m", "Cylinder", name), radius_m), radius_m, name, material,
                    "Cylinder") {}

TruncatedCone::TruncatedCone(const Vec3& axis_point_m, const Vec3& axis, double z0_m, double z1_m, double radius0_m,
                             double radius1_m, std::string name, int material)
    : RevolvedShell(axis_point_m, axis, z0_m, z1_m, radius0_m, radius1_m, std::move(name), material,
                    "TruncatedCone") {}

// ================================================================================================
// HalfCylinder
// ================================================================================================

HalfCylinder::HalfCylinder(const Vec3& axis_point_m, const Vec3& axis, double radius_m, double height_m,
                           const Vec3& outward, std::string name, int material)
    : Geometry(std::move(name), material, axis_point_m) {
    const char* what = "HalfCylinder";
    require_point(axis_point_m, "axis_point_m", what, this->name());
    axis_ = require_direction(axis, "axis", what, this->name());
    require_positive(radius_m, "radius_m", what, this->name());
    require_positive(height_m, "height_m", what, this->name());
    const Vec3 o = require_direction(outward, "outward", what, this->name());
    const Vec3 op = o - dot(o, axis_) * axis_;
    if (!(norm(op) > 1e-6))
        bad(what, this->name(), "outward direction " + fmt_vec(outward) + " is parallel to the axis");
    base_ = axis_point_m;
    out_ = normalized(op);
    side_ = cross(axis_, out_);
    radius_ = radius_m;
    height_ = height_m;
}

void HalfCylinder::contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const {
    if (!(cutoff > 0.0)) return;
    const Vec3 x = local_point(centre);
    const Vec3 d = x - base_;
    const double z = dot(d, axis_);
    const double qo = dot(d, out_), qs = dot(d, side_);
    const double zc = std::clamp(z, 0.0, height_);
    const bool in_half = qo >= 0.0;
    if (in_half && z == zc && cutoff < 0.99 * radius_) {
        // Far from the curved face (the common case inside a mould): no hypot. The squared
        // radius carries a relative rounding error of a few 1e-16, which the 1e-12 margin
        // covers; with R − cutoff ≥ 0.01 R the margin exceeds the rounding of dist = |ρ − R|, so
        // this skips only queries that the exact path below would also leave without contact.
        const double rho2 = qo * qo + qs * qs;
        const double inner = radius_ - cutoff, outer = radius_ + cutoff;
        if (rho2 < inner * inner * (1.0 - 1e-12) || rho2 > outer * outer * (1.0 + 1e-12)) return;
    }
    // Closest surface angle: the query's own angle if it lies in the half, else the nearer seam.
    Vec3 e;
    double rho = 0.0;
    if (in_half) {
        rho = std::hypot(qo, qs);
        e = rho > 0.0 ? (qo * out_ + qs * side_) / rho : out_;
    } else {
        e = qs >= 0.0 ? side_ : -side_;
    }
    const Vec3 p = base_ + zc * axis_ + radius_ * e;
    if (in_half && z == zc) {
        const double dr = rho - radius_;
        const double dist = std::fabs(dr);
        if (dist < cutoff) emit(out, p, dr >= 0.0 ? e : -e, dist, 0);
        return;
    }
    const Vec3 diff = x - p;
    const double dist = norm(diff);
    if (!(dist < cutoff)) return;
    emit(out, p, dist > 0.0 ? diff / dist : e, dist, 0);
}

void HalfCylinder::bounding_box(Vec3& lo, Vec3& hi) const {
    // A half circle R (cos(phi) o + sin(phi) s), phi in [-pi/2, pi/2]: along world axis k,
    // f = A cos + B sin with A = R o_k, B = R s_k; max f = A >= 0 ? hypot(A, B) : |B|.
    reset_box(lo, hi);
    const Vec3 o = world_direction(out_), s = world_direction(side_);
    for (double z : {0.0, height_}) {
        const Vec3 c = world_point(base_ + z * axis_);
        for (int k = 0; k < 3; ++k) {
            const double a = radius_ * o[k], b = radius_ * s[k];
            const double h = std::hypot(a, b);
            const double mx = a >= 0.0 ? h : std::fabs(b);
            const double mn = a <= 0.0 ? -h : -std::fabs(b);
            lo[k] = std::min(lo[k], c[k] + mn);
            hi[k] = std::max(hi[k], c[k] + mx);
        }
    }
}

// ================================================================================================
// Box
// ================================================================================================

Box::Box(const Vec3& min_corner_m, const Vec3& max_corner_m, std::string name, int material)
    : Geometry(std::move(name), material, 0.5 * (min_corner_m + max_corner_m)) {
    require_point(min_corner_m, "min_corner_m", "Box", this->name());
    require_point(max_corner_m, "max_corner_m", "Box", this->name());
    for (int k = 0; k < 3; ++k)
        if (!(max_corner_m[k] > min_corner_m[k]))
            bad("Box", this->name(),
                "max_corner_m " + fmt_vec(max_corner_m) + " must exceed min_corner_m " + fmt_vec(min_corner_m) +
                    " in every component");
    lo_ = min_corner_m;
    hi_ = max_corner_m;
}

void Box::contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const {
    if (!(cutoff > 0.0)) return;
    const Vec3 x = local_point(centre);
    bool inside = true;
    for (int k = 0; k < 3; ++k) inside = inside && x[k] >= lo_[k] && x[k] <= hi_[k];
    if (inside) {
        for (int f = 0; f < 6; ++f) {
            const int k = f / 2;
            const bool upper = f % 2 == 1;
            const double dist = upper ? hi_[k] - x[k] : x[k] - lo_[k];
            if (!(dist < cutoff)) continue;
            Vec3 p = x;
            p[k] = upper ? hi_[k] : lo_[k];
            Vec3 n{};
            n[k] = upper ? -1.0 : 1.0;  // towards the interior, where the centre is
            emit(out, p, n, dist, f);
        }
        return;
    }
    // Outside: one contact, the closest point of the (convex) box surface.
    Vec3 p;
    int kmax = 0;
    double emax = -1.0;
    for (int k = 0; k < 3; ++k) {
        p[k] = std::clamp(x[k], lo_[k], hi_[k]);
        const double ex = std::fabs(x[k] - p[k]);
        if (ex > emax) {
            emax = ex;
            kmax = k;
        }
    }
    const Vec3 diff = x - p;
    const double dist = norm(diff);
    if (!(dist < cutoff)) return;
    emit(out, p, diff / dist, dist, 2 * kmax + (x[kmax] > hi_[kmax] ? 1 : 0));
}

void Box::bounding_box(Vec3& lo, Vec3& hi) const { world_box_of_local_box(lo_, hi_, lo, hi); }

}  // namespace tabor::dem
