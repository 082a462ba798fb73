// Tabor DEM — wall geometries: closest-point queries, rigid motion, mesh topology and grid.
#include "tabor/dem/geometry.hpp"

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

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt_vec(const Vec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << '(' << v.x << ", " << v.y << ", " << v.z << ')';
    return s.str();
}

[[noreturn]] void bad(const std::string& shape, const std::string& name, const std::string& msg) {
    throw std::invalid_argument(shape + " '" + name + "': " + msg);
}

void require_point(const Vec3& p, const char* what, const char* shape, const std::string& name) {
    if (!is_finite(p)) bad(shape, name, std::string(what) + " must be finite, got " + fmt_vec(p));
}

Vec3 require_direction(const Vec3& d, const char* what, const char* shape, const std::string& name) {
    if (!is_finite(d)) bad(shape, name, std::string(what) + " must be finite, got " + fmt_vec(d));
    const double n = norm(d);
    if (!(n > 0.0) || !std::isfinite(n)) bad(shape, name, std::string(what) + " must be a non-zero vector, got " + fmt_vec(d));
    return d / n;
}

void require_positive(double v, const char* what, const char* shape, const std::string& name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
        std::ostringstream s;
        s << what << " must be finite and > 0, got " << v;
        bad(shape, name, s.str());
    }
}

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

// ================================================================================================
// Closest point on a triangle (Ericson, Real-Time Collision Detection, §5.1.5)
// ================================================================================================

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& region) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) {
        region = 0;
        return a;
    }
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) {
        region = 1;
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        region = 3;
        return a + (d1 / (d1 - d3)) * ab;
    }
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) {
        region = 2;
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        region = 5;
        return a + (d2 / (d2 - d6)) * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
        region = 4;
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    }
    region = 6;
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// ================================================================================================
// TriangleMesh
// ================================================================================================

namespace {

struct Vec3Key {
    std::uint64_t x, y, z;
    bool operator==(const Vec3Key&) const = default;
};
struct Vec3KeyHash {
    std::size_t operator()(const Vec3Key& k) const {
        std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= k.y + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
        h ^= k.z + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
        return static_cast<std::size_t>(h);
    }
};
Vec3Key key_of(const Vec3& v) {
    Vec3Key k;
    const double x = v.x + 0.0, y = v.y + 0.0, z = v.z + 0.0;  // -0.0 -> +0.0
    std::memcpy(&k.x, &x, 8);
    std::memcpy(&k.y, &y, 8);
    std::memcpy(&k.z, &z, 8);
    return k;
}

Vec3 mesh_reference(const std::vector<Triangle>& tris, double scale, const Vec3& tr) {
    Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
    for (const Triangle& t : tris)
        for (const Vec3* v : {&t.a, &t.b, &t.c}) {
            const Vec3 w = scale * *v + tr;
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], w[k]);
                hi[k] = std::max(hi[k], w[k]);
            }
        }
    const Vec3 c = 0.5 * (lo + hi);
    return is_finite(c) ? c : Vec3{};
}

int find_root(std::vector<int>& parent, int i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

}  // namespace

TriangleMesh::TriangleMesh(const std::vector<Triangle>& triangles, double scale, const Vec3& translation_m,
                           std::string name, int material)
    : Geometry(std::move(name), material, mesh_reference(triangles, scale, translation_m)) {
    const char* what = "TriangleMesh";
    require_positive(scale, "scale", what, this->name());
    require_point(translation_m, "translation_m", what, this->name());
    if (triangles.empty()) bad(what, this->name(), "no triangles");
    if (triangles.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 4))
        bad(what, this->name(), "too many triangles");
    std::unordered_map<Vec3Key, int, Vec3KeyHash> index;
    index.reserve(triangles.size());
    auto vid = [&](const Vec3& v) {
        const auto [it, inserted] = index.emplace(key_of(v), static_cast<int>(verts_.size()));
        if (inserted) verts_.push_back(v);
        return it->second;
    };
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const Triangle& t = triangles[i];
        const Vec3 a = scale * t.a + translation_m, b = scale * t.b + translation_m, c = scale * t.c + translation_m;
        if (!is_finite(a) || !is_finite(b) || !is_finite(c))
            bad(what, this->name(), "triangle " + std::to_string(i) + " has a non-finite vertex");
        const Vec3 cr = cross(b - a, c - a);
        const double l2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
        if (!(norm(cr) > 1e-14 * l2)) {
            ++dropped_;
            continue;
        }
        Tri tri;
        tri.v = {vid(a), vid(b), vid(c)};
        if (tri.v[0] == tri.v[1] || tri.v[1] == tri.v[2] || tri.v[2] == tri.v[0]) {
            ++dropped_;
            continue;
        }
        tri.e = {-1, -1, -1};
        tri.n = normalized(cr);
        tris_.push_back(tri);
    }
    if (tris_.empty()) bad(what, this->name(), "all " + std::to_string(triangles.size()) + " triangles have zero area");
    build_topology();
    build_grid();
}

TriangleMesh TriangleMesh::from_stl(const std::string& path, double scale, const Vec3& translation_m,
                                    std::string name, int material) {
    const std::vector<Triangle> tris = read_stl(path);
    try {
        return TriangleMesh(tris, scale, translation_m, std::move(name), material);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(e.what()) + " (from STL file '" + path + "')");
    }
}

Triangle TriangleMesh::triangle(std::size_t t) const {
    const Tri& tr = tris_.at(t);
    return {verts_[tr.v[0]], verts_[tr.v[1]], verts_[tr.v[2]]};
}

void TriangleMesh::build_topology() {
    const int nt = static_cast<int>(tris_.size());
    const int nv = static_cast<int>(verts_.size());
    // Edges.
    std::unordered_map<std::uint64_t, int> emap;
    emap.reserve(3 * tris_.size());
    for (Tri& t : tris_)
        for (int j = 0; j < 3; ++j) {
            int a = t.v[j], b = t.v[(j + 1) % 3];
            if (a > b) std::swap(a, b);
            const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
            const auto [it, inserted] = emap.emplace(key, static_cast<int>(edges_.size()));
            if (inserted) edges_.push_back({a, b});
            t.e[j] = it->second;
        }
    const int ne = static_cast<int>(edges_.size());
    // Incidence (CSR): edge -> triangles, vertex -> triangles.
    auto build_csr = [&](int n, std::vector<int>& start, std::vector<int>& items, auto&& ids_of) {
        start.assign(n + 1, 0);
        for (int t = 0; t < nt; ++t)
            for (int id : ids_of(tris_[t])) ++start[id + 1];
        for (int i = 0; i < n; ++i) start[i + 1] += start[i];
        items.assign(start[n], 0);
        std::vector<int> fill(start.begin(), start.end() - 1);
        for (int t = 0; t < nt; ++t)
            for (int id : ids_of(tris_[t])) items[fill[id]++] = t;
    };
    build_csr(ne, edge_tri_start_, edge_tris_, [](const Tri& t) { return t.e; });
    build_csr(nv, vert_tri_start_, vert_tris_, [](const Tri& t) { return t.v; });
    // Facets: union coplanar triangles lying on opposite sides of a shared (2-manifold) edge.
    std::vector<int> parent(nt);
    std::iota(parent.begin(), parent.end(), 0);
    auto opposite = [&](const Tri& t, int e) {
        for (int j = 0; j < 3; ++j)
            if (t.v[j] != edges_[e][0] && t.v[j] != edges_[e][1]) return t.v[j];
        return t.v[0];
    };
    std::vector<char> edge_flat(ne, 0);
    for (int e = 0; e < ne; ++e) {
        if (edge_tri_start_[e + 1] - edge_tri_start_[e] != 2) continue;
        const int t1 = edge_tris_[edge_tri_start_[e]], t2 = edge_tris_[edge_tri_start_[e] + 1];
        if (!(std::fabs(dot(tris_[t1].n, tris_[t2].n)) > 1.0 - 1e-9)) continue;
        const Vec3& p0 = verts_[edges_[e][0]];
        const Vec3 ed = verts_[edges_[e][1]] - p0;
        const Vec3 s1 = cross(ed, verts_[opposite(tris_[t1], e)] - p0);
        const Vec3 s2 = cross(ed, verts_[opposite(tris_[t2], e)] - p0);
        if (!(dot(s1, s2) < 0.0)) continue;  // folded back onto itself, not a flat continuation
        edge_flat[e] = 1;
        const int r1 = find_root(parent, t1), r2 = find_root(parent, t2);
        if (r1 != r2) parent[std::max(r1, r2)] = std::min(r1, r2);
    }
    tri_facet_.assign(nt, -1);
    std::vector<int> root_facet(nt, -1);
    int nf = 0;
    for (int t = 0; t < nt; ++t) {
        const int r = find_root(parent, t);
        if (root_facet[r] < 0) root_facet[r] = nf++;
        tri_facet_[t] = root_facet[r];
    }
    num_facets_ = static_cast<std::size_t>(nf);
    edge_element_.assign(ne, 0);
    for (int e = 0; e < ne; ++e)
        edge_element_[e] = edge_flat[e] ? tri_facet_[edge_tris_[edge_tri_start_[e]]] : nf + e;
    // A vertex is flat if every incident edge is flat and every incident triangle is in one facet.
    std::vector<char> vert_flat(nv, 1);
    for (int e = 0; e < ne; ++e)
        if (!edge_flat[e]) vert_flat[edges_[e][0]] = vert_flat[edges_[e][1]] = 0;
    vert_element_.assign(nv, 0);
    for (int v = 0; v < nv; ++v) {
        const int f = tri_facet_[vert_tris_[vert_tri_start_[v]]];
        bool flat = vert_flat[v] != 0;
        for (int i = vert_tri_start_[v]; flat && i < vert_tri_start_[v + 1]; ++i) flat = tri_facet_[vert_tris_[i]] == f;
        vert_element_[v] = flat ? f : nf + ne + v;
    }
}

void TriangleMesh::build_grid() {
    glo_ = {kInf, kInf, kInf};
    ghi_ = {-kInf, -kInf, -kInf};
    for (const Vec3& v : verts_)
        for (int k = 0; k < 3; ++k) {
            glo_[k] = std::min(glo_[k], v[k]);
            ghi_[k] = std::max(ghi_[k], v[k]);
        }
    const double diag = norm(ghi_ - glo_);
    double mean = 0.0;
    for (const Tri& t : tris_) {
        double ext = 0.0;
        for (int k = 0; k < 3; ++k) {
            const double a = verts_[t.v[0]][k], b = verts_[t.v[1]][k], c = verts_[t.v[2]][k];
            ext = std::max(ext, std::max({a, b, c}) - std::min({a, b, c}));
        }
        mean += ext;
    }
    mean /= static_cast<double>(tris_.size());
    double h = mean > 0.0 ? mean : diag;
    const double cap = std::min<double>(std::max<double>(64.0, 4.0 * static_cast<double>(tris_.size())), 1 << 22);
    for (;;) {
        double total = 1.0;
        for (int k = 0; k < 3; ++k) {
            gn_[k] = std::max(1, static_cast<int>(std::ceil((ghi_[k] - glo_[k]) / h)));
            total *= gn_[k];
        }
        if (total <= cap) break;
        h *= 1.25;
    }
    cell_ = h;
    const int ncell = gn_[0] * gn_[1] * gn_[2];
    auto cell_range = [&](const Vec3& lo, const Vec3& hi, std::array<int, 3>& i0, std::array<int, 3>& i1) {
        for (int k = 0; k < 3; ++k) {
            i0[k] = std::clamp(static_cast<int>(std::floor((lo[k] - glo_[k]) / cell_)), 0, gn_[k] - 1);
            i1[k] = std::clamp(static_cast<int>(std::floor((hi[k] - glo_[k]) / cell_)), 0, gn_[k] - 1);
        }
    };
    cell_start_.assign(ncell + 1, 0);
    tri_cell_lo_.clear();
    tri_cell_lo_.reserve(tris_.size());
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<int> fill;
        if (pass == 1) {
            for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
            cell_tris_.assign(cell_start_[ncell], 0);
            fill.assign(cell_start_.begin(), cell_start_.end() - 1);
        }
        for (int t = 0; t < static_cast<int>(tris_.size()); ++t) {
            Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
            for (int v : tris_[t].v)
                for (int k = 0; k < 3; ++k) {
                    lo[k] = std::min(lo[k], verts_[v][k]);
                    hi[k] = std::max(hi[k], verts_[v][k]);
                }
            std::array<int, 3> i0, i1;
            cell_range(lo, hi, i0, i1);
            if (pass == 0) tri_cell_lo_.push_back(i0);
            for (int iz = i0[2]; iz <= i1[2]; ++iz)
                for (int iy = i0[1]; iy <= i1[1]; ++iy)
                    for (int ix = i0[0]; ix <= i1[0]; ++ix) {
                        const int c = (iz * gn_[1] + iy) * gn_[0] + ix;
                        if (pass == 0)
                            ++cell_start_[c + 1];
                        else
                            cell_tris_[fill[c]++] = t;
                    }
        }
    }
}

void TriangleMesh::contacts(const Vec3& centre, double cutoff, std::vector<SurfaceContact>& out) const {
    if (!(cutoff > 0.0)) return;
    const Vec3 x = local_point(centre);
    std::array<int, 3> i0, i1;
    for (int k = 0; k < 3; ++k) {
        const double lo = x[k] - cutoff, hi = x[k] + cutoff;
        if (hi < glo_[k] || lo > ghi_[k] || !std::isfinite(lo)) return;
        i0[k] = std::clamp(static_cast<int>(std::floor((lo - glo_[k]) / cell_)), 0, gn_[k] - 1);
        i1[k] = std::clamp(static_cast<int>(std::floor((hi - glo_[k]) / cell_)), 0, gn_[k] - 1);
    }
    // Each triangle is visited once: only in the first cell (lowest index per axis) of the
    // overlap of its own cell range with the query's cell range.
    thread_local std::vector<int> ids;
    ids.clear();
    for (int iz = i0[2]; iz <= i1[2]; ++iz)
        for (int iy = i0[1]; iy <= i1[1]; ++iy)
            for (int ix = i0[0]; ix <= i1[0]; ++ix) {
                const int c = (iz * gn_[1] + iy) * gn_[0] + ix;
                for (int i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
                    const int t = cell_tris_[i];
                    const std::array<int, 3>& tl = tri_cell_lo_[t];
                    if (std::max(tl[0], i0[0]) == ix && std::max(tl[1], i0[1]) == iy && std::max(tl[2], i0[2]) == iz)
                        ids.push_back(t);
                }
            }
    if (ids.empty()) return;
    std::sort(ids.begin(), ids.end());  // candidates sorted by triangle (binary search below)

    struct Cand {
        int tri, kind, fid, element;  // kind: 0 face (fid = tri), 1 edge, 2 vertex
        Vec3 p, n;
        double d;
        bool keep;
    };
    thread_local std::vector<Cand> cand;
    cand.clear();
    for (int t : ids) {
        const Tri& tr = tris_[t];
        const Vec3& a = verts_[tr.v[0]];
        const double sd = dot(x - a, tr.n);
        if (!(std::fabs(sd) < cutoff)) continue;
        int region;
        const Vec3 p = closest_point_on_triangle(x, a, verts_[tr.v[1]], verts_[tr.v[2]], region);
        Cand c{t, 0, t, tri_facet_[t], p, {}, 0.0, true};
        if (region == 6) {
            c.d = std::fabs(sd);
            c.n = sd >= 0.0 ? tr.n : -tr.n;
        } else {
            const Vec3 diff = x - p;
            c.d = norm(diff);
            c.n = c.d > 0.0 ? diff / c.d : (sd >= 0.0 ? tr.n : -tr.n);
            if (region < 3) {
                c.kind = 2;
                c.fid = tr.v[region];
                c.element = vert_element_[c.fid];
            } else {
                c.kind = 1;
                c.fid = tr.e[region - 3];
                c.element = edge_element_[c.fid];
            }
        }
        if (c.d < cutoff) cand.push_back(c);
    }
    if (cand.empty()) return;
    // Domination: drop an edge/vertex contact if a triangle incident to that feature is strictly
    // closer (its closest point lies elsewhere on it). cand is sorted by triangle id.
    const double scale = norm(ghi_ - glo_);
    for (Cand& c : cand) {
        if (c.kind == 0) continue;
        const std::vector<int>& items = c.kind == 1 ? edge_tris_ : vert_tris_;
        const std::vector<int>& start = c.kind == 1 ? edge_tri_start_ : vert_tri_start_;
        const double tol = 1e-12 * (c.d + scale);
        for (int i = start[c.fid]; i < start[c.fid + 1]; ++i) {
            const int t = items[i];
            const auto it = std::lower_bound(cand.begin(), cand.end(), t,
                                             [](const Cand& a, int tt) { return a.tri < tt; });
            if (it == cand.end() || it->tri != t) continue;
            if ((it->kind != c.kind || it->fid != c.fid) && it->d < c.d - tol) {
                c.keep = false;
                break;
            }
        }
    }
    // Merge duplicates (same element, same feature, or the same point up to rounding): greedily
    // accept in order of increasing distance, skipping any candidate that duplicates an accepted one.
    const double ptol2 = (1e-9 * scale) * (1e-9 * scale);
    thread_local std::vector<Cand*> order;
    order.clear();
    for (Cand& c : cand)
        if (c.keep) order.push_back(&c);
    std::stable_sort(order.begin(), order.end(), [](const Cand* a, const Cand* b) { return a->d < b->d; });
    for (std::size_t i = 0; i < order.size(); ++i) {
        Cand* c = order[i];
        for (std::size_t j = 0; j < i && c->keep; ++j) {
            const Cand* a = order[j];
            if (!a->keep) continue;
            if (a->element == c->element || (a->kind == c->kind && a->kind != 0 && a->fid == c->fid) ||
                norm2(a->p - c->p) <= ptol2)
                c->keep = false;
        }
        if (c->keep) emit(out, c->p, c->n, c->d, c->element);
    }
}

void TriangleMesh::bounding_box(Vec3& lo, Vec3& hi) const { world_box_of_local_box(glo_, ghi_, lo, hi); }

}  // namespace tabor::dem
