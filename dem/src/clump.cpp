#include "tabor/dem/clump.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace tabor::dem {

using Mat3 = std::array<std::array<double, 3>, 3>;

Quat axis_angle(const Vec3& a, double angle) {
    const double s = std::sin(0.5 * angle);
    return {std::cos(0.5 * angle), s * a.x, s * a.y, s * a.z};
}

Quat from_rotation_matrix(const Mat3& m) {
    const double tr = m[0][0] + m[1][1] + m[2][2];
    Quat q;
    if (tr > 0.0) {
        const double s = 2.0 * std::sqrt(1.0 + tr);
        q = {0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        const double s = 2.0 * std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
        q = {(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
    } else if (m[1][1] > m[2][2]) {
        const double s = 2.0 * std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
        q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s};
    } else {
        const double s = 2.0 * std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
        q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s};
    }
    return normalized(q);
}

Quat random_orientation(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    return normalized({a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2), b * std::sin(2 * M_PI * u3),
                       b * std::cos(2 * M_PI * u3)});
}

MassProperties union_mass_properties(const std::vector<ClumpSphere>& spheres, int n) {
    if (spheres.empty()) throw std::invalid_argument("union_mass_properties: no spheres");
    if (n < 8) throw std::invalid_argument(fmt::format("union_mass_properties: resolution {} < 8", n));
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const ClumpSphere& s : spheres) {
        if (!(s.radius_m > 0.0) || !std::isfinite(s.radius_m) || !is_finite(s.offset_m))
            throw std::invalid_argument(fmt::format("union_mass_properties: sphere radius {} (expected a finite radius > 0)", s.radius_m));
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], s.offset_m[k] - s.radius_m);
            hi[k] = std::max(hi[k], s.offset_m[k] + s.radius_m);
        }
    }
    // integrate about a reference point inside (the box centre) to keep the sums well conditioned
    const Vec3 c0 = 0.5 * (lo + hi);
    const double hx = (hi.x - lo.x) / n, hy = (hi.y - lo.y) / n, da = hx * hy;
    // sums: V, ∫x, ∫y, ∫z, ∫xx, ∫yy, ∫zz, ∫xy, ∫xz, ∫yz (relative to c0)
    double s[10] = {};
    std::vector<std::pair<double, double>> iv;
    iv.reserve(spheres.size());
    for (int a = 0; a < n; ++a) {
        const double x = lo.x + (a + 0.5) * hx;
        for (int b = 0; b < n; ++b) {
            const double y = lo.y + (b + 0.5) * hy;
            iv.clear();
            for (const ClumpSphere& sp : spheres) {
                const double dx = x - sp.offset_m.x, dy = y - sp.offset_m.y;
                const double h2 = sp.radius_m * sp.radius_m - dx * dx - dy * dy;
                if (h2 <= 0.0) continue;
                const double h = std::sqrt(h2);
                iv.emplace_back(sp.offset_m.z - h, sp.offset_m.z + h);
            }
            if (iv.empty()) continue;
            std::sort(iv.begin(), iv.end());
            double l = 0.0, m1 = 0.0, m2 = 0.0;
            auto add = [&](double z0, double z1) {
                z0 -= c0.z;
                z1 -= c0.z;
                l += z1 - z0;
                m1 += 0.5 * (z1 * z1 - z0 * z0);
                m2 += (z1 * z1 * z1 - z0 * z0 * z0) / 3.0;
            };
            double cur0 = iv[0].first, cur1 = iv[0].second;
            for (std::size_t k = 1; k < iv.size(); ++k) {
                if (iv[k].first <= cur1) {
                    cur1 = std::max(cur1, iv[k].second);
                } else {
                    add(cur0, cur1);
                    cur0 = iv[k].first;
                    cur1 = iv[k].second;
                }
            }
            add(cur0, cur1);
            const double xr = x - c0.x, yr = y - c0.y;
            s[0] += l;
            s[1] += xr * l;
            s[2] += yr * l;
            s[3] += m1;
            s[4] += xr * xr * l;
            s[5] += yr * yr * l;
            s[6] += m2;
            s[7] += xr * yr * l;
            s[8] += xr * m1;
            s[9] += yr * m1;
        }
    }
    for (double& v : s) v *= da;
    MassProperties mp;
    mp.volume_m3 = s[0];
    const Vec3 cr{s[1] / s[0], s[2] / s[0], s[3] / s[0]};
    mp.centroid_m = c0 + cr;
    // second moments about the centroid: C_ab = ∫ r_a r_b − V c_a c_b
    Mat3 c{};
    c[0][0] = s[4] - s[0] * cr.x * cr.x;
    c[1][1] = s[5] - s[0] * cr.y * cr.y;
    c[2][2] = s[6] - s[0] * cr.z * cr.z;
    c[0][1] = c[1][0] = s[7] - s[0] * cr.x * cr.y;
    c[0][2] = c[2][0] = s[8] - s[0] * cr.x * cr.z;
    c[1][2] = c[2][1] = s[9] - s[0] * cr.y * cr.z;
    const double tr = c[0][0] + c[1][1] + c[2][2];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) mp.inertia_m5[i][j] = (i == j ? tr : 0.0) - c[i][j];
    return mp;
}

SymmetricEigen symmetric_eigen(const Mat3& in) {
    Mat3 a = in;
    Mat3 v{};
    for (int i = 0; i < 3; ++i) v[i][i] = 1.0;
    for (int sweep = 0; sweep < 64; ++sweep) {
        const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if (off <= 1e-32 * diag) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0.0) continue;
                // Jacobi rotation annihilating a[p][q] (Golub & Van Loan, Matrix Computations §8.5)
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                const double cs = 1.0 / std::sqrt(t * t + 1.0), sn = t * cs;
                for (int k = 0; k < 3; ++k) {  // a ← a J
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = cs * akp - sn * akq;
                    a[k][q] = sn * akp + cs * akq;
                }
                for (int k = 0; k < 3; ++k) {  // a ← Jᵀ a
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = cs * apk - sn * aqk;
                    a[q][k] = sn * apk + cs * aqk;
                }
                for (int k = 0; k < 3; ++k) {  // v ← v J
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = cs * vkp - sn * vkq;
                    v[k][q] = sn * vkp + cs * vkq;
                }
            }
    }
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int i, int j) { return a[i][i] < a[j][j]; });
    SymmetricEigen e;
    for (int k = 0; k < 3; ++k) {
        e.values[k] = a[order[k]][order[k]];
        for (int r = 0; r < 3; ++r) e.vectors[r][k] = v[r][order[k]];
    }
    const Vec3 c0{e.vectors[0][0], e.vectors[1][0], e.vectors[2][0]}, c1{e.vectors[0][1], e.vectors[1][1], e.vectors[2][1]},
        c2{e.vectors[0][2], e.vectors[1][2], e.vectors[2][2]};
    if (dot(cross(c0, c1), c2) < 0.0)
        for (int r = 0; r < 3; ++r) e.vectors[r][2] = -e.vectors[r][2];
    return e;
}

double ClumpShape::min_radius_ratio() const {
    double r = 1e300;
    for (const ClumpSphere& s : members) r = std::min(r, s.radius_m);
    return members.empty() ? 0.5 : r;
}
double ClumpShape::max_radius_ratio() const {
    double r = 0.0;
    for (const ClumpSphere& s : members) r = std::max(r, s.radius_m);
    return members.empty() ? 0.5 : r;
}
double ClumpShape::extent_ratio() const {
    double r = 0.0;
    for (const ClumpSphere& s : members) r = std::max(r, norm(s.offset_m) + s.radius_m);
    return members.empty() ? 0.5 : r;
}

ClumpShape make_clump_shape(std::string name, const std::vector<ClumpSphere>& spheres, int n) {
    const MassProperties mp = union_mass_properties(spheres, n);
    // one rigid body: the overlap graph of the members must be connected
    const std::size_t m = spheres.size();
    std::vector<char> reached(m, 0);
    std::vector<std::size_t> stack{0};
    reached[0] = 1;
    while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (std::size_t j = 0; j < m; ++j)
            if (!reached[j] && norm(spheres[i].offset_m - spheres[j].offset_m) < spheres[i].radius_m + spheres[j].radius_m) {
                reached[j] = 1;
                stack.push_back(j);
            }
    }
    for (std::size_t j = 0; j < m; ++j)
        if (!reached[j])
            throw std::invalid_argument(fmt::format(
                "clump shape '{}': sphere {} does not overlap the others (members must form one connected body)", name, j));
    const SymmetricEigen e = symmetric_eigen(mp.inertia_m5);
    const double d = std::cbrt(6.0 * mp.volume_m3 / M_PI);
    ClumpShape s;
    s.name = std::move(name);
    for (const ClumpSphere& sp : spheres) {
        const Vec3 r = sp.offset_m - mp.centroid_m;
        // body coordinate k = eigenvector k · r
        Vec3 b;
        for (int k = 0; k < 3; ++k) b[k] = e.vectors[0][k] * r.x + e.vectors[1][k] * r.y + e.vectors[2][k] * r.z;
        s.members.push_back({b / d, sp.radius_m / d});
    }
    s.volume_m3 = mp.volume_m3 / (d * d * d);
    const double d5 = d * d * d * d * d;
    for (int k = 0; k < 3; ++k) s.principal_m5[k] = e.values[k] / d5;
    return s;
}

std::vector<ClumpSphere> pair_template(double ar) {
    if (!(ar >= 1.0 && ar < 2.0))
        throw std::invalid_argument(fmt::format("pair clump: aspect_ratio {} (expected 1 <= aspect_ratio < 2: the spheres must overlap)", ar));
    const double s = 2.0 * (ar - 1.0);
    return {{{-0.5 * s, 0, 0}, 1.0}, {{0.5 * s, 0, 0}, 1.0}};
}

std::vector<ClumpSphere> triplet_template(double ar) {
    if (!(ar >= 1.0 && ar < 3.0))
        throw std::invalid_argument(fmt::format("triplet clump: aspect_ratio {} (expected 1 <= aspect_ratio < 3: neighbours must overlap)", ar));
    const double s = ar - 1.0;
    return {{{-s, 0, 0}, 1.0}, {{0, 0, 0}, 1.0}, {{s, 0, 0}, 1.0}};
}

namespace {
/// Exact flow of T_k = L_k²/(2 I_k) for time t (see no_squish_free_rotation).
void rotate_about_body_axis(int k, double t, Quat& q, Vec3& L, const std::array<double, 3>& I) {
    const double phi = t * L[k] / I[k];
    // one sine and cosine of φ/2 serve both the quaternion and L (double-angle formulas)
    const double ch = std::cos(0.5 * phi), sh = std::sin(0.5 * phi);
    Quat r{ch, 0.0, 0.0, 0.0};
    (k == 0 ? r.x : k == 1 ? r.y : r.z) = sh;
    q = q * r;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    const double c = 1.0 - 2.0 * sh * sh, s = 2.0 * sh * ch;
    // rotate L by −φ about e_k: (L_a, L_b) ← (c L_a + s L_b, −s L_a + c L_b)
    const double la = L[a], lb = L[b];
    L[a] = c * la + s * lb;
    L[b] = -s * la + c * lb;
}
}  // namespace

void no_squish_free_rotation(Quat& q, Vec3& L, const std::array<double, 3>& I, double h) {
    rotate_about_body_axis(2, 0.5 * h, q, L, I);
    rotate_about_body_axis(1, 0.5 * h, q, L, I);
    rotate_about_body_axis(0, h, q, L, I);
    rotate_about_body_axis(1, 0.5 * h, q, L, I);
    rotate_about_body_axis(2, 0.5 * h, q, L, I);
    q = normalized(q);
}

Vec3 lab_angular_velocity(const Quat& q, const Vec3& L, const std::array<double, 3>& I) {
    return rotate(q, Vec3{L.x / I[0], L.y / I[1], L.z / I[2]});
}

}  // namespace tabor::dem
