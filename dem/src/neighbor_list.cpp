#include "tabor/dem/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "simulation_internal.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tabor::dem {

namespace {
struct Grid {
    int n[3] = {1, 1, 1};
    double cell[3] = {1, 1, 1};
    Vec3 lo{};
    int index(int a, int b, int c) const { return (c * n[1] + b) * n[0] + a; }
};

int clamp_cell(double x, double lo, double h, int n) {
    // clamped as a double first: a position far outside the grid (or NaN) must not overflow int
    const double c = std::floor((x - lo) / h);
    if (!(c > 0.0)) return 0;
    return c >= static_cast<double>(n - 1) ? n - 1 : static_cast<int>(c);
}
}  // namespace

void NeighborList::build(const Particles& p, const Domain& d, double range_m, double skin_m) {
    const std::size_t np = p.size();
    skin_ = skin_m;
    ++builds_;

    double rmax = 0.0;
    for (double r : p.radius_m) rmax = std::max(rmax, r);
    const double cutoff = 2.0 * rmax + range_m + skin_m;

    // ---- cell grid over the domain ----------------------------------------------------------
    Grid g;
    g.lo = d.lo;
    constexpr int max_cells = 1 << 22;
    for (int k = 0; k < 3; ++k) {
        const double len = d.length(k);
        // at most 1024 cells per axis, decided before the cast (len / cutoff can exceed any int)
        const double cells = std::floor(len / std::max(cutoff, 1e-300));
        const int nc = cells >= 1024.0 ? 1024 : std::max(1, static_cast<int>(cells));
        g.n[k] = nc;
        g.cell[k] = len / nc;
    }
    while (static_cast<long>(g.n[0]) * g.n[1] * g.n[2] > max_cells)
        for (int k = 0; k < 3; ++k) { g.n[k] = std::max(1, g.n[k] / 2); g.cell[k] = d.length(k) / g.n[k]; }
    const int ncell = g.n[0] * g.n[1] * g.n[2];

    cell_of_.resize(np);
    cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
    for (std::size_t i = 0; i < np; ++i) {
        const Vec3& x = p.x[i];
        const int a = clamp_cell(x.x, g.lo.x, g.cell[0], g.n[0]);
        const int b = clamp_cell(x.y, g.lo.y, g.cell[1], g.n[1]);
        const int c = clamp_cell(x.z, g.lo.z, g.cell[2], g.n[2]);
        cell_of_[i] = static_cast<std::uint32_t>(g.index(a, b, c));
        ++cell_start_[cell_of_[i] + 1];
    }
    for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_items_.resize(np);
    {
        std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
        for (std::size_t i = 0; i < np; ++i) cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }

    // ---- candidate pairs, per thread over contiguous particle ranges ------------------------
    int nthreads = 1;
#ifdef _OPENMP
    if (np > 512) nthreads = omp_get_max_threads();  // small systems: one thread (region overhead)
#endif
    std::vector<std::vector<std::uint32_t>> bi(nthreads), bj(nthreads);
#pragma omp parallel num_threads(nthreads)
    {
        int t = 0;
#ifdef _OPENMP
        t = omp_get_thread_num();
#endif
        auto& li = bi[t];
        auto& lj = bj[t];
        std::vector<std::uint32_t> js;
        std::array<int, 27> ncells{};
#pragma omp for schedule(static)
        for (long ii = 0; ii < static_cast<long>(np); ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const int c = static_cast<int>(cell_of_[i]);
            const int ca = c % g.n[0], cb = (c / g.n[0]) % g.n[1], cc = c / (g.n[0] * g.n[1]);
            int m = 0;
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int q[3] = {ca + dx, cb + dy, cc + dz};
                        bool ok = true;
                        for (int k = 0; k < 3; ++k) {
                            if (q[k] < 0 || q[k] >= g.n[k]) {
                                if (d.periodic[k]) q[k] = (q[k] + g.n[k]) % g.n[k];
                                else ok = false;
                            }
                        }
                        if (ok) ncells[m++] = g.index(q[0], q[1], q[2]);
                    }
            std::sort(ncells.begin(), ncells.begin() + m);
            m = static_cast<int>(std::unique(ncells.begin(), ncells.begin() + m) - ncells.begin());
            js.clear();
            const Vec3 xi = p.x[i];
            const double ri = p.radius_m[i];
            const std::int32_t clump_i = p.clump[i];
            for (int k = 0; k < m; ++k) {
                for (std::uint32_t s = cell_start_[ncells[k]]; s < cell_start_[ncells[k] + 1]; ++s) {
                    const std::uint32_t j = cell_items_[s];
                    if (j <= i) continue;
                    if (clump_i >= 0 && p.clump[j] == clump_i) continue;  // members of one clump never touch
                    const Vec3 dv = d.min_image(p.x[j] - xi);
                    const double cut = ri + p.radius_m[j] + range_m + skin_m;
                    if (norm2(dv) < cut * cut) js.push_back(j);
                }
            }
            std::sort(js.begin(), js.end());
            // a pair is oriented by identity (the lower id is its i), so that its history keeps its
            // sign convention when a spatial sort changes the index order (Simulation::spatial_sort)
            const std::uint64_t id_here = p.id[i];
            for (std::uint32_t j : js) {
                if (p.id[j] < id_here) { li.push_back(j); lj.push_back(static_cast<std::uint32_t>(i)); }
                else { li.push_back(static_cast<std::uint32_t>(i)); lj.push_back(j); }
            }
        }
    }

    // ---- keep the old histories that are not blank, release the old list -----------------------
    // (most list pairs are skin pairs with a blank history; keeping only the others lowered the
    // resident-set growth of the N = 20 000 bench bed's build from 2.12 to 1.92 kB per particle)
    struct Kept {
        std::uint64_t id_i, id_j;
        ContactState h;
    };
    std::vector<Kept> kept;
    {
        std::size_t count = 0;  // counted first: an exact reservation keeps the peak low (no doubling slack)
        for (const ContactState& h : history) count += !is_blank(h);
        kept.reserve(count);
        for (std::size_t o = 0; o < history.size(); ++o)
            if (!is_blank(history[o])) kept.push_back({id_i[o], id_j[o], history[o]});
        std::vector<std::uint64_t>().swap(id_i);
        std::vector<std::uint64_t>().swap(id_j);
        std::vector<ContactState>().swap(history);
    }

    // ---- concatenate (thread ranges are contiguous and ordered) -------------------------------
    std::size_t total = 0;
    for (auto& v : bi) total += v.size();
    pi.clear(); pj.clear();
    pi.reserve(total); pj.reserve(total);
    for (int t = 0; t < nthreads; ++t) {
        pi.insert(pi.end(), bi[t].begin(), bi[t].end());
        pj.insert(pj.end(), bj[t].begin(), bj[t].end());
    }
    id_i.resize(total); id_j.resize(total); history.assign(total, ContactState{});
    for (std::size_t k = 0; k < total; ++k) {
        id_i[k] = p.id[pi[k]];
        id_j[k] = p.id[pj[k]];
    }

    // ---- CSR per particle --------------------------------------------------------------------
    offsets.assign(np + 1, 0);
    for (std::size_t k = 0; k < total; ++k) { ++offsets[pi[k] + 1]; ++offsets[pj[k] + 1]; }
    for (std::size_t i = 0; i < np; ++i) offsets[i + 1] += offsets[i];
    entries.resize(2 * total);
    {
        std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
        for (std::size_t k = 0; k < total; ++k) {
            entries[fill[pi[k]]++] = static_cast<std::int32_t>(k + 1);
            entries[fill[pj[k]]++] = -static_cast<std::int32_t>(k + 1);
        }
    }

    // ---- carry the history over by identity ---------------------------------------------------
    // Every kept old pair (id_a < id_b) is looked up among the new pairs of particle a (its CSR
    // row, ~10 entries): the index order may have changed since (spatial sort, removals), so no
    // order of either list is assumed. index_of_ maps an id to its index; entries of ids no longer
    // present are stale and rejected by checking p.id.
    std::uint64_t max_id = 0;
    for (std::uint64_t id : p.id) max_id = std::max(max_id, id);
    if (index_of_.size() < max_id + 1) index_of_.resize(max_id + 1, 0);
    for (std::size_t i = 0; i < np; ++i) index_of_[p.id[i]] = static_cast<std::uint32_t>(i);
    auto index = [&](std::uint64_t id) -> std::uint32_t {
        if (id > max_id) return std::numeric_limits<std::uint32_t>::max();
        const std::uint32_t i = index_of_[id];
        return i < np && p.id[i] == id ? i : std::numeric_limits<std::uint32_t>::max();
    };
    for (const Kept& o : kept) {
        const std::uint32_t a = index(o.id_i), b = index(o.id_j);
        if (a == std::numeric_limits<std::uint32_t>::max() || b == std::numeric_limits<std::uint32_t>::max()) continue;
        for (std::uint32_t s = offsets[a]; s < offsets[a + 1]; ++s) {
            const std::int32_t e = entries[s];
            if (e > 0 && pj[static_cast<std::size_t>(e - 1)] == b) {
                history[static_cast<std::size_t>(e - 1)] = o.h;
                break;
            }
        }
    }

    x_ref = p.x;
    ids_ref = p.id;
}

bool NeighborList::needs_rebuild(const Particles& p, const Domain& d) const {
    if (p.size() != ids_ref.size()) return true;
    if (!p.id.empty() && (p.id.front() != ids_ref.front() || p.id.back() != ids_ref.back())) return true;
    const double lim2 = 0.25 * skin_ * skin_;
    const std::size_t n = p.size();
    return simulation_internal::parallel_any(static_cast<long>(n), [&](long i) {
        return norm2(d.min_image(p.x[static_cast<std::size_t>(i)] - x_ref[static_cast<std::size_t>(i)])) > lim2;
    });
}

}  // namespace tabor::dem
