#include "tabor/dem/factory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

namespace tabor::dem {

double Region::volume() const {
    if (kind == Kind::box) return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    return M_PI * radius_m * radius_m * height_m;
}

bool Region::contains_sphere(const Vec3& x, double r) const {
    if (kind == Kind::box) {
        for (int k = 0; k < 3; ++k)
            if (!wraps[k] && (x[k] - r < lo[k] || x[k] + r > hi[k])) return false;
        for (int k = 0; k < 3; ++k)
            if (wraps[k] && (x[k] < lo[k] || x[k] >= hi[k])) return false;
        return true;
    }
    const double dx = x.x - base_centre.x, dy = x.y - base_centre.y;
    return std::sqrt(dx * dx + dy * dy) + r <= radius_m && x.z - r >= base_centre.z && x.z + r <= base_centre.z + height_m;
}

bool Region::sample_centre(std::mt19937_64& rng, double r, Vec3& out) const {
    auto u = [&rng] { return uniform_open01(rng); };
    if (kind == Kind::box) {
        Vec3 a = lo, b = hi;
        for (int k = 0; k < 3; ++k)
            if (!wraps[k]) { a[k] += r; b[k] -= r; }
        if (a.x > b.x || a.y > b.y || a.z > b.z) return false;
        out = {a.x + (b.x - a.x) * u(), a.y + (b.y - a.y) * u(), a.z + (b.z - a.z) * u()};
        return true;
    }
    const double rr = radius_m - r, h = height_m - 2 * r;
    if (rr < 0.0 || h < 0.0) return false;
    const double rho = rr * std::sqrt(u()), phi = 2.0 * M_PI * u();
    out = {base_centre.x + rho * std::cos(phi), base_centre.y + rho * std::sin(phi), base_centre.z + r + h * u()};
    return true;
}

void Region::bounds(Vec3& l, Vec3& h) const {
    if (kind == Kind::box) { l = lo; h = hi; return; }
    l = base_centre - Vec3{radius_m, radius_m, 0.0};
    h = base_centre + Vec3{radius_m, radius_m, height_m};
}

namespace {

/// Grid of the particles near a region, for overlap checks while placing. A dense array of cells
/// over the region's bounds (± one largest diameter) with a linked list a cell; a hash map where
/// that array would exceed kMaxDenseCells. A dynamic factory builds one each step it owes a
/// particle and may try max_attempts placements in a crowded region, so the lookups are its
/// cost (a hash map took half the quick heap's wall time in a profile). Both answer
/// every query alike: a cell outside the array holds no sphere, since only spheres inside the
/// bounds are inserted.
class PlacementGrid {
public:
    static constexpr std::size_t kMaxDenseCells = std::size_t{1} << 22;
    PlacementGrid(const Simulation& sim, const Region& region, double rmax) : sim_(sim) {
        region.bounds(lo_, hi_);
        cell_ = std::max(2.0 * rmax, 1e-12);
        const Vec3 m{2 * rmax, 2 * rmax, 2 * rmax};
        lo_ -= m;
        hi_ += m;
        double cells = 1.0;
        for (int k = 0; k < 3; ++k) {
            const double c = std::floor((hi_[k] - lo_[k]) / cell_) + 1.0;
            dims_[k] = c >= 1.0 && c < 1e7 ? static_cast<long>(c) : 0;
            cells *= c;
        }
        dense_ = dims_[0] > 0 && dims_[1] > 0 && dims_[2] > 0 && cells <= static_cast<double>(kMaxDenseCells);
        if (dense_) head_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), -1);
        for (std::size_t i = 0; i < sim.particles.size(); ++i) {
            const Vec3& x = sim.particles.x[i];
            if (x.x < lo_.x || x.y < lo_.y || x.z < lo_.z || x.x > hi_.x || x.y > hi_.y || x.z > hi_.z) continue;
            insert(x, sim.particles.radius_m[i]);
        }
    }
    /// No overlap with any sphere, periodic images included.
    bool free(const Vec3& x, double r) const {
        const Domain& d = sim_.domain;
        double shifts[3][3];
        int ns[3];
        for (int k = 0; k < 3; ++k) {
            ns[k] = 1;
            shifts[k][0] = 0.0;
            if (!d.periodic[k]) continue;
            if (x[k] - d.lo[k] < 2.0 * cell_) shifts[k][ns[k]++] = d.length(k);
            if (d.hi[k] - x[k] < 2.0 * cell_) shifts[k][ns[k]++] = -d.length(k);
        }
        for (int a = 0; a < ns[0]; ++a)
            for (int b = 0; b < ns[1]; ++b)
                for (int c = 0; c < ns[2]; ++c)
                    if (!free_at(x + Vec3{shifts[0][a], shifts[1][b], shifts[2][c]}, r)) return false;
        return true;
    }
    bool free_at(const Vec3& x, double r) const {
        const long ci = key_coord(x.x - lo_.x), cj = key_coord(x.y - lo_.y), ck = key_coord(x.z - lo_.z);
        auto clear_of = [&](std::size_t s) {
            const double rr = r + spheres_[s].second;
            return !(norm2(spheres_[s].first - x) < rr * rr);
        };
        if (dense_) {
            for (long a = std::max(ci - 1, 0L); a <= std::min(ci + 1, dims_[0] - 1); ++a)
                for (long b = std::max(cj - 1, 0L); b <= std::min(cj + 1, dims_[1] - 1); ++b)
                    for (long c = std::max(ck - 1, 0L); c <= std::min(ck + 1, dims_[2] - 1); ++c)
                        for (std::int64_t s = head_[dense_index(a, b, c)]; s >= 0; s = next_[static_cast<std::size_t>(s)])
                            if (!clear_of(static_cast<std::size_t>(s))) return false;
            for (std::size_t s : outside_)
                if (!clear_of(s)) return false;
            return true;
        }
        for (long a = ci - 1; a <= ci + 1; ++a)
            for (long b = cj - 1; b <= cj + 1; ++b)
                for (long c = ck - 1; c <= ck + 1; ++c) {
                    auto it = cells_.find(key(a, b, c));
                    if (it == cells_.end()) continue;
                    for (std::size_t s : it->second)
                        if (!clear_of(s)) return false;
                }
        return true;
    }
    void insert(const Vec3& x, double r) {
        spheres_.emplace_back(x, r);
        const std::size_t s = spheres_.size() - 1;
        const long a = key_coord(x.x - lo_.x), b = key_coord(x.y - lo_.y), c = key_coord(x.z - lo_.z);
        if (dense_) {
            next_.push_back(-1);
            if (a < 0 || b < 0 || c < 0 || a >= dims_[0] || b >= dims_[1] || c >= dims_[2]) {
                outside_.push_back(s);  // (not expected: placements lie in the region) checked always
                return;
            }
            std::int64_t& h = head_[dense_index(a, b, c)];
            next_[s] = h;
            h = static_cast<std::int64_t>(s);
            return;
        }
        cells_[key(a, b, c)].push_back(s);
    }

private:
    long key_coord(double d) const {
        // clamped before the cast: a coordinate of a huge domain must not overflow long
        const double c = std::floor(d / cell_);
        return c > 1e15 ? 1000000000000000L : c < -1e15 ? -1000000000000000L : static_cast<long>(c);
    }
    std::size_t dense_index(long a, long b, long c) const {
        return static_cast<std::size_t>((c * dims_[1] + b) * dims_[0] + a);
    }
    static std::uint64_t key(long a, long b, long c) {
        return (static_cast<std::uint64_t>(a + (1 << 20)) << 42) ^ (static_cast<std::uint64_t>(b + (1 << 20)) << 21) ^
               static_cast<std::uint64_t>(c + (1 << 20));
    }
    const Simulation& sim_;
    Vec3 lo_, hi_;
    double cell_;
    long dims_[3] = {0, 0, 0};
    bool dense_ = false;
    std::vector<std::int64_t> head_, next_;  // dense: first sphere of a cell, next sphere in its cell (-1: none)
    std::vector<std::size_t> outside_;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
    std::vector<std::pair<Vec3, double>> spheres_;
};

bool clear_of_walls(const Simulation& sim, const Vec3& x, double r) {
    std::vector<SurfaceContact> sc;
    for (const auto& g : sim.geometries) {
        sc.clear();
        g->contacts(x, r, sc);
        if (!sc.empty()) return false;
    }
    return true;
}

/// Try once to place a clump of volume-equivalent diameter d with a fresh random orientation:
/// a centre drawn so that the clump's bounding sphere lies in the region, every member clear of
/// the other particles and the walls. Adds it on success.
bool try_place_clump(Simulation& sim, const Factory& f, PlacementGrid& grid, std::mt19937_64& rng, double d) {
    const Species& sp = sim.species[static_cast<std::size_t>(f.species)];
    Vec3 x;
    if (!f.region.sample_centre(rng, d * sp.shape.extent_ratio(), x)) return false;
    const Quat q = random_orientation(rng);
    for (const ClumpSphere& m : sp.shape.members) {
        Vec3 xm = x + rotate(q, d * m.offset_m);
        sim.domain.wrap(xm);
        if (!grid.free(xm, d * m.radius_m) || !clear_of_walls(sim, xm, d * m.radius_m)) return false;
    }
    const std::size_t k = sim.add_clump(f.species, d, x, q, f.initial_velocity_m_s);
    const Clump& c = sim.clumps[k];
    for (std::uint32_t i = c.first; i < c.first + c.count; ++i) grid.insert(sim.particles.x[i], sim.particles.radius_m[i]);
    return true;
}

bool target_reached(const Factory& f, const Simulation& sim) {
    if (f.target_count > 0) return f.created >= f.target_count;
    if (f.target_mass_kg > 0.0) return f.created_mass_kg >= f.target_mass_kg;
    const double solid = f.created_mass_kg / sim.species[static_cast<std::size_t>(f.species)].material.density_kg_m3;
    return solid >= f.target_solid_fraction * f.region.volume();
}

}  // namespace

void run_static_factory(Simulation& sim, Factory& f, std::mt19937_64& rng) {
    const Species& sp = sim.species.at(static_cast<std::size_t>(f.species));
    const double density = sp.material.density_kg_m3;
    PlacementGrid grid(sim, f.region, 0.5 * sp.size.max_diameter());
    while (!target_reached(f, sim)) {
        const double d = sp.size.sample_diameter(rng);
        const double r = 0.5 * d;
        bool placed = false;
        for (int a = 0; a < f.max_attempts && !placed; ++a) {
            if (sp.shape.is_clump()) {
                if (!try_place_clump(sim, f, grid, rng, d)) continue;
                ++f.created;
                f.created_mass_kg += density * (4.0 / 3.0) * M_PI * r * r * r;  // d is the volume-equivalent diameter
                placed = true;
                continue;
            }
            Vec3 x;
            if (!f.region.sample_centre(rng, r, x)) break;
            if (!grid.free(x, r) || !clear_of_walls(sim, x, r)) continue;
            sim.add_particle(f.species, r, x, f.initial_velocity_m_s);
            grid.insert(x, r);
            ++f.created;
            f.created_mass_kg += density * (4.0 / 3.0) * M_PI * r * r * r;
            placed = true;
        }
        if (!placed) {
            const double solid = f.created_mass_kg / density / f.region.volume();
            throw std::runtime_error(fmt::format(
                "factory '{}': cannot place particle {} (diameter {:.4g} m) without overlap after {} attempts; placed {} "
                "particles, {:.4g} kg, solid fraction {:.3f} of the region (random non-overlapping fills jam near 0.3–0.38). "
                "Enlarge the region, lower the target, or fill in stages.",
                f.name, f.created + 1, d, f.max_attempts, f.created, f.created_mass_kg, solid));
        }
    }
    f.done = true;
}

std::size_t run_dynamic_factory(Simulation& sim, Factory& f, std::mt19937_64& rng, double dt) {
    if (f.done) return 0;
    if (target_reached(f, sim)) { f.done = true; return 0; }
    const Species& sp = sim.species.at(static_cast<std::size_t>(f.species));
    const double density = sp.material.density_kg_m3;
    f.owed += (f.rate_per_s > 0.0 ? f.rate_per_s : f.mass_rate_kg_s) * dt;
    std::size_t made = 0;
    std::optional<PlacementGrid> grid;
    while (!f.done) {
        if (f.pending_diameter_m <= 0.0) f.pending_diameter_m = sp.size.sample_diameter(rng);
        const double r = 0.5 * f.pending_diameter_m;
        const double m = density * (4.0 / 3.0) * M_PI * r * r * r;
        const double cost = f.rate_per_s > 0.0 ? 1.0 : m;
        if (f.owed < cost) break;
        if (!grid) grid.emplace(sim, f.region, 0.5 * sp.size.max_diameter());
        bool placed = false;
        for (int a = 0; a < f.max_attempts && !placed; ++a) {
            if (sp.shape.is_clump()) {
                placed = try_place_clump(sim, f, *grid, rng, f.pending_diameter_m);
                continue;
            }
            Vec3 x;
            if (!f.region.sample_centre(rng, r, x)) break;
            if (!grid->free(x, r) || !clear_of_walls(sim, x, r)) continue;
            sim.add_particle(f.species, r, x, f.initial_velocity_m_s);
            grid->insert(x, r);
            placed = true;
        }
        if (!placed) break;  // region crowded: try again next step with the same particle
        ++f.created;
        ++made;
        f.created_mass_kg += m;
        f.owed -= cost;
        f.pending_diameter_m = 0.0;
        if (target_reached(f, sim)) f.done = true;
    }
    // do not let a blocked region accumulate an unbounded backlog
    f.owed = std::min(f.owed, 64.0 * (f.rate_per_s > 0.0 ? 1.0 : density * std::pow(sp.size.max_diameter(), 3)));
    return made;
}

}  // namespace tabor::dem
