// Tabor DEM — triangle-mesh walls: closest point on a triangle, the mesh's topology (edges,
// vertices, coplanar facets) and its uniform grid for the contact search.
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
