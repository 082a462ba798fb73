// Tabor DEM — heap angle-of-repose readout (see readouts.hpp for the algorithm).
#include "tabor/scenarios/readouts.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <numbers>

namespace tabor::scenarios {

namespace {

struct SurfacePoint {
    double rho = 0.0;
    double z = 0.0;
};

struct LineFit {
    bool ok = false;
    double a = 0.0, b = 0.0;  // z = a + b rho
    double rms = 0.0;
    int n = 0;
    double rho_min = 0.0, rho_max = 0.0;
};

LineFit fit_line(const std::vector<SurfacePoint>& pts) {
    LineFit f;
    f.n = static_cast<int>(pts.size());
    if (f.n < 2) return f;
    double mx = 0.0, my = 0.0;
    for (const auto& p : pts) { mx += p.rho; my += p.z; }
    mx /= f.n; my /= f.n;
    double sxx = 0.0, sxy = 0.0;
    f.rho_min = pts.front().rho; f.rho_max = pts.front().rho;
    for (const auto& p : pts) {
        sxx += (p.rho - mx) * (p.rho - mx);
        sxy += (p.rho - mx) * (p.z - my);
        f.rho_min = std::min(f.rho_min, p.rho);
        f.rho_max = std::max(f.rho_max, p.rho);
    }
    if (!(sxx > 0.0)) return f;
    f.b = sxy / sxx;
    f.a = my - f.b * mx;
    double ss = 0.0;
    for (const auto& p : pts) { const double r = p.z - (f.a + f.b * p.rho); ss += r * r; }
    f.rms = std::sqrt(ss / f.n);
    f.ok = true;
    return f;
}

double median_of(std::vector<double> v) {
    const std::size_t n = v.size();
    std::nth_element(v.begin(), v.begin() + n / 2, v.end());
    double m = v[n / 2];
    if (n % 2 == 0) {
        const double lo = *std::max_element(v.begin(), v.begin() + n / 2);
        m = 0.5 * (m + lo);
    }
    return m;
}

/// touching[i]: particle i touches another particle (centre distance <= (1 + tol)(r_i + r_j)).
/// Uniform grid of cells one (1 + tol) × largest diameter wide: touching pairs lie in the same
/// or neighbouring cells. Non-finite or non-positive entries touch nothing.
std::vector<char> touching_flags(const std::vector<Vec3>& x, const std::vector<double>& r, double tol) {
    const std::size_t n = x.size();
    std::vector<char> touch(n, 0);
    double rmax = 0.0;
    Vec3 lo{1e300, 1e300, 1e300};
    std::vector<std::size_t> ok;
    ok.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_finite(x[i]) || !std::isfinite(r[i]) || r[i] <= 0.0) continue;
        ok.push_back(i);
        rmax = std::max(rmax, r[i]);
        lo = {std::min(lo.x, x[i].x), std::min(lo.y, x[i].y), std::min(lo.z, x[i].z)};
    }
    if (ok.size() < 2) return touch;
    const double cell = 2.0 * rmax * (1.0 + tol);
    struct Entry {
        std::int64_t key;
        std::size_t i;
    };
    auto cell_of = [&](const Vec3& p) {
        return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor((p.x - lo.x) / cell)),
                                           static_cast<std::int64_t>(std::floor((p.y - lo.y) / cell)),
                                           static_cast<std::int64_t>(std::floor((p.z - lo.z) / cell))};
    };
    constexpr std::int64_t kSpan = 1 << 20;  // cells per axis in the key (a heap is ~1e3 cells wide)
    auto key_of = [&](std::int64_t a, std::int64_t b, std::int64_t c) { return (a * kSpan + b) * kSpan + c; };
    std::vector<Entry> e;
    e.reserve(ok.size());
    for (std::size_t i : ok) {
        const auto c = cell_of(x[i]);
        e.push_back({key_of(c[0], c[1], c[2]), i});
    }
    std::sort(e.begin(), e.end(), [](const Entry& a, const Entry& b) { return a.key < b.key || (a.key == b.key && a.i < b.i); });
    for (std::size_t i : ok) {
        const auto c = cell_of(x[i]);
        for (int dx = -1; dx <= 1 && !touch[i]; ++dx)
            for (int dy = -1; dy <= 1 && !touch[i]; ++dy)
                for (int dz = -1; dz <= 1 && !touch[i]; ++dz) {
                    const std::int64_t k = key_of(c[0] + dx, c[1] + dy, c[2] + dz);
                    auto it = std::lower_bound(e.begin(), e.end(), k, [](const Entry& a, std::int64_t v) { return a.key < v; });
                    for (; it != e.end() && it->key == k; ++it) {
                        const std::size_t j = it->i;
                        if (j == i) continue;
                        const double reach = (1.0 + tol) * (r[i] + r[j]);
                        if (norm2(x[i] - x[j]) <= reach * reach) {
                            touch[i] = 1;
                            break;
                        }
                    }
                }
    }
    return touch;
}

}  // namespace

HeapReadout measure_heap(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                         double axis_x_m, double axis_y_m, double floor_z_m,
                         const HeapOptions& opt) {
    HeapReadout out;
    out.floor_z_m = floor_z_m;
    if (positions.size() != radii.size()) { out.reason = "positions and radii differ in size"; return out; }
    if (opt.sectors < 1) { out.reason = "sectors must be >= 1"; return out; }
    if (!(opt.fit_low_fraction >= 0.0 && opt.fit_low_fraction < opt.fit_high_fraction &&
          opt.fit_high_fraction <= 1.0)) {
        out.reason = "fit fractions must satisfy 0 <= low < high <= 1";
        return out;
    }

    // 1. Particle selection, polar coordinates.
    struct Polar { double rho, phi, top; };
    std::vector<Polar> pp;
    pp.reserve(positions.size());
    double rsum = 0.0, rho_max = 0.0, apex = -1e300;
    const std::vector<char> touch = opt.exclude_detached ? touching_flags(positions, radii, opt.touch_tolerance) : std::vector<char>{};
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const Vec3& p = positions[i];
        const double r = radii[i];
        if (!is_finite(p) || !std::isfinite(r) || r <= 0.0) continue;
        if (p.z > opt.max_centre_z_m) continue;
        const double dx = p.x - axis_x_m, dy = p.y - axis_y_m;
        const double rho = std::hypot(dx, dy);
        if (rho > opt.max_radius_m) continue;
        if (opt.exclude_detached && !touch[i]) {  // (touching is judged against all particles)
            ++out.detached_particles;
            continue;
        }
        double phi = std::atan2(dy, dx) - opt.sector_offset_rad;
        phi = std::fmod(phi, 2.0 * std::numbers::pi);
        if (phi < 0.0) phi += 2.0 * std::numbers::pi;
        pp.push_back({rho, phi, p.z + r});
        rsum += r;
        rho_max = std::max(rho_max, rho);
        apex = std::max(apex, p.z + r);
    }
    out.particles = pp.size();
    if (pp.empty()) { out.reason = "no particles"; return out; }
    const double w = opt.radial_bin_m > 0.0 ? opt.radial_bin_m : 2.0 * rsum / pp.size();
    out.radial_bin_m = w;
    out.apex_z_m = apex;

    // 2. Surface points: highest top per surface cell (sector, radial bin, azimuthal sub-cell).
    const int S = opt.sectors;
    const int nb = static_cast<int>(std::floor(rho_max / w)) + 1;
    const double dphi = 2.0 * std::numbers::pi / S;
    const double arc = opt.surface_cell_arc_m == 0.0 ? 3.0 * w : opt.surface_cell_arc_m;
    std::vector<int> nsub(static_cast<std::size_t>(nb), 1);
    std::vector<std::size_t> offset(static_cast<std::size_t>(nb) + 1, 0);
    for (int b = 0; b < nb; ++b) {
        if (arc > 0.0)
            nsub[static_cast<std::size_t>(b)] =
                std::max(1, static_cast<int>(std::lround(dphi * (b + 0.5) * w / arc)));
        offset[static_cast<std::size_t>(b) + 1] = offset[static_cast<std::size_t>(b)] +
                                                  static_cast<std::size_t>(nsub[static_cast<std::size_t>(b)]);
    }
    const std::size_t per_sector = offset[static_cast<std::size_t>(nb)];
    std::vector<int> best(static_cast<std::size_t>(S) * per_sector, -1);
    for (std::size_t k = 0; k < pp.size(); ++k) {
        const int s = std::clamp(static_cast<int>(pp[k].phi / dphi), 0, S - 1);
        const int b = std::min(nb - 1, static_cast<int>(pp[k].rho / w));
        const int ns = nsub[static_cast<std::size_t>(b)];
        const int sub = std::clamp(static_cast<int>((pp[k].phi - s * dphi) / dphi * ns), 0, ns - 1);
        int& slot = best[static_cast<std::size_t>(s) * per_sector + offset[static_cast<std::size_t>(b)] +
                         static_cast<std::size_t>(sub)];
        if (slot < 0 || pp[k].top > pp[static_cast<std::size_t>(slot)].top) slot = static_cast<int>(k);
    }
    std::vector<std::vector<SurfacePoint>> surf(static_cast<std::size_t>(S));
    std::vector<double> outer;
    for (int s = 0; s < S; ++s)
        for (std::size_t q = 0; q < per_sector; ++q) {
            const int k = best[static_cast<std::size_t>(s) * per_sector + q];
            if (k < 0) continue;
            const SurfacePoint sp{pp[static_cast<std::size_t>(k)].rho, pp[static_cast<std::size_t>(k)].top};
            surf[static_cast<std::size_t>(s)].push_back(sp);
            if (sp.rho >= opt.base_outer_fraction * rho_max) outer.push_back(sp.z);
        }

    // 3. Base level and heap height.
    if (opt.base_level_m) {
        out.base_level_m = *opt.base_level_m;
    } else if (outer.size() >= 3) {
        out.base_level_m = median_of(outer);
        out.base_level_estimated = true;
    } else {
        out.base_level_m = floor_z_m;
        out.base_level_estimated = true;
    }
    const double base = out.base_level_m;
    const double H = apex - base;
    out.heap_height_m = H;
    if (!(H > 0.0)) { out.reason = "no heap above the base level"; return out; }
    const double z_lo = base + opt.fit_low_fraction * H;
    const double z_hi = base + opt.fit_high_fraction * H;

    // 4. Per-sector fits.
    double sum_ang = 0.0, sum_rad = 0.0, pooled_ss = 0.0;
    int pooled_n = 0;
    std::vector<double> angles;
    for (int s = 0; s < S; ++s) {
        HeapSector sec;
        sec.azimuth_start_rad = opt.sector_offset_rad + s * dphi;
        sec.azimuth_end_rad = opt.sector_offset_rad + (s + 1) * dphi;
        const auto& pts = surf[static_cast<std::size_t>(s)];
        std::vector<SurfacePoint> sel;
        for (const auto& p : pts)
            if (p.z >= z_lo && p.z <= z_hi) sel.push_back(p);
        LineFit f = fit_line(sel);
        for (int refine = 0; refine < 2 && f.ok && f.b < 0.0; ++refine) {
            const double r_in = (z_hi - f.a) / f.b, r_out = (z_lo - f.a) / f.b;
            sel.clear();
            for (const auto& p : pts)
                if (p.rho >= r_in && p.rho <= r_out) sel.push_back(p);
            f = fit_line(sel);
        }
        sec.fit_points = f.n;
        if (!f.ok || f.n < opt.min_fit_points) {
            sec.reason = "too few surface points in the fit range";
        } else if (!(f.b < 0.0)) {
            sec.reason = "flank slope not negative";
        } else {
            sec.valid = true;
            sec.slope = f.b;
            sec.intercept_m = f.a;
            sec.angle_deg = std::atan(-f.b) * 180.0 / std::numbers::pi;
            sec.base_radius_m = (base - f.a) / f.b;
            sec.rms_residual_m = f.rms;
            sec.fit_rho_min_m = f.rho_min;
            sec.fit_rho_max_m = f.rho_max;
            angles.push_back(sec.angle_deg);
            sum_ang += sec.angle_deg;
            sum_rad += sec.base_radius_m;
            pooled_ss += f.rms * f.rms * f.n;
            pooled_n += f.n;
        }
        out.sectors.push_back(sec);
    }

    // 5. Statistics over sectors.
    const int nv = static_cast<int>(angles.size());
    out.valid_sectors = nv;
    if (nv > 0) {
        out.angle_of_repose_deg = sum_ang / nv;
        out.heap_base_radius_m = sum_rad / nv;
        out.fit_rms_residual_m = std::sqrt(pooled_ss / pooled_n);
        if (nv > 1) {
            double ss = 0.0;
            for (double a : angles) ss += (a - out.angle_of_repose_deg) * (a - out.angle_of_repose_deg);
            out.angle_of_repose_std_deg = std::sqrt(ss / (nv - 1));
        }
    }
    if (nv < 2) { out.reason = "fewer than 2 valid sectors"; return out; }
    out.ok = true;
    return out;
}

}  // namespace tabor::scenarios
