#include "tabor/dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "tabor/core/binary_io.hpp"
#include "tabor/laws/contact_laws.hpp"

namespace tabor::dem {

namespace {
int thread_count() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
int thread_id() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}
int thread_count_in_team() {
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}
constexpr double kInf = std::numeric_limits<double>::infinity();
double clump_translational_energy(const Clump& c) { return 0.5 * c.mass_kg * norm2(c.v); }
/// T = Σ_k L_k² / (2 I_k) in the principal frame
double clump_rotational_energy(const Clump& c) {
    const Vec3& L = c.angular_momentum_body;
    return 0.5 * (L.x * L.x / c.inertia_kg_m2[0] + L.y * L.y / c.inertia_kg_m2[1] + L.z * L.z / c.inertia_kg_m2[2]);
}
/// Below this many particles (or pairs) the loops run on one thread: a parallel region costs
/// microseconds, and on a loaded machine its barriers cost far more than a small loop.
constexpr long kParallelMin = Simulation::kParallelMin;
}  // namespace

double Simulation::rayleigh_time_step() const {
    double t = kInf;
    for (const Species& s : species) {
        // smallest sphere: for a clump, its smallest member at the smallest volume-equivalent diameter
        const double r = s.size.min_diameter() * s.shape.min_radius_ratio();
        t = std::min(t, contact::rayleigh_time_step(r, s.material.density_kg_m3, s.material.youngs_modulus_pa,
                                                    s.material.poisson_ratio));
    }
    return t;
}

double Simulation::max_radius() const {
    double r = 0.0;
    for (const Species& s : species) r = std::max(r, s.size.max_diameter() * s.shape.max_radius_ratio());
    for (double ri : particles.radius_m) r = std::max(r, ri);
    return r;
}

void Simulation::initialize(bool recompute_forces) {
    if (species.empty()) throw std::invalid_argument("simulation has no particle species");
    if (table.species_count() != species.size() || table.geometry_count() != geometries.size()) {
        std::vector<Material> sm, gm;
        for (const Species& s : species) sm.push_back(s.material);
        for (const auto& g : geometries) gm.push_back(Material{g->name(), kInf, 0.0, 0.0});
        table = InteractionTable(sm, gm);
    }
    if (dt <= 0.0) dt = timestep_fraction * rayleigh_time_step();
    const double rmax = max_radius();
    if (skin_m <= 0.0) skin_m = 0.2 * rmax;
    refresh_interaction_ranges();
    initialized_ = true;
    dirty_ = true;
    inner_dirty_ = true;
    if (recompute_forces) {
        compute_forces();
    }
}

void Simulation::refresh_interaction_ranges() {
    // Largest range beyond touching over the table (R* at most rmax/2 between particles, rmax at a wall).
    const double rmax = max_radius();
    const double old = range_pp_;
    range_pp_ = range_pw_ = 0.0;
    for (std::size_t a = 0; a < species.size(); ++a) {
        for (std::size_t b = 0; b < species.size(); ++b)
            range_pp_ = std::max(range_pp_, interaction_range_m(table.pair(a, b), 0.5 * rmax));
        for (std::size_t g = 0; g < geometries.size(); ++g)
            range_pw_ = std::max(range_pw_, interaction_range_m(table.wall(a, g), rmax));
    }
    if (range_pp_ != old) dirty_ = true;
}

void Simulation::invalidate_contact_law_caches() {
    for (ContactState& h : neighbors.history) h.jkr_sqrt_radius = h.jkr_critical_overlap_m = 0.0;
    for (ContactState& h : inner_history_) h.jkr_sqrt_radius = h.jkr_critical_overlap_m = 0.0;
    for (WallContact& c : wall_contacts) c.state.jkr_sqrt_radius = c.state.jkr_critical_overlap_m = 0.0;
}

std::uint64_t Simulation::add_particle(int s, double radius_m, const Vec3& x, const Vec3& v) {
    const std::uint64_t id = next_id++;
    particles.add(id, s, radius_m, species.at(static_cast<std::size_t>(s)).material.density_kg_m3, x, v);
    dirty_ = true;
    return id;
}

std::size_t Simulation::add_clump(int s, double d, const Vec3& x, const Quat& q_in, const Vec3& v, const Vec3& w) {
    const Species& sp = species.at(static_cast<std::size_t>(s));
    if (!sp.shape.is_clump())
        throw std::invalid_argument(fmt::format("add_clump: species '{}' is a sphere, not a clump shape", sp.name));
    if (!(d > 0.0)) throw std::invalid_argument(fmt::format("add_clump: volume-equivalent diameter {} (expected > 0)", d));
    const double rho = sp.material.density_kg_m3;
    Clump c;
    c.species = s;
    c.diameter_m = d;
    c.mass_kg = rho * sp.shape.volume_m3 * d * d * d;
    const double d5 = d * d * d * d * d;
    for (int k = 0; k < 3; ++k) c.inertia_kg_m2[k] = rho * sp.shape.principal_m5[k] * d5;
    c.x = x;
    c.v = v;
    c.q = normalized(q_in);
    const Vec3 wb = rotate_inverse(c.q, w);
    c.angular_momentum_body = {c.inertia_kg_m2[0] * wb.x, c.inertia_kg_m2[1] * wb.y, c.inertia_kg_m2[2] * wb.z};
    c.first = static_cast<std::uint32_t>(particles.size());
    c.count = static_cast<std::uint32_t>(sp.shape.members.size());
    const std::int32_t index = static_cast<std::int32_t>(clumps.size());
    for (const ClumpSphere& m : sp.shape.members) {
        const Vec3 body = d * m.offset_m;
        const Vec3 r = rotate(c.q, body);
        Vec3 xm = x + r;
        domain.wrap(xm);
        const std::uint64_t id = next_id++;
        if (particles.size() == c.first) c.id = id;
        particles.add(id, s, d * m.radius_m, rho, xm, v + cross(w, r), w);
        const std::size_t i = particles.size() - 1;
        // a member carries the body's mass (contact m* and damping see the clump, as in EDEM) and
        // its smallest principal moment (rolling-resistance limits); it is never integrated itself
        particles.mass_kg[i] = c.mass_kg;
        particles.inv_mass[i] = 1.0 / c.mass_kg;
        particles.inertia_kg_m2[i] = c.inertia_kg_m2[0];
        particles.inv_inertia[i] = 1.0 / c.inertia_kg_m2[0];
        particles.clump[i] = index;
        particles.body_offset[i] = body;
    }
    clumps.push_back(c);
    dirty_ = true;
    return clumps.size() - 1;
}

void Simulation::remove_particles(const std::vector<char>& keep_in) {
    wake_all();  // a sleeper may have rested on a particle that goes
    if (clumps.empty()) {
        particles.compact(keep_in);
        dirty_ = true;
        return;
    }
    // a clump goes as a whole when any member goes
    std::vector<char> keep = keep_in;
    std::vector<char> keep_clump(clumps.size(), 1);
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (!keep[i] && particles.clump[i] >= 0) keep_clump[static_cast<std::size_t>(particles.clump[i])] = 0;
    std::vector<std::int32_t> new_index(clumps.size(), -1);
    std::vector<Clump> kept;
    for (std::size_t k = 0; k < clumps.size(); ++k)
        if (keep_clump[k]) {
            new_index[k] = static_cast<std::int32_t>(kept.size());
            kept.push_back(clumps[k]);
        }
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.clump[i] >= 0) {
            if (!keep_clump[static_cast<std::size_t>(particles.clump[i])]) keep[i] = 0;
            else particles.clump[i] = new_index[static_cast<std::size_t>(particles.clump[i])];
        }
    particles.compact(keep);
    for (Clump& c : kept) c.count = 0;
    for (std::size_t i = particles.size(); i-- > 0;)
        if (particles.clump[i] >= 0) {
            Clump& c = kept[static_cast<std::size_t>(particles.clump[i])];
            c.first = static_cast<std::uint32_t>(i);
            ++c.count;
        }
    clumps = std::move(kept);
    dirty_ = true;
}

void Simulation::ensure_neighbors() {
    // The neighbour list is rebuilt on the same steps as without inner pairs (its check is
    // skipped only where it cannot fire), so its checkpointed state does not depend on them.
    bool inner_stale = dirty_ || inner_dirty_ || inner_pairs_stale();
    // A stage may have switched to a law with a longer range: recompute ranges cheaply.
    if (dirty_ || ((inner_stale || !list_safe_while_inner_valid_) && neighbors.needs_rebuild(particles, domain))) {
        store_inner_histories();  // the build carries the histories over from neighbors.history
        inner_history_live_ = false;
        if (spatial_sort) sort_spatially();
        neighbors.build(particles, domain, range_pp_, skin_m);
        dirty_ = false;
        inner_stale = true;
    }
    if (inner_stale) build_inner_pairs();
}

void Simulation::sort_spatially() {
    Particles& p = particles;
    const std::size_t n = p.size();
    if (n < 2) return;
    double rmax = 0.0;
    for (double r : p.radius_m) rmax = std::max(rmax, r);
    const double cell = 2.0 * rmax;
    if (!(cell > 0.0)) return;
    constexpr double kMaxCell = (1u << 21) - 1;
    auto coord = [&](double v, double lo) {
        const double c = std::floor((v - lo) / cell);
        return static_cast<std::uint32_t>(c > 0.0 ? std::min(c, kMaxCell) : 0.0);  // (NaN: 0)
    };
    // bodies: a free sphere, or a clump's contiguous members (keyed by its first member)
    struct Body {
        std::uint64_t key;
        std::uint32_t first, count;
    };
    std::vector<Body> bodies;
    bodies.reserve(n);
    for (std::size_t i = 0; i < n;) {
        std::uint32_t count = 1;
        if (p.clump[i] >= 0) count = clumps[static_cast<std::size_t>(p.clump[i])].count;
        const Vec3& x = p.x[i];
        bodies.push_back({morton_key(coord(x.x, domain.lo.x), coord(x.y, domain.lo.y), coord(x.z, domain.lo.z)),
                          static_cast<std::uint32_t>(i), count});
        i += count;
    }
    if (std::is_sorted(bodies.begin(), bodies.end(), [](const Body& a, const Body& b) { return a.key < b.key; })) return;
    std::stable_sort(bodies.begin(), bodies.end(), [](const Body& a, const Body& b) { return a.key < b.key; });
    std::vector<std::uint32_t> order;  // new index → old index
    order.reserve(n);
    for (const Body& b : bodies)
        for (std::uint32_t k = 0; k < b.count; ++k) order.push_back(b.first + k);
    p.permute(order);
    if (v_pred_.size() == n) permute_array(v_pred_, order);
    if (omega_pred_.size() == n) permute_array(omega_pred_, order);
    for (std::size_t k = 0; k < n; ++k) {  // a clump's first member moved to k
        const std::int32_t c = p.clump[k];
        if (c >= 0 && (k == 0 || p.clump[k - 1] != c)) clumps[static_cast<std::size_t>(c)].first = static_cast<std::uint32_t>(k);
    }
    wall_stiffness_.clear();
    inner_dirty_ = true;
    ++spatial_sorts_;
    // wall_contacts stay in the old order: compute_wall_forces finds them by id (locate_old_wall_contacts)
}

void Simulation::write_inner_histories(std::vector<ContactState>& list_history) const {
    for (std::size_t sl = 0; sl < inner_pairs_.size(); ++sl) list_history[inner_pairs_[sl]] = inner_history_[sl];
}

void Simulation::store_inner_histories() {
    if (inner_history_live_) write_inner_histories(neighbors.history);
}

void Simulation::build_inner_pairs() {
    store_inner_histories();
    inner_history_live_ = false;
    // A pair outside range + inner skin is out of range now: the force loop would drop its
    // history and give it no force, and so it stays while no particle moves inner_skin/2.
    const std::size_t np = neighbors.pair_count();
    const Particles& p = particles;
    {
        const double lo = kInnerSkinMin * neighbors.skin_m(), hi = kInnerSkinMax * neighbors.skin_m();
        const double s = 2.0 * kInnerSkinSteps * max_speed() * dt;
        inner_skin_m_ = s >= lo ? std::min(s, hi) : lo;  // (a non-finite speed: the minimum)
    }
    inner_pairs_.clear();
    for (std::size_t k = 0; k < np; ++k) {
        const std::uint32_t i = neighbors.pi[k], j = neighbors.pj[k];
        const double reach = p.radius_m[i] + p.radius_m[j] + range_pp_ + inner_skin_m_;
        if (norm2(domain.min_image(p.x[i] - p.x[j])) < reach * reach) {
            inner_pairs_.push_back(static_cast<std::uint32_t>(k));
        } else {
            neighbors.history[k] = ContactState{};
        }
    }
    inner_i_.resize(inner_pairs_.size());
    inner_j_.resize(inner_pairs_.size());
    inner_history_.resize(inner_pairs_.size());
    for (std::size_t sl = 0; sl < inner_pairs_.size(); ++sl) {
        inner_i_[sl] = neighbors.pi[inner_pairs_[sl]];
        inner_j_[sl] = neighbors.pj[inner_pairs_[sl]];
        inner_history_[sl] = neighbors.history[inner_pairs_[sl]];
    }
    inner_history_live_ = true;
    plan_chunks_ = 0;
    inner_x_ref_ = p.x;
    drift_checked_step_ = kNoStep;  // the drift's answer was about the old reference positions
    inner_dirty_ = false;
    // While no particle moves inner_skin/2 from here, none is farther than D + inner_skin/2 from
    // its position at the list build (D: the largest distance now); if that stays below skin/2
    // (with a 1 % margin for rounding), the list's own displacement check cannot fire.
    double d2 = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) d2 = std::max(d2, norm2(domain.min_image(p.x[i] - neighbors.x_ref[i])));
    list_safe_while_inner_valid_ = std::sqrt(d2) + 0.5 * inner_skin_m_ <= 0.99 * 0.5 * neighbors.skin_m();
}

bool Simulation::inner_pairs_stale() const {
    const Particles& p = particles;
    const std::size_t n = p.size();
    if (inner_x_ref_.size() != n || inner_i_.size() != inner_pairs_.size() || neighbors.x_ref.size() != n ||
        neighbors.ids_ref.size() != n)
        return true;
    if (n && (p.id.front() != neighbors.ids_ref.front() || p.id.back() != neighbors.ids_ref.back())) return true;
    if (drift_checked_step_ == step) return drift_moved_;  // answered by this step's drift (advance)
    const double lim2 = 0.25 * inner_skin_m_ * inner_skin_m_;
    int flag = 0;
#pragma omp parallel for schedule(static) reduction(| : flag) if (static_cast<long>(n) > kParallelMin)
    for (long i = 0; i < static_cast<long>(n); ++i)
        if (norm2(domain.min_image(p.x[static_cast<std::size_t>(i)] - inner_x_ref_[static_cast<std::size_t>(i)])) > lim2) flag = 1;
    return flag != 0;
}

void Simulation::compute_forces() {
    wake_all();  // an outside evaluation: positions, gravity or the laws may have changed
    drift_checked_step_ = kNoStep;  // positions may have been set from outside since the last drift
    v_pred_ = particles.v;
    omega_pred_ = particles.omega;
    compute_forces_at(false);
}

void Simulation::compute_forces_at(bool) {
    ensure_neighbors();
    compute_pair_forces();  // gravity and the pair forces
    compute_wall_forces();
    sum_clump_forces();
    if (monitor_) measure_stiffness();
}

void Simulation::plan_force_chunks(int chunks) {
    const std::size_t n = particles.size(), ninner = inner_pairs_.size();
    const std::size_t T = static_cast<std::size_t>(std::max(chunks, 1));
    auto lower = [&](std::size_t sl) { return std::min(inner_i_[sl], inner_j_[sl]); };
    auto higher = [&](std::size_t sl) { return std::max(inner_i_[sl], inner_j_[sl]); };
    // boundary u at the particle that holds slot target[u] (the slots are ordered by lower index)
    auto split = [&](const std::vector<std::size_t>& target) {
        chunk_slot_.assign(T + 1, 0);
        chunk_particle_.assign(T + 1, 0);
        chunk_slot_[T] = static_cast<std::uint32_t>(ninner);
        chunk_particle_[T] = static_cast<std::uint32_t>(n);
        for (std::size_t u = 1; u < T; ++u) {
            std::uint32_t pu = ninner ? lower(std::min(target[u], ninner - 1)) : static_cast<std::uint32_t>(u * n / T);
            pu = std::max(pu, chunk_particle_[u - 1]);
            chunk_particle_[u] = pu;
            std::size_t a = chunk_slot_[u - 1], b = ninner;  // first slot with lower index ≥ pu
            while (a < b) {
                const std::size_t mid = a + (b - a) / 2;
                if (lower(mid) < pu) a = mid + 1;
                else b = mid;
            }
            chunk_slot_[u] = static_cast<std::uint32_t>(a);
        }
        cross_slots_.clear();
        chunk_cross_.assign(T + 1, 0);
        for (std::size_t u = 0; u < T; ++u) {
            chunk_cross_[u] = static_cast<std::uint32_t>(cross_slots_.size());
            for (std::size_t sl = chunk_slot_[u]; sl < chunk_slot_[u + 1]; ++sl)
                if (higher(sl) >= chunk_particle_[u + 1]) cross_slots_.push_back(static_cast<std::uint32_t>(sl));
        }
        chunk_cross_[T] = static_cast<std::uint32_t>(cross_slots_.size());
    };
    // First an equal share of slots per chunk. The cross pairs are shared out evenly in a phase
    // of their own, so the second split gives each chunk an equal share of the other pairs
    // (slots_u − cross_u ≈ (ninner − X)/T, with each chunk's cross count from the first split).
    std::vector<std::size_t> target(T, 0);
    for (std::size_t u = 1; u < T; ++u) target[u] = u * ninner / T;
    split(target);
    if (T > 1 && !cross_slots_.empty()) {
        const std::size_t x = cross_slots_.size();
        std::size_t before = 0;
        for (std::size_t u = 1; u < T; ++u) {
            before += chunk_cross_[u] - chunk_cross_[u - 1];
            target[u] = u * (ninner - x) / T + before;
        }
        split(target);
    }
    cross_wrench_.resize(cross_slots_.size());
    cross_active_.assign(cross_slots_.size(), 0);
    incoming_offsets_.assign(n + 1, 0);
    for (std::uint32_t sl : cross_slots_) ++incoming_offsets_[higher(sl) + 1];
    for (std::size_t i = 0; i < n; ++i) incoming_offsets_[i + 1] += incoming_offsets_[i];
    incoming_entries_.resize(cross_slots_.size());
    std::vector<std::uint32_t> fill(incoming_offsets_.begin(), incoming_offsets_.end() - 1);
    for (std::size_t c = 0; c < cross_slots_.size(); ++c) {
        const std::size_t sl = cross_slots_[c];
        const std::uint32_t m = higher(sl);
        incoming_entries_[fill[m]++] = m == inner_i_[sl] ? static_cast<std::int32_t>(c + 1) : -static_cast<std::int32_t>(c + 1);
    }
    plan_chunks_ = static_cast<int>(T);
}

void Simulation::measure_stiffness() {
    // Gershgorin row sums of M^{-1/2} K M^{-1/2} over the normal springs (simulation.hpp)
    const std::size_t n = particles.size();
    const auto& off = neighbors.offsets;
    const auto& ent = neighbors.entries;
    const std::vector<double>& m = particles.mass_kg;
    double worst = 0.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double s = wall_stiffness_.size() == n ? wall_stiffness_[i] / m[i] : 0.0;
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::int32_t e = ent[k];
            const std::size_t pair = static_cast<std::size_t>(e > 0 ? e - 1 : -e - 1);
            const double kc = pair_stiffness_[pair];
            if (kc <= 0.0) continue;
            const std::uint32_t j = e > 0 ? neighbors.pj[pair] : neighbors.pi[pair];
            s += kc * (1.0 / m[i] + 1.0 / std::sqrt(m[i] * m[j]));
        }
        if (s > worst) {
            worst = s;
            at = i;
        }
    }
    StiffnessCheck& c = stiffness_check;
    c.last_omega_dt = std::sqrt(worst) * dt;
    c.last_step = step;
    ++c.samples;
    if (c.last_omega_dt > c.max_omega_dt) {
        c.max_omega_dt = c.last_omega_dt;
        c.max_at_time_s = time;
        c.max_at_step = step;
        c.max_particle_id = n ? particles.id[at] : 0;
    }
}

void Simulation::sum_clump_forces() {
    const Particles& p = particles;
#pragma omp parallel for schedule(static) if (static_cast<long>(clumps.size()) > kParallelMin)
    for (long kk = 0; kk < static_cast<long>(clumps.size()); ++kk) {
        Clump& c = clumps[static_cast<std::size_t>(kk)];
        Vec3 f = c.mass_kg * gravity, t{};
        const Rotation rot = rotation_of(c.q);
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
            // member torques are about the member centre: add r × F for the lever about the centre of mass
            f += p.force[i];
            t += p.torque[i] + cross(rot.apply(p.body_offset[i]), p.force[i]);
        }
        c.force = f;
        c.torque = t;
    }
}

void Simulation::kick_drift_clumps() {
    const double h = dt, hh = 0.5 * dt;
    Particles& p = particles;
#pragma omp parallel for schedule(static) if (static_cast<long>(clumps.size()) > kParallelMin)
    for (long kk = 0; kk < static_cast<long>(clumps.size()); ++kk) {
        Clump& c = clumps[static_cast<std::size_t>(kk)];
        const Vec3 dv = (hh / c.mass_kg) * c.force;
        c.v += dv;
        c.x += h * c.v;
        domain.wrap(c.x);
        // NO_SQUISH [MI02]: half kick of the body-frame angular momentum with the body-frame torque,
        // then the exact free-rotation splitting over the whole step
        c.angular_momentum_body += hh * rotate_inverse(c.q, c.torque);
        no_squish_free_rotation(c.q, c.angular_momentum_body, c.inertia_kg_m2, h);
        const Rotation rot = rotation_of(c.q);
        const std::array<double, 3>& in = c.inertia_kg_m2;
        const Vec3& L = c.angular_momentum_body;
        const Vec3 w = rot.apply({L.x / in[0], L.y / in[1], L.z / in[2]});
        // velocities at the new time predicted with the old force and torque (damping only)
        const Vec3 v_pred = c.v + dv;
        const Vec3 lp = L + hh * rot.apply_transposed(c.torque);
        const Vec3 w_pred = rot.apply({lp.x / in[0], lp.y / in[1], lp.z / in[2]});
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
            const Vec3 r = rot.apply(p.body_offset[i]);
            p.x[i] = c.x + r;
            domain.wrap(p.x[i]);
            p.v[i] = c.v + cross(w, r);
            p.omega[i] = w;
            v_pred_[i] = v_pred + cross(w_pred, r);
            omega_pred_[i] = w_pred;
        }
    }
}

void Simulation::kick_clumps() {
    const double hh = 0.5 * dt;
    Particles& p = particles;
#pragma omp parallel for schedule(static) if (static_cast<long>(clumps.size()) > kParallelMin)
    for (long kk = 0; kk < static_cast<long>(clumps.size()); ++kk) {
        Clump& c = clumps[static_cast<std::size_t>(kk)];
        c.v += (hh / c.mass_kg) * c.force;
        const Rotation rot = rotation_of(c.q);
        c.angular_momentum_body += hh * rot.apply_transposed(c.torque);
        const std::array<double, 3>& in = c.inertia_kg_m2;
        const Vec3& L = c.angular_momentum_body;
        const Vec3 w = rot.apply({L.x / in[0], L.y / in[1], L.z / in[2]});
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) {
            p.v[i] = c.v + cross(w, rot.apply(p.body_offset[i]));
            p.omega[i] = w;
        }
    }
}

namespace {
/// The message for a contact that left the validity of the tabulated law (thrown after the force
/// loop: exceptions do not cross the OpenMP region).
std::string tabulated_law_error(const ContactResult& r, const PairCoefficients& c, const std::string& who, double rstar, double overlap) {
    const auto& law = *c.in.tabulated;
    if (r.law_error == ContactResult::LawError::above_table)
        return fmt::format("tabulated law '{}': contact {} (R* = {:.4g} m, overlap {:.4g} m) reached delta_bar = {:.4g}, above the table's "
                           "deepest state delta_max_bar = {:.4g} (table range [{:.4g}, {:.4g}]): extend the FEM path "
                           "(tabor fem, [path] delta_max_maugis) or use another law",
                           c.in.tabulated_law_file, who, rstar, overlap, r.law_error_value, law.delta_max(), law.delta_min(), law.delta_max());
    return fmt::format("tabulated law '{}': contact {} (R* = {:.4g} m, E* = {:.4g} Pa, w = {:.4g} J/m², z0 = {:.4g} m) has Tabor "
                       "parameter {:.4g}, but the table is for {:.4g} (allowed relative difference {:.3g}): a table serves one μ; "
                       "make one for this μ with tabor fem",
                       c.in.tabulated_law_file, who, rstar, c.e_star_pa, c.in.work_of_adhesion_j_m2, c.in.equilibrium_distance_m,
                       r.law_error_value, law.tabor_parameter(), c.in.tabulated_tabor_tolerance);
}
}  // namespace

void Simulation::compute_pair_forces() {
    // Forces are accumulated in place, each particle's pairs in ascending list order: the same
    // floating-point sums whatever the thread count (plan_force_chunks), and the same as a
    // per-pair scratch array with a CSR gather would give.
    const std::size_t np = neighbors.pair_count();
    const std::size_t ninner = inner_pairs_.size();
    Particles& p = particles;
    const double range = range_pp_;
    const double h = dt;
    std::size_t active = 0;
    const bool monitor = monitor_;
    if (monitor) pair_stiffness_.assign(np, 0.0);
    const int chunks = static_cast<long>(ninner) > kParallelMin ? thread_count() : 1;
    if (plan_chunks_ != chunks) plan_force_chunks(chunks);
    const bool sleeping = sleep.enabled;
    const bool skip_sleepers = sleeping && asleep_count_ > 0;
    const std::uint8_t* asleep = p.asleep.data();

    // one pair's wrench; false (and its history reset) where it carries no force
    auto evaluate = [&](std::size_t sl, PairWrench& w) __attribute__((always_inline)) -> bool {
        const std::size_t k = inner_pairs_[sl];
        const std::uint32_t i = inner_i_[sl], j = inner_j_[sl];
        if (skip_sleepers && (asleep[i] & asleep[j])) return false;  // two sleepers: frozen (Sleep)
        const Vec3 dx = domain.min_image(p.x[i] - p.x[j]);
        const double ri = p.radius_m[i], rj = p.radius_m[j];
        const double dist2 = norm2(dx);
        const double reach = ri + rj + range;
        ContactState& hist = inner_history_[sl];
        if (dist2 >= reach * reach) {
            if (!is_blank(hist)) hist = ContactState{};  // (a blank history has sleep_active = 0)
            return false;
        }
        const double dist = std::sqrt(dist2);
        ContactInput q;
        q.overlap_m = ri + rj - dist;
        q.normal = dx / dist;
        q.r_star_m = ri * rj / (ri + rj);
        q.mass_i = p.mass_kg[i];
        q.mass_j = p.mass_kg[j];
        q.m_star_kg = q.mass_i * q.mass_j / (q.mass_i + q.mass_j);
        q.radius_i_m = ri;
        q.radius_j_m = rj;
        q.lever_i_m = ri - 0.5 * q.overlap_m;
        q.lever_j_m = rj - 0.5 * q.overlap_m;
        q.inertia_i = p.inertia_kg_m2[i];
        q.inertia_j = p.inertia_kg_m2[j];
        q.omega_i = omega_pred_[i];
        q.omega_j = omega_pred_[j];
        q.v_rel_contact = (v_pred_[i] + cross(omega_pred_[i], -q.lever_i_m * q.normal)) -
                          (v_pred_[j] + cross(omega_pred_[j], q.lever_j_m * q.normal));
        q.v_rel_increment = (p.v[i] + cross(p.omega[i], -q.lever_i_m * q.normal)) -
                            (p.v[j] + cross(p.omega[j], q.lever_j_m * q.normal));
        q.omega_rel_increment = p.omega[i] - p.omega[j];
        const PairCoefficients& c = table.pair(static_cast<std::size_t>(p.species[i]), static_cast<std::size_t>(p.species[j]));
        const ContactResult r = evaluate_contact(c, q, hist, h);
        if (r.law_error != ContactResult::LawError::none) {
#pragma omp critical(tabor_law_error)
            if (law_error_.empty())
                law_error_ = tabulated_law_error(r, c,
                                                 fmt::format("between particles {} and {} (species '{}' and '{}')", p.id[i], p.id[j],
                                                             species[static_cast<std::size_t>(p.species[i])].name,
                                                             species[static_cast<std::size_t>(p.species[j])].name),
                                                 q.r_star_m, q.overlap_m);
        }
        if (!r.active) {
            if (!hist.remembered && !is_blank(hist)) hist = ContactState{};
            if (sleeping) hist.sleep_active = 0;
            return false;
        }
        if (sleeping) hist.sleep_active = 1;
        if (monitor) pair_stiffness_[k] = r.normal_stiffness_n_m;
        w = {r.force_on_i, r.torque_i, r.torque_j};
        return true;
    };
    auto add_to_i = [&](std::uint32_t i, const PairWrench& w) {
        p.force[i] += w.force_on_i;
        p.torque[i] += w.torque_i;
    };
    auto add_to_j = [&](std::uint32_t j, const PairWrench& w) {
        p.force[j] -= w.force_on_i;
        p.torque[j] += w.torque_j;
    };

#pragma omp parallel num_threads(chunks) reduction(+ : active) if (chunks > 1)
    {
        const int team = chunks > 1 ? thread_count_in_team() : 1;
        const int first = chunks > 1 ? thread_id() : 0;
        // 1: the cross pairs of all chunks, shared out evenly (each writes only its own wrench and history)
#pragma omp for schedule(static)
        for (long cc = 0; cc < static_cast<long>(cross_slots_.size()); ++cc) {
            const std::size_t c = static_cast<std::size_t>(cc);
            cross_active_[c] = evaluate(cross_slots_[c], cross_wrench_[c]) ? 1 : 0;
            active += cross_active_[c];
        }
        // 2: per chunk, its particles' gravity and incoming cross pairs (all lower in the list
        // than the chunk's own), then its own pairs in list order
        for (int u = first; u < chunks; u += team) {
            for (std::uint32_t i = chunk_particle_[u]; i < chunk_particle_[u + 1]; ++i) {
                // a clump member carries the body's mass: gravity goes onto the clump once (sum_clump_forces)
                p.force[i] = p.clump[i] < 0 ? p.mass_kg[i] * gravity : Vec3{};
                p.torque[i] = Vec3{};
                for (std::uint32_t e = incoming_offsets_[i]; e < incoming_offsets_[i + 1]; ++e) {
                    const std::int32_t ce = incoming_entries_[e];
                    const std::size_t c = static_cast<std::size_t>(ce > 0 ? ce - 1 : -ce - 1);
                    if (!cross_active_[c]) continue;
                    if (ce > 0) add_to_i(i, cross_wrench_[c]);
                    else add_to_j(i, cross_wrench_[c]);
                }
            }
            std::uint32_t c = chunk_cross_[u];
            const std::uint32_t c_end = chunk_cross_[u + 1];
            for (std::uint32_t sl = chunk_slot_[u]; sl < chunk_slot_[u + 1]; ++sl) {
                const std::uint32_t i = inner_i_[sl], j = inner_j_[sl];
                if (c < c_end && cross_slots_[c] == sl) {  // evaluated in 1: add it to the side in this chunk
                    if (cross_active_[c]) {
                        if (i < j) add_to_i(i, cross_wrench_[c]);
                        else add_to_j(j, cross_wrench_[c]);
                    }
                    ++c;
                    continue;
                }
                PairWrench w;
                if (!evaluate(sl, w)) continue;
                ++active;
                add_to_i(i, w);
                add_to_j(j, w);
            }
        }
    }
    pair_contacts_ = active;
    if (!law_error_.empty()) throw std::runtime_error(std::exchange(law_error_, std::string{}));
}

void Simulation::compute_wall_forces() {
    const std::size_t n = particles.size();
    const std::size_t ng = geometries.size();
    for (auto& g : geometries) g->reset_load();
    if (ng == 0) {
        wall_contacts.clear();
        return;
    }
    // Locate each particle's previous wall contacts: the list of the last evaluation is in the
    // index order of then, which is today's unless particles were removed or sorted since.
    wall_old_.swap(wall_contacts);
    wall_offsets_.assign(n + 1, 0);
    {
        std::size_t o = 0;
        for (std::size_t i = 0; i < n; ++i) {
            wall_offsets_[i] = static_cast<std::uint32_t>(o);
            while (o < wall_old_.size() && wall_old_[o].particle_id == particles.id[i]) ++o;
        }
        wall_offsets_[n] = static_cast<std::uint32_t>(o);
        if (o != wall_old_.size()) locate_old_wall_contacts();
    }
    const int nt = static_cast<long>(n) > kParallelMin ? thread_count() : 1;
    wall_scratch_.resize(nt);
    geo_force_scratch_.resize(nt);
    geo_torque_scratch_.resize(nt);
    geo_lo_.resize(ng);
    geo_hi_.resize(ng);
    for (std::size_t g = 0; g < ng; ++g) geometries[g]->bounding_box(geo_lo_[g], geo_hi_[g]);
    const std::vector<Vec3>& lo = geo_lo_;
    const std::vector<Vec3>& hi = geo_hi_;
    const double range = range_pw_;
    const double h = dt;
    const bool monitor = monitor_;
    if (monitor) wall_stiffness_.assign(n, 0.0);
    const bool sleeping = sleep.enabled;
    if (sleeping) wall_touch_.assign(n, 0);
#pragma omp parallel num_threads(nt)
    {
        const int t = thread_id();
        auto& out = wall_scratch_[t];
        auto& gf = geo_force_scratch_[t];
        auto& gt = geo_torque_scratch_[t];
        out.clear();
        gf.assign(ng, Vec3{});
        gt.assign(ng, Vec3{});
        // per-thread scratch that is neither reallocated each step nor shares a cache line with
        // another thread's (a vector of vectors would put both headers on one line)
        static thread_local std::vector<SurfaceContact> sc;
#pragma omp for schedule(static)
        for (long ii = 0; ii < static_cast<long>(n); ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const Vec3 x = particles.x[i];
            const double ri = particles.radius_m[i];
            const double cutoff = ri + range;
            const std::int32_t sp = particles.species[i];
            for (std::size_t g = 0; g < ng; ++g) {
                if (x.x < lo[g].x - cutoff || x.y < lo[g].y - cutoff || x.z < lo[g].z - cutoff ||
                    x.x > hi[g].x + cutoff || x.y > hi[g].y + cutoff || x.z > hi[g].z + cutoff)
                    continue;
                sc.clear();
                geometries[g]->contacts(x, cutoff, sc);
                const PairCoefficients& c = table.wall(static_cast<std::size_t>(sp), g);
                for (const SurfaceContact& s : sc) {
                    WallContact wc;
                    wc.particle_id = particles.id[i];
                    wc.geometry = static_cast<std::int32_t>(g);
                    wc.element = s.element;
                    for (std::uint32_t o = wall_offsets_[i]; o < wall_offsets_[i + 1]; ++o)
                        if (wall_old_[o].geometry == wc.geometry && wall_old_[o].element == wc.element) {
                            wc.state = wall_old_[o].state;
                            break;
                        }
                    ContactInput q;
                    q.overlap_m = ri - s.distance;
                    q.normal = s.normal;
                    q.r_star_m = ri;
                    q.mass_i = particles.mass_kg[i];
                    q.mass_j = kInf;
                    q.m_star_kg = q.mass_i;
                    q.radius_i_m = ri;
                    q.radius_j_m = kInf;
                    q.lever_i_m = s.distance;
                    q.lever_j_m = 0.0;
                    q.inertia_i = particles.inertia_kg_m2[i];
                    q.inertia_j = kInf;
                    q.omega_i = omega_pred_[i];
                    q.omega_j = geometries[g]->angular_velocity();
                    const Vec3 vw = geometries[g]->velocity_at(s.point);
                    q.v_rel_contact = v_pred_[i] + cross(omega_pred_[i], -s.distance * s.normal) - vw;
                    q.v_rel_increment = particles.v[i] + cross(particles.omega[i], -s.distance * s.normal) - vw;
                    q.omega_rel_increment = particles.omega[i] - q.omega_j;
                    const ContactResult r = evaluate_contact(c, q, wc.state, h);
                    if (r.law_error != ContactResult::LawError::none) {
#pragma omp critical(tabor_law_error)
                        if (law_error_.empty())
                            law_error_ = tabulated_law_error(r, c,
                                                             fmt::format("of particle {} (species '{}') with geometry '{}'", particles.id[i],
                                                                         species[static_cast<std::size_t>(sp)].name, geometries[g]->name()),
                                                             q.r_star_m, q.overlap_m);
                    }
                    if (!r.active) {
                        if (wc.state.remembered) out.push_back(wc);  // no force, but the record is kept
                        continue;
                    }
                    particles.force[i] += r.force_on_i;
                    particles.torque[i] += r.torque_i;
                    if (sleeping) wall_touch_[i] |= (norm2(vw) > 0.0 || norm2(q.omega_j) > 0.0) ? 3 : 1;  // 2: a moving wall
                    if (monitor) wall_stiffness_[i] += r.normal_stiffness_n_m;
                    gf[g] -= r.force_on_i;
                    gt[g] += cross(s.point - geometries[g]->position(), -r.force_on_i);
                    out.push_back(wc);
                }
            }
        }
    }
    wall_contacts.clear();
    for (int t = 0; t < nt; ++t) {
        wall_contacts.insert(wall_contacts.end(), wall_scratch_[t].begin(), wall_scratch_[t].end());
        for (std::size_t g = 0; g < ng; ++g) geometries[g]->add_wrench(geo_force_scratch_[t][g], geo_torque_scratch_[t][g]);
    }
    if (!law_error_.empty()) throw std::runtime_error(std::exchange(law_error_, std::string{}));
}

void Simulation::locate_old_wall_contacts() {
    // The slow path of compute_wall_forces: reorder wall_old_ into today's index order (a stable
    // counting sort by the index of its particle id; records of particles gone are dropped) and
    // set wall_offsets_.
    const std::size_t n = particles.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> by_id(n);
    for (std::size_t i = 0; i < n; ++i) by_id[i] = {particles.id[i], static_cast<std::uint32_t>(i)};
    std::sort(by_id.begin(), by_id.end());
    constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> at(wall_old_.size(), none);
    wall_offsets_.assign(n + 1, 0);
    for (std::size_t o = 0; o < wall_old_.size(); ++o) {
        const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::make_pair(wall_old_[o].particle_id, std::uint32_t{0}));
        if (it == by_id.end() || it->first != wall_old_[o].particle_id) continue;
        at[o] = it->second;
        ++wall_offsets_[it->second + 1];
    }
    for (std::size_t i = 0; i < n; ++i) wall_offsets_[i + 1] += wall_offsets_[i];
    std::vector<WallContact> sorted(wall_offsets_[n]);
    std::vector<std::uint32_t> fill(wall_offsets_.begin(), wall_offsets_.end() - 1);
    for (std::size_t o = 0; o < wall_old_.size(); ++o)
        if (at[o] != none) sorted[fill[at[o]]++] = wall_old_[o];
    wall_old_.swap(sorted);
}

std::optional<Diagnosis> Simulation::advance() {
    if (!initialized_) initialize();
    const std::size_t n = particles.size();
    const double h = dt, hh = 0.5 * dt;
    Particles& p = particles;
    v_pred_.resize(n);
    omega_pred_.resize(n);
    // The drift also answers inner_pairs_stale's question (has a particle moved half the inner
    // skin?), saving it a pass over the positions; only without clumps (members move later).
    const bool check = clumps.empty() && inner_x_ref_.size() == n;
    const double lim2 = 0.25 * inner_skin_m_ * inner_skin_m_;
    int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (static_cast<long>(n) > kParallelMin)
    for (long ii = 0; ii < static_cast<long>(n); ++ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        if (p.clump[i] >= 0) continue;  // moved with its clump below
        if (p.asleep[i]) {              // at rest, not integrated (Sleep)
            v_pred_[i] = Vec3{};
            omega_pred_[i] = Vec3{};
            continue;
        }
        const Vec3 dv = (hh * p.inv_mass[i]) * p.force[i];
        const Vec3 dw = (hh * p.inv_inertia[i]) * p.torque[i];
        p.v[i] += dv;
        p.omega[i] += dw;
        p.x[i] += h * p.v[i];
        domain.wrap(p.x[i]);
        // velocities at the new time predicted with the old acceleration: used only by the
        // velocity-dependent terms (damping), which makes them second order as well
        v_pred_[i] = p.v[i] + dv;
        omega_pred_[i] = p.omega[i] + dw;
        if (check && norm2(domain.min_image(p.x[i] - inner_x_ref_[i])) > lim2) moved = 1;
    }
    kick_drift_clumps();
    for (auto& g : geometries) g->advance(h);
    time += h;
    ++step;
    drift_checked_step_ = check ? step : kNoStep;
    drift_moved_ = moved != 0;
    monitor_ = stiffness_check.interval_steps > 0 && step % stiffness_check.interval_steps == 0;
    compute_forces_at(true);
    monitor_ = false;
    kick_clumps();
    int bad = 0;
#pragma omp parallel for schedule(static) reduction(| : bad) if (static_cast<long>(n) > kParallelMin)
    for (long ii = 0; ii < static_cast<long>(n); ++ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        if (p.clump[i] < 0 && !p.asleep[i]) {
            p.v[i] += (hh * p.inv_mass[i]) * p.force[i];
            p.omega[i] += (hh * p.inv_inertia[i]) * p.torque[i];
        }
        if (!is_finite(p.x[i]) || !is_finite(p.v[i]) || !is_finite(p.force[i]) || !is_finite(p.omega[i]) ||
            !domain.contains(p.x[i]))
            bad = 1;
    }
    if (sleep.enabled && !bad) update_sleep();
    const StiffnessCheck& sc = stiffness_check;
    if (bad) {
        std::optional<Diagnosis> d = check_state();
        if (d && sc.samples)
            d->message += fmt::format(" The stiffness check last bounded ω_max Δt by {:.3g} (step {}; largest {:.3g} at step {}): "
                                      "velocity Verlet is unstable above 2 (undamped), lower with damping.",
                                      sc.last_omega_dt, sc.last_step, sc.max_omega_dt, sc.max_at_step);
        return d;
    }
    if (sc.abort_above > 0.0 && sc.last_step == step && sc.last_omega_dt > sc.abort_above) {
        Diagnosis d;
        d.particle_id = sc.max_particle_id;
        d.message = fmt::format("stiffness check at t = {:.9g} s (step {}): the contact springs bound ω_max Δt by {:.3g} > {:.3g} "
                                "(particle {}): the time step is too large for the contact stiffness (the Rayleigh step does not "
                                "bound EEPA's k1/k2, nor Hertz-type springs at large overlap); lower run.timestep_fraction_of_rayleigh "
                                "or run.timestep_s",
                                time, step, sc.last_omega_dt, sc.abort_above, sc.max_particle_id);
        return d;
    }
    return std::nullopt;
}

void Simulation::wake_all() {
    Particles& p = particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.asleep[i]) {
            p.asleep[i] = 0;
            p.calm_steps[i] = 0;
            p.force[i] = Vec3{};
            p.torque[i] = Vec3{};
        }
    asleep_count_ = 0;
}

void Simulation::update_sleep() {
    // After the step's last kick (Simulation::Sleep): who was touched by a mover wakes, who has
    // been calm for after_s falls asleep. Serial: the same decisions for any thread count.
    Particles& p = particles;
    const std::size_t n = p.size();
    const double vs = sleep.speed_m_s, window = sleep.after_s;
    const std::uint32_t calm_needed = static_cast<std::uint32_t>(std::max(1.0, std::ceil(window / dt)));
    auto speed = [&](std::size_t i) { return norm(p.v[i]) + norm(p.omega[i]) * p.radius_m[i]; };
    wake_.assign(n, 0);
    touching_.assign(n, 0);
    std::size_t frozen_active = 0;  // pairs of two sleepers, not evaluated: counted as they were
    const std::size_t ninner = inner_pairs_.size();
    if (!inner_history_live_) throw std::logic_error("update_sleep: the inner pairs' histories are not current");
    for (std::size_t sl = 0; sl < ninner; ++sl) {
        if (!inner_history_[sl].sleep_active) continue;  // written by the force loop; frozen for two sleepers
        const std::uint32_t i = inner_i_[sl], j = inner_j_[sl];
        touching_[i] |= 1;
        touching_[j] |= 1;
        const std::uint8_t ai = p.asleep[i], aj = p.asleep[j];
        if (ai & aj) {
            ++frozen_active;
            touching_[i] |= 2;  // its force this step lacks this pair
            touching_[j] |= 2;
        } else if (ai != aj) {
            const std::uint32_t s = ai ? i : j, k = ai ? j : i;
            if (speed(k) > vs) wake_[s] = 1;
        }
    }
    pair_contacts_ += frozen_active;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (p.clump[i] >= 0) continue;
        const std::uint8_t wall = wall_touch_.size() == n ? wall_touch_[i] : 0;
        if (p.asleep[i]) {
            if (wake_[i] || (wall & 2)) {
                p.asleep[i] = 0;
                p.calm_steps[i] = 0;
                if (touching_[i] & 2) {  // the sum lacked its sleeper pairs: a body at rest is in equilibrium
                    p.force[i] = Vec3{};
                    p.torque[i] = Vec3{};
                } else {  // the sum is complete: the last half kick it missed asleep (exact for one at rest)
                    p.v[i] += (0.5 * dt * p.inv_mass[i]) * p.force[i];
                    p.omega[i] += (0.5 * dt * p.inv_inertia[i]) * p.torque[i];
                }
            } else {
                ++count;
            }
            continue;
        }
        const bool exact_rest = norm2(p.v[i]) == 0.0 && norm2(p.omega[i]) == 0.0 && norm2(p.force[i]) == 0.0 &&
                                norm2(p.torque[i]) == 0.0;
        // No force or torque criterion: a particle at rest in a bed still vibrates in its contacts
        // (velocity amplitude v at the contact frequency ω_c: acceleration ω_c v, far above
        // speed/after_s), and type A rolling resistance chatters (±μr R Fn with the sign of ω).
        // Staying below the speed for the whole window bounds the mean acceleration by 2 speed/after_s.
        const bool calm = exact_rest || ((touching_[i] || wall) && speed(i) < vs);
        if (!calm) {
            p.calm_steps[i] = 0;
            continue;
        }
        if (++p.calm_steps[i] >= calm_needed) {
            p.asleep[i] = 1;
            p.v[i] = Vec3{};
            p.omega[i] = Vec3{};
            ++count;
        }
    }
    asleep_count_ = count;
    asleep_particle_steps_ += static_cast<double>(count);
}

std::string Simulation::describe_contacts(std::size_t i) const {
    std::ostringstream os;
    int count = 0;
    for (std::uint32_t k = neighbors.offsets.size() > i + 1 ? neighbors.offsets[i] : 0;
         neighbors.offsets.size() > i + 1 && k < neighbors.offsets[i + 1]; ++k) {
        const std::int32_t e = neighbors.entries[k];
        const std::size_t pair = static_cast<std::size_t>(std::abs(e) - 1);
        const std::uint32_t other = e > 0 ? neighbors.pj[pair] : neighbors.pi[pair];
        if (other >= particles.size()) continue;
        const double gap = norm(domain.min_image(particles.x[i] - particles.x[other])) - particles.radius_m[i] - particles.radius_m[other];
        if (std::isnan(gap)) os << (count++ ? ", " : "") << fmt::format("particle {} (non-finite position)", particles.id[other]);
        else if (gap < range_pp_) os << (count++ ? ", " : "") << fmt::format("particle {} (overlap {:.3g} m)", particles.id[other], -gap);
    }
    for (const WallContact& w : wall_contacts)
        if (w.particle_id == particles.id[i])
            os << (count++ ? ", " : "") << "geometry '" << geometries[static_cast<std::size_t>(w.geometry)]->name() << "'";
    return count ? os.str() : std::string("nothing");
}

std::optional<Diagnosis> Simulation::check_state() const {
    const Particles& p = particles;
    // Report the most primary symptom first: a non-finite position (usually the origin) before
    // velocities, spins and forces it then contaminates, and those before leaving the domain.
    auto find = [&](auto bad) -> std::optional<std::size_t> {
        for (std::size_t i = 0; i < p.size(); ++i)
            if (bad(i)) return i;
        return std::nullopt;
    };
    const std::pair<const char*, std::function<bool(std::size_t)>> checks[] = {
        {"non-finite position", [&](std::size_t i) { return !is_finite(p.x[i]); }},
        {"non-finite velocity", [&](std::size_t i) { return !is_finite(p.v[i]); }},
        {"non-finite angular velocity", [&](std::size_t i) { return !is_finite(p.omega[i]); }},
        {"non-finite force", [&](std::size_t i) { return !is_finite(p.force[i]) || !is_finite(p.torque[i]); }},
        {"particle left the domain", [&](std::size_t i) { return !domain.contains(p.x[i]); }},
    };
    for (const auto& [what, bad] : checks) {
        const auto found = find(bad);
        if (!found) continue;
        const std::size_t i = *found;
        Diagnosis d;
        d.particle_id = p.id[i];
        d.message = fmt::format(
            "{} at t = {:.9g} s (step {}): particle {} (species '{}', radius {:.4g} m) at ({:.6g}, {:.6g}, {:.6g}) m, "
            "velocity ({:.4g}, {:.4g}, {:.4g}) m/s, force ({:.4g}, {:.4g}, {:.4g}) N; domain [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] x "
            "[{:.6g}, {:.6g}] m; in contact with: {}. Typical causes: time step too large for the stiffness "
            "(timestep_fraction), a wall that moves through the particles, or an open container.",
            what, time, step, p.id[i], species[static_cast<std::size_t>(p.species[i])].name, p.radius_m[i], p.x[i].x, p.x[i].y,
            p.x[i].z, p.v[i].x, p.v[i].y, p.v[i].z, p.force[i].x, p.force[i].y, p.force[i].z, domain.lo.x, domain.hi.x,
            domain.lo.y, domain.hi.y, domain.lo.z, domain.hi.z, describe_contacts(i));
        return d;
    }
    return std::nullopt;
}

namespace {
void write_interaction(BinaryWriter& w, const Interaction& in) {
    w.write(in.restitution);
    w.write(in.sliding_friction);
    w.write(in.rolling_friction);
    w.write(in.work_of_adhesion_j_m2);
    w.write(static_cast<std::uint64_t>(in.normal));
    w.write(static_cast<std::uint64_t>(in.rolling));
    w.write(in.rolling_damping_ratio);
    w.write(in.yield_pressure_pa);  // checkpoint version 2: the plastic laws' parameters
    w.write(in.eepa.k1);
    w.write(in.eepa.plasticity_ratio);
    w.write(in.eepa.exponent);
    w.write(in.eepa.constant_pull_off_n);
    w.write(in.eepa.adhesion_stiffness);
    w.write(in.eepa.adhesion_exponent);
    // checkpoint version 6: the tabulated law, its data included (a restart does not need the file)
    w.write(in.tabulated_law_file);
    w.write(in.equilibrium_distance_m);
    w.write(in.tabulated_tabor_tolerance);
    w.write(static_cast<std::uint64_t>(in.tabulated ? 1 : 0));
    if (in.tabulated) {
        const contact::TabulatedLaw& t = *in.tabulated;
        w.write(t.tabor_parameter());
        auto radius = [&](contact::Branch b, const std::vector<double>& x) {
            std::vector<double> a;
            for (double xi : x) a.push_back(t.on_branch(b, xi).contact_radius_bar);
            return a;
        };
        w.write_vector(t.approach_force().x());
        w.write_vector(t.approach_force().y());
        w.write_vector(radius(contact::Branch::approach, t.approach_force().x()));
        w.write_vector(t.contact_force().x());
        w.write_vector(t.contact_force().y());
        w.write_vector(radius(contact::Branch::contact, t.contact_force().x()));
    }
    w.write(static_cast<std::uint64_t>(in.slip_rule));  // checkpoint version 9
}
Interaction read_interaction(BinaryReader& r) {
    Interaction in;
    in.restitution = r.read<double>();
    in.sliding_friction = r.read<double>();
    in.rolling_friction = r.read<double>();
    in.work_of_adhesion_j_m2 = r.read<double>();
    in.normal = static_cast<NormalModel>(r.read<std::uint64_t>());
    in.rolling = static_cast<RollingModel>(r.read<std::uint64_t>());
    in.rolling_damping_ratio = r.read<double>();
    in.yield_pressure_pa = r.read<double>();
    in.eepa.k1 = r.read<double>();
    in.eepa.plasticity_ratio = r.read<double>();
    in.eepa.exponent = r.read<double>();
    in.eepa.constant_pull_off_n = r.read<double>();
    in.eepa.adhesion_stiffness = r.read<double>();
    in.eepa.adhesion_exponent = r.read<double>();
    in.tabulated_law_file = r.read<std::string>();
    in.equilibrium_distance_m = r.read<double>();
    in.tabulated_tabor_tolerance = r.read<double>();
    if (r.read<std::uint64_t>() != 0) {
        const double mu = r.read<double>();
        auto ax = r.read_vector<double>(), af = r.read_vector<double>(), aa = r.read_vector<double>();
        auto cx = r.read_vector<double>(), cf = r.read_vector<double>(), ca = r.read_vector<double>();
        auto law = std::make_shared<contact::TabulatedLaw>(mu, ax, af, aa, cx, cf, ca);
        law->source_file = in.tabulated_law_file;
        in.tabulated = std::move(law);
    }
    const std::uint64_t slip = r.read<std::uint64_t>();
    if (slip > static_cast<std::uint64_t>(SlipRule::spring_capped)) throw std::runtime_error("checkpoint: unknown slip rule " + std::to_string(slip));
    in.slip_rule = static_cast<SlipRule>(slip);
    return in;
}
}  // namespace

void Simulation::save_state(BinaryWriter& w) const {
    w.begin_section("clock");
    w.write(time);
    w.write(step);
    w.write(next_id);
    w.write(dt);
    w.write(skin_m);
    w.write(gravity.x);
    w.write(gravity.y);
    w.write(gravity.z);
    w.write(static_cast<std::uint64_t>(dirty_));
    w.end_section();
    w.begin_section("particles");
    const Particles& p = particles;
    w.write_vector(p.id); w.write_vector(p.species); w.write_vector(p.radius_m); w.write_vector(p.mass_kg);
    w.write_vector(p.inertia_kg_m2); w.write_vector(p.inv_mass); w.write_vector(p.inv_inertia);
    w.write_vector(p.x); w.write_vector(p.v); w.write_vector(p.omega); w.write_vector(p.force); w.write_vector(p.torque);
    w.end_section();
    w.begin_section("neighbors");
    const NeighborList& n = neighbors;
    w.write(n.skin_m());
    w.write(static_cast<std::uint64_t>(n.build_count()));
    w.write_vector(n.pi); w.write_vector(n.pj); w.write_vector(n.id_i); w.write_vector(n.id_j);
    if (inner_history_live_) {  // the list's histories with the inner pairs' current ones, on a copy (const)
        std::vector<ContactState> h = n.history;
        write_inner_histories(h);
        w.write_vector(h);
    } else {
        w.write_vector(n.history);
    }
    w.write_vector(n.offsets); w.write_vector(n.entries); w.write_vector(n.x_ref); w.write_vector(n.ids_ref);
    w.end_section();
    w.begin_section("walls");
    w.write_vector(wall_contacts);
    w.write(static_cast<std::uint64_t>(geometries.size()));
    for (const auto& g : geometries) w.write_vector(g->save_state());
    w.end_section();
    w.begin_section("table");
    for (std::size_t a = 0; a < table.species_count(); ++a) {
        for (std::size_t b = 0; b < table.species_count(); ++b) write_interaction(w, table.pair_interaction(a, b));
        for (std::size_t g = 0; g < table.geometry_count(); ++g) write_interaction(w, table.wall_interaction(a, g));
    }
    w.end_section();
    w.begin_section("clumps");
    w.write_vector(p.clump);
    w.write_vector(p.body_offset);
    w.write_vector(clumps);
    w.end_section();
    w.begin_section("stiffness_check");
    const StiffnessCheck& c = stiffness_check;
    w.write(c.max_omega_dt); w.write(c.max_at_time_s); w.write(c.max_at_step); w.write(c.max_particle_id);
    w.write(c.last_omega_dt); w.write(c.last_step); w.write(c.samples);
    w.end_section();
    w.begin_section("sleep");
    w.write_vector(p.asleep);
    w.write_vector(p.calm_steps);
    w.end_section();
}

void Simulation::load_state(BinaryReader& r) {
    inner_history_live_ = false;  // the histories come from the checkpoint's list
    drift_checked_step_ = kNoStep;
    inner_dirty_ = true;
    r.expect_section("clock");
    time = r.read<double>();
    step = r.read<std::uint64_t>();
    next_id = r.read<std::uint64_t>();
    dt = r.read<double>();
    skin_m = r.read<double>();
    gravity.x = r.read<double>();
    gravity.y = r.read<double>();
    gravity.z = r.read<double>();
    const bool dirty = r.read<std::uint64_t>() != 0;
    r.end_section();
    r.expect_section("particles");
    Particles& p = particles;
    p.id = r.read_vector<std::uint64_t>(); p.species = r.read_vector<std::int32_t>(); p.radius_m = r.read_vector<double>();
    p.mass_kg = r.read_vector<double>(); p.inertia_kg_m2 = r.read_vector<double>(); p.inv_mass = r.read_vector<double>();
    p.inv_inertia = r.read_vector<double>(); p.x = r.read_vector<Vec3>(); p.v = r.read_vector<Vec3>();
    p.omega = r.read_vector<Vec3>(); p.force = r.read_vector<Vec3>(); p.torque = r.read_vector<Vec3>();
    r.end_section();
    r.expect_section("neighbors");
    NeighborList& n = neighbors;
    const double skin = r.read<double>();
    const std::uint64_t builds = r.read<std::uint64_t>();
    n.set_state(skin, builds);
    n.pi = r.read_vector<std::uint32_t>(); n.pj = r.read_vector<std::uint32_t>(); n.id_i = r.read_vector<std::uint64_t>();
    n.id_j = r.read_vector<std::uint64_t>(); n.history = r.read_vector<ContactState>(); n.offsets = r.read_vector<std::uint32_t>();
    n.entries = r.read_vector<std::int32_t>(); n.x_ref = r.read_vector<Vec3>(); n.ids_ref = r.read_vector<std::uint64_t>();
    r.end_section();
    r.expect_section("walls");
    wall_contacts = r.read_vector<WallContact>();
    const std::uint64_t ng = r.read<std::uint64_t>();
    if (ng != geometries.size())
        throw CheckpointError(fmt::format("checkpoint has {} geometries, the scenario {}", ng, geometries.size()));
    for (auto& g : geometries) g->restore_state(r.read_vector<double>());
    r.end_section();
    r.expect_section("table");
    for (std::size_t a = 0; a < table.species_count(); ++a) {
        for (std::size_t b = 0; b < table.species_count(); ++b) {
            const Interaction in = read_interaction(r);
            if (b >= a) table.set_pair(a, b, in);
        }
        for (std::size_t g = 0; g < table.geometry_count(); ++g) table.set_wall(a, g, read_interaction(r));
    }
    r.end_section();
    r.expect_section("clumps");
    p.clump = r.read_vector<std::int32_t>();
    p.body_offset = r.read_vector<Vec3>();
    clumps = r.read_vector<Clump>();
    r.end_section();
    r.expect_section("stiffness_check");
    StiffnessCheck& sc = stiffness_check;
    sc.max_omega_dt = r.read<double>(); sc.max_at_time_s = r.read<double>(); sc.max_at_step = r.read<std::uint64_t>();
    sc.max_particle_id = r.read<std::uint64_t>(); sc.last_omega_dt = r.read<double>(); sc.last_step = r.read<std::uint64_t>();
    sc.samples = r.read<std::uint64_t>();
    r.end_section();
    r.expect_section("sleep");
    p.asleep = r.read_vector<std::uint8_t>();
    p.calm_steps = r.read_vector<std::uint32_t>();
    r.end_section();
    const std::size_t np = particles.size();
    if (p.species.size() != np || p.x.size() != np || p.torque.size() != np || n.offsets.size() != n.ids_ref.size() + 1 ||
        p.clump.size() != np || p.body_offset.size() != np || p.asleep.size() != np || p.calm_steps.size() != np)
        throw CheckpointError("checkpoint: inconsistent array sizes");
    asleep_count_ = static_cast<std::size_t>(std::count(p.asleep.begin(), p.asleep.end(), std::uint8_t{1}));
    for (const Clump& c : clumps)
        if (c.count == 0 || static_cast<std::size_t>(c.first) + c.count > np)
            throw CheckpointError("checkpoint: a clump's members lie outside the particle arrays");
    initialize(false);
    dirty_ = dirty;
}

double Simulation::kinetic_energy() const {
    const Particles& p = particles;
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.clump[i] < 0) e += 0.5 * (p.mass_kg[i] * norm2(p.v[i]) + p.inertia_kg_m2[i] * norm2(p.omega[i]));
    for (const Clump& c : clumps) e += clump_translational_energy(c) + clump_rotational_energy(c);
    return e;
}

double Simulation::translational_kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.clump[i] < 0) e += 0.5 * particles.mass_kg[i] * norm2(particles.v[i]);
    for (const Clump& c : clumps) e += clump_translational_energy(c);
    return e;
}

double Simulation::rotational_kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.clump[i] < 0) e += 0.5 * particles.inertia_kg_m2[i] * norm2(particles.omega[i]);
    for (const Clump& c : clumps) e += clump_rotational_energy(c);
    return e;
}

double Simulation::max_speed() const {
    double v2 = 0.0;
    for (const Vec3& v : particles.v) v2 = std::max(v2, norm2(v));
    return std::sqrt(v2);
}

double Simulation::speed_quantile(double q) const {
    if (!(q > 0.0 && q <= 1.0)) throw std::invalid_argument(fmt::format("speed_quantile: q = {} (expected 0 < q <= 1)", q));
    const std::size_t n = particles.size();
    if (n == 0) return 0.0;
    std::vector<double> v2(n);
    for (std::size_t i = 0; i < n; ++i) v2[i] = norm2(particles.v[i]);
    // ⌈q n⌉-th smallest, 1-based (the rounding guard keeps q n = 98.0000000001 at 98)
    const double qn = q * static_cast<double>(n);
    std::size_t k = static_cast<std::size_t>(std::ceil(qn - 1e-9 * qn));
    k = std::clamp<std::size_t>(k, 1, n);
    std::nth_element(v2.begin(), v2.begin() + static_cast<std::ptrdiff_t>(k - 1), v2.end());
    return std::sqrt(v2[k - 1]);
}

std::vector<double> solid_volume_weights(const Simulation& sim) {
    const Particles& p = sim.particles;
    std::vector<double> w(p.size(), 1.0);
    for (const Clump& c : sim.clumps) {
        double members = 0.0;
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) members += p.radius_m[i] * p.radius_m[i] * p.radius_m[i];
        members *= 4.0 / 3.0 * std::numbers::pi;
        const double body = std::numbers::pi / 6.0 * c.diameter_m * c.diameter_m * c.diameter_m;
        for (std::uint32_t i = c.first; i < c.first + c.count; ++i) w[i] = members > 0.0 ? body / members : 0.0;
    }
    return w;
}

double solid_volume_m3(const Simulation& sim) {
    const std::vector<double> w = solid_volume_weights(sim);
    double v = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const double r = sim.particles.radius_m[i];
        v += w[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    return v;
}

}  // namespace tabor::dem
