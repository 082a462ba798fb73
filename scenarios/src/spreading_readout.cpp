// Tabor DEM — spreading layer metrics (see readouts.hpp).
#include "tabor/scenarios/readouts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace tabor::scenarios {

namespace {

/// Gauss-Legendre nodes and weights on [0, 1] for n points (Newton on P_n), cached.
const std::vector<std::array<double, 2>>& gauss_legendre01(int n) {
    static std::array<std::vector<std::array<double, 2>>, 17> cache;
    n = std::clamp(n, 1, 16);
    auto& rule = cache[static_cast<std::size_t>(n)];
    if (!rule.empty()) return rule;
    for (int i = 1; i <= n; ++i) {
        double t = std::cos(std::numbers::pi * (i - 0.25) / (n + 0.5));
        double dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = t;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
                p0 = p1; p1 = p2;
            }
            if (n == 1) { p1 = t; p0 = 1.0; }
            dp = n * (t * p1 - p0) / (t * t - 1.0);
            const double dt = p1 / dp;
            t -= dt;
            if (std::abs(dt) < 1e-16) break;
        }
        const double w = 2.0 / ((1.0 - t * t) * dp * dp);
        rule.push_back({0.5 * (1.0 + t), 0.5 * w});
    }
    return rule;
}

/// ∫ sqrt(rho^2 - u^2) du.
double chord_primitive(double u, double rho) {
    const double s = std::sqrt(std::max(0.0, rho * rho - u * u));
    const double q = std::clamp(u / rho, -1.0, 1.0);
    return 0.5 * (u * s + rho * rho * std::asin(q));
}

double dist_point_rect(double cx, double cy, double x0, double x1, double y0, double y1) {
    const double dx = std::max({x0 - cx, 0.0, cx - x1});
    const double dy = std::max({y0 - cy, 0.0, cy - y1});
    return std::hypot(dx, dy);
}

}  // namespace

double sphere_slab_volume(double zc, double r, double z0, double z1) {
    const double a = std::max(z0 - zc, -r), b = std::min(z1 - zc, r);
    if (!(b > a)) return 0.0;
    return std::numbers::pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
}

double disc_rectangle_area(double cx, double cy, double rho, double x0, double x1, double y0,
                           double y1) {
    if (!(rho > 0.0)) return 0.0;
    const double a0 = x0 - cx, a1 = x1 - cx, b0 = y0 - cy, b1 = y1 - cy;
    const double u0 = std::max(a0, -rho), u1 = std::min(a1, rho);
    if (!(u1 > u0) || b0 >= rho || b1 <= -rho || !(b1 > b0)) return 0.0;
    std::array<double, 6> bp{};
    int nbp = 0;
    bp[static_cast<std::size_t>(nbp++)] = u0;
    for (double c : {b0, b1}) {
        if (std::abs(c) < rho) {
            const double t = std::sqrt(rho * rho - c * c);
            for (double u : {-t, t})
                if (u > u0 && u < u1) bp[static_cast<std::size_t>(nbp++)] = u;
        }
    }
    bp[static_cast<std::size_t>(nbp++)] = u1;
    // insertion sort of at most 6 break points (std::sort here trips GCC 12's -Warray-bounds)
    for (int i = 1; i < nbp; ++i)
        for (int j = i; j > 0 && bp[static_cast<std::size_t>(j - 1)] > bp[static_cast<std::size_t>(j)]; --j)
            std::swap(bp[static_cast<std::size_t>(j - 1)], bp[static_cast<std::size_t>(j)]);
    double area = 0.0;
    for (int k = 0; k + 1 < nbp; ++k) {
        const double p = bp[static_cast<std::size_t>(k)], q = bp[static_cast<std::size_t>(k + 1)];
        if (!(q > p)) continue;
        const double m = 0.5 * (p + q);
        const double s = std::sqrt(std::max(0.0, rho * rho - m * m));
        const bool upper_const = b1 < s, lower_const = b0 > -s;
        const double up_mid = upper_const ? b1 : s, lo_mid = lower_const ? b0 : -s;
        if (!(up_mid > lo_mid)) continue;
        const double chord = chord_primitive(q, rho) - chord_primitive(p, rho);
        const double up = upper_const ? b1 * (q - p) : chord;
        const double lo = lower_const ? b0 * (q - p) : -chord;
        area += up - lo;
    }
    return std::max(0.0, area);
}

double sphere_box_volume(const Vec3& c, double r, double x0, double x1, double y0, double y1,
                         double z0, double z1, int quadrature_points) {
    if (!(r > 0.0)) return 0.0;
    const double zlo = std::max(z0, c.z - r), zhi = std::min(z1, c.z + r);
    if (!(zhi > zlo)) return 0.0;
    if (dist_point_rect(c.x, c.y, x0, x1, y0, y1) >= r) return 0.0;
    if (c.x - r >= x0 && c.x + r <= x1 && c.y - r >= y0 && c.y + r <= y1)
        return sphere_slab_volume(c.z, r, z0, z1);
    // Heights where the section radius equals an edge-line or corner distance.
    std::array<double, 20> zs{};
    int nz = 0;
    zs[static_cast<std::size_t>(nz++)] = zlo;
    const double ex[2] = {std::abs(c.x - x0), std::abs(c.x - x1)};
    const double ey[2] = {std::abs(c.y - y0), std::abs(c.y - y1)};
    std::array<double, 8> D{ex[0], ex[1], ey[0], ey[1], std::hypot(ex[0], ey[0]),
                            std::hypot(ex[0], ey[1]), std::hypot(ex[1], ey[0]),
                            std::hypot(ex[1], ey[1])};
    for (double d : D) {
        if (d < r) {
            const double t = std::sqrt(r * r - d * d);
            for (double z : {c.z - t, c.z + t})
                if (z > zlo && z < zhi) zs[static_cast<std::size_t>(nz++)] = z;
        }
    }
    zs[static_cast<std::size_t>(nz++)] = zhi;
    std::sort(zs.begin(), zs.begin() + nz);
    const auto& rule = gauss_legendre01(quadrature_points);
    double vol = 0.0;
    for (int k = 0; k + 1 < nz; ++k) {
        const double a = zs[static_cast<std::size_t>(k)], b = zs[static_cast<std::size_t>(k + 1)];
        if (!(b > a)) continue;
        // Smoothstep substitution z = a + (b - a)(3t^2 - 2t^3): the (z - z_k)^(3/2) behaviour of
        // the section area at the split heights becomes analytic in t.
        double acc = 0.0;
        for (const auto& [t, w] : rule) {
            const double z = a + (b - a) * t * t * (3.0 - 2.0 * t);
            const double jac = (b - a) * 6.0 * t * (1.0 - t);
            const double rho = std::sqrt(std::max(0.0, r * r - (z - c.z) * (z - c.z)));
            acc += w * jac * disc_rectangle_area(c.x, c.y, rho, x0, x1, y0, y1);
        }
        vol += acc;
    }
    return vol;
}

SpreadingReadout measure_spreading(const std::vector<Vec3>& positions,
                                   const std::vector<double>& radii,
                                   const SpreadingRegion& reg, const SpreadingOptions& opt,
                                   const std::vector<double>* volume_weights) {
    SpreadingReadout out;
    const double Lx = reg.x_max_m - reg.x_min_m, Ly = reg.y_max_m - reg.y_min_m;
    const double T = reg.layer_thickness_m;
    if (positions.size() != radii.size()) { out.reason = "positions and radii differ in size"; return out; }
    if (volume_weights && volume_weights->size() != radii.size()) { out.reason = "volume weights and radii differ in size"; return out; }
    if (!(Lx > 0.0 && Ly > 0.0)) { out.reason = "empty build-plate region"; return out; }
    if (!(T > 0.0)) { out.reason = "layer thickness must be > 0"; return out; }
    if (!(opt.cell_size_m > 0.0)) { out.reason = "cell size must be > 0"; return out; }
    const int nx = std::max(1, static_cast<int>(std::lround(Lx / opt.cell_size_m)));
    const int ny = std::max(1, static_cast<int>(std::lround(Ly / opt.cell_size_m)));
    const double dx = Lx / nx, dy = Ly / ny;
    out.nx = nx; out.ny = ny; out.cell_dx_m = dx; out.cell_dy_m = dy;
    const std::size_t nc = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    out.cell_solid_volume_m3.assign(nc, 0.0);
    out.cell_surface_height_m.assign(nc, 0.0);
    const double z0 = reg.z_plate_m, z1 = reg.z_plate_m + T;

    for (std::size_t p = 0; p < positions.size(); ++p) {
        const Vec3 c = positions[p];
        const double r = radii[p];
        if (!is_finite(c) || !(r > 0.0)) continue;
        if (c.z + r <= z0) continue;  // entirely below the plate
        long ixa = static_cast<long>(std::floor((c.x - r - reg.x_min_m) / dx));
        long ixb = static_cast<long>(std::floor((c.x + r - reg.x_min_m) / dx));
        long iya = static_cast<long>(std::floor((c.y - r - reg.y_min_m) / dy));
        long iyb = static_cast<long>(std::floor((c.y + r - reg.y_min_m) / dy));
        if (!opt.periodic_x) { ixa = std::max(ixa, 0L); ixb = std::min(ixb, static_cast<long>(nx) - 1); }
        if (!opt.periodic_y) { iya = std::max(iya, 0L); iyb = std::min(iyb, static_cast<long>(ny) - 1); }
        bool touched = false;
        for (long iy = iya; iy <= iyb; ++iy) {
            const double ry0 = reg.y_min_m + iy * dy, ry1 = ry0 + dy;
            const long jy = ((iy % ny) + ny) % ny;
            for (long ix = ixa; ix <= ixb; ++ix) {
                const double rx0 = reg.x_min_m + ix * dx, rx1 = rx0 + dx;
                const long jx = ((ix % nx) + nx) % nx;
                const std::size_t cell = static_cast<std::size_t>(jx + nx * jy);
                const double d = dist_point_rect(c.x, c.y, rx0, rx1, ry0, ry1);
                if (d >= r) continue;
                const double top = c.z + std::sqrt(r * r - d * d) - z0;
                out.cell_surface_height_m[cell] = std::max(out.cell_surface_height_m[cell], top);
                const double v = sphere_box_volume(c, r, rx0, rx1, ry0, ry1, z0, z1, opt.quadrature_points);
                if (v > 0.0) {
                    out.cell_solid_volume_m3[cell] += volume_weights ? v * (*volume_weights)[p] : v;
                    touched = true;
                }
            }
        }
        if (touched) ++out.particles_touching;
    }

    // Per-cell fractions, coverage, roughness.
    const double cell_vol = dx * dy * T;
    out.cell_packing_fraction.resize(nc);
    out.cell_covered.assign(nc, 0);
    double sum = 0.0, sum_cov = 0.0, hsum = 0.0;
    int ncov = 0;
    for (std::size_t k = 0; k < nc; ++k) {
        const double phi = out.cell_solid_volume_m3[k] / cell_vol;
        out.cell_packing_fraction[k] = phi;
        out.layer_solid_volume_m3 += out.cell_solid_volume_m3[k];
        sum += phi;
        if (phi >= opt.coverage_min_packing) {
            out.cell_covered[k] = 1;
            ++ncov;
            sum_cov += phi;
            hsum += out.cell_surface_height_m[k];
        }
    }
    out.packing_fraction_mean = sum / static_cast<double>(nc);
    double ss = 0.0;
    for (double phi : out.cell_packing_fraction)
        ss += (phi - out.packing_fraction_mean) * (phi - out.packing_fraction_mean);
    out.packing_fraction_std = std::sqrt(ss / static_cast<double>(nc));
    out.coverage = static_cast<double>(ncov) / static_cast<double>(nc);
    if (ncov > 0) {
        out.packing_fraction_mean_covered = sum_cov / ncov;
        out.surface_height_mean_m = hsum / ncov;
        double ra = 0.0, sq = 0.0;
        for (std::size_t k = 0; k < nc; ++k) {
            if (!out.cell_covered[k]) continue;
            const double e = out.cell_surface_height_m[k] - out.surface_height_mean_m;
            ra += std::abs(e);
            sq += e * e;
        }
        out.roughness_ra_m = ra / ncov;
        out.roughness_sq_m = std::sqrt(sq / ncov);
    }

    // Empty patches: 4-connected components of uncovered cells (flood fill).
    std::vector<std::uint8_t> seen(nc, 0);
    std::vector<std::size_t> stack;
    const double cell_area = dx * dy;
    for (std::size_t k0 = 0; k0 < nc; ++k0) {
        if (out.cell_covered[k0] || seen[k0]) continue;
        std::size_t count = 0;
        stack.push_back(k0);
        seen[k0] = 1;
        while (!stack.empty()) {
            const std::size_t k = stack.back();
            stack.pop_back();
            ++count;
            const int ix = static_cast<int>(k % static_cast<std::size_t>(nx));
            const int iy = static_cast<int>(k / static_cast<std::size_t>(nx));
            const int nbr[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
            for (const auto& q : nbr) {
                int jx = q[0], jy = q[1];
                if (jx < 0 || jx >= nx) { if (!opt.periodic_x) continue; jx = (jx + nx) % nx; }
                if (jy < 0 || jy >= ny) { if (!opt.periodic_y) continue; jy = (jy + ny) % ny; }
                const std::size_t kk = static_cast<std::size_t>(jx + nx * jy);
                if (out.cell_covered[kk] || seen[kk]) continue;
                seen[kk] = 1;
                stack.push_back(kk);
            }
        }
        out.empty_patch_areas_m2.push_back(static_cast<double>(count) * cell_area);
    }
    std::sort(out.empty_patch_areas_m2.begin(), out.empty_patch_areas_m2.end(), std::greater<>());
    out.empty_patch_count = static_cast<int>(out.empty_patch_areas_m2.size());
    if (out.empty_patch_count > 0) {
        out.empty_patch_largest_area_m2 = out.empty_patch_areas_m2.front();
        double a = 0.0;
        for (double v : out.empty_patch_areas_m2) a += v;
        out.empty_patch_mean_area_m2 = a / out.empty_patch_count;
    }

    out.deposited_mass_kg = opt.solid_density_kg_m3 * out.layer_solid_volume_m3;
    out.nominal_layer_mass_kg = opt.solid_density_kg_m3 * Lx * Ly * T * opt.reference_packing_fraction;
    out.deposited_mass_ratio =
        out.nominal_layer_mass_kg > 0.0 ? out.deposited_mass_kg / out.nominal_layer_mass_kg : 0.0;
    out.ok = true;
    return out;
}

}  // namespace tabor::scenarios
